#pragma once
// Helper for the IsValid methods: a failed check writes "<field> <requirement>" and returns
// false, so every message names the bad field and the violated bound.
#include <sstream>
#include <string>
#include <string_view>

namespace propsense::train::internal {

inline bool Require(bool condition, std::string_view field, std::string_view requirement,
                    std::string* error) {
  if (condition) return true;
  if (error) {
    std::ostringstream out;
    out << field << ' ' << requirement;
    *error = out.str();
  }
  return false;
}

// Same, with the offending value appended.
inline bool Require(bool condition, std::string_view field, std::string_view requirement,
                    double value, std::string* error) {
  if (condition) return true;
  if (error) {
    std::ostringstream out;
    out << field << ' ' << requirement << ", got " << value;
    *error = out.str();
  }
  return false;
}

}  // namespace propsense::train::internal
