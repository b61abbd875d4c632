#pragma once
// Small helper for the IsValid methods of the parameter structs: each check names the field
// and the violated bound, and the first failure is kept.
#include <cmath>
#include <sstream>
#include <string>

namespace propsense::plant::internal {

// Sets *error (when given) and returns false: `return Fail(error, "field: must be > 0");`.
inline bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}
// A number as it appears in messages (default stream formatting).
inline std::string Num(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
inline bool Positive(double value) { return std::isfinite(value) && value > 0.0; }
inline bool NonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

class ParamCheck {
 public:
  explicit ParamCheck(std::string* error) : error_(error) {}

  bool Finite(const char* name, double value) {
    return Require(std::isfinite(value), name, "missing or not finite");
  }
  bool Positive(const char* name, double value) {
    return Finite(name, value) && Require(value > 0.0, name, "must be > 0");
  }
  bool NonNegative(const char* name, double value) {
    return Finite(name, value) && Require(value >= 0.0, name, "must be >= 0");
  }
  bool Negative(const char* name, double value) {
    return Finite(name, value) && Require(value < 0.0, name, "must be < 0");
  }
  bool InRange(const char* name, double value, double lo, double hi) {
    return Finite(name, value) &&
           Require(value >= lo && value <= hi, name,
                   "must be in [" + Format(lo) + ", " + Format(hi) + "]");
  }
  bool Require(bool condition, const std::string& name, const std::string& what) {
    if (!ok_) return false;
    if (!condition) {
      ok_ = false;
      if (error_ != nullptr) *error_ = name + ": " + what;
    }
    return condition;
  }
  bool ok() const { return ok_; }

 private:
  static std::string Format(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  std::string* error_;
  bool ok_ = true;
};

}  // namespace propsense::plant::internal
