#pragma once
// Strict JSON parsing shared by every JSON file propsense reads (model files, the conventional
// model, ship and scenario files): a syntax error or a number outside the range of a double
// (1e400) is an InputError "<file>:<line>:<column>: <key path>: ..." — never the parser's raw
// exception — and integers are narrowed into their declared type only when they fit.
// Header-only; needs nlohmann_json (a dependency of the propsense package).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "propsense/train/error.h"

namespace propsense::json_text {

// "[min, max]" of an integer type, for messages.
template <class T>
std::string IntegerRange() {
  return "[" + std::to_string(std::numeric_limits<T>::min()) + ", " +
         std::to_string(std::numeric_limits<T>::max()) + "]";
}

// j as the integer type T, or nullopt when j is not an integer or does not fit T (never a
// wrapped or saturated value).
template <class T>
std::optional<T> IntegerAs(const nlohmann::json& j) {
  static_assert(std::is_integral_v<T>);
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return std::nullopt;
    return static_cast<T>(v);
  }
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if constexpr (std::is_unsigned_v<T>) {
      if (v < 0 || static_cast<std::uint64_t>(v) > std::numeric_limits<T>::max()) return std::nullopt;
    } else {
      if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          v > static_cast<std::int64_t>(std::numeric_limits<T>::max())) {
        return std::nullopt;
      }
    }
    return static_cast<T>(v);
  }
  return std::nullopt;
}

namespace detail {

// A SAX handler that builds the document (nlohmann's own DOM builder) and keeps the key path
// of the value being read, so an error can name it.
class PathTrackingBuilder {
 public:
  using json = nlohmann::json;
  explicit PathTrackingBuilder(json* root) : dom_(*root, true) {}

  bool null() { return Scalar(dom_.null()); }
  bool boolean(bool v) { return Scalar(dom_.boolean(v)); }
  bool number_integer(json::number_integer_t v) { return Scalar(dom_.number_integer(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return Scalar(dom_.number_unsigned(v)); }
  bool number_float(json::number_float_t v, const json::string_t& s) {
    // A literal with a non-zero digit that reads as 0 (1e-400) underflowed: refused, as the CSV
    // reader does; subnormal values are kept.
    if (v == 0.0 && HasNonZeroMantissa(s)) {
      underflow_token = s;
      underflow_path = Path();
      return false;
    }
    return Scalar(dom_.number_float(v, s));
  }
  bool string(json::string_t& v) { return Scalar(dom_.string(v)); }
  bool binary(json::binary_t& v) { return Scalar(dom_.binary(v)); }
  bool start_object(std::size_t n) {
    frames_.push_back({false, 0, {}});
    return dom_.start_object(n);
  }
  bool key(json::string_t& k) {
    frames_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() {
    frames_.pop_back();
    return Scalar(dom_.end_object());
  }
  bool start_array(std::size_t n) {
    frames_.push_back({true, 0, {}});
    return dom_.start_array(n);
  }
  bool end_array() {
    frames_.pop_back();
    return Scalar(dom_.end_array());
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
    error_position = position;
    error_token = token;
    error_id = e.id;
    error_what = e.what();
    error_path = Path();
    return false;
  }

  std::string Path() const {
    std::string path;
    for (const Frame& f : frames_) {
      if (f.array) {
        path += '[';
        path += std::to_string(f.count);
        path += ']';
      } else if (!f.key.empty()) {
        if (!path.empty()) path += ".";
        path += f.key;
      }
    }
    return path;
  }

  std::optional<std::size_t> error_position;
  std::string error_token, error_what, error_path;
  std::string underflow_token, underflow_path;  // set when a number underflowed to 0
  int error_id = 0;

 private:
  struct Frame {
    bool array;
    std::size_t count;
    std::string key;
  };
  static bool HasNonZeroMantissa(const std::string& literal) {
    for (const char c : literal) {
      if (c == 'e' || c == 'E') break;
      if (c >= '1' && c <= '9') return true;
    }
    return false;
  }
  bool Scalar(bool ok) {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
    return ok;
  }
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<Frame> frames_;
};

}  // namespace detail

// Parses a whole JSON document. Throws InputError "<file>:<line>:<column>: ..." naming the key
// path where the error is, what was found and what was expected.
inline nlohmann::json Parse(std::string_view text, const std::string& file) {
  nlohmann::json root;
  detail::PathTrackingBuilder builder(&root);
  const bool ok = nlohmann::json::sax_parse(text.begin(), text.end(), &builder,
                                            nlohmann::json::input_format_t::json, false);
  if (ok && !builder.error_position) return root;
  if (!builder.underflow_token.empty()) {
    // The SAX interface gives no position for a value: the first occurrence of the literal as a
    // whole token is where it starts.
    const std::string& token = builder.underflow_token;
    auto is_number_char = [](char c) {
      return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+';
    };
    std::size_t at = text.find(token);
    while (at != std::string_view::npos &&
           ((at > 0 && is_number_char(text[at - 1])) ||
            (at + token.size() < text.size() && is_number_char(text[at + token.size()])))) {
      at = text.find(token, at + 1);
    }
    std::size_t line = 1, column = 1;
    for (std::size_t k = 0; at != std::string_view::npos && k < at; ++k) {
      if (text[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string where = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    if (!builder.underflow_path.empty()) where += builder.underflow_path + ": ";
    throw InputError(where + "number '" + token +
                     "' is too small (it would read as 0), expected 0 or a number of magnitude "
                     "at least 4.9406564584124654e-324");
  }
  // nlohmann reports the position after the offending character (a number: after its last
  // digit and the character that ended it); name where the token starts instead.
  std::size_t position = builder.error_position.value_or(text.size());
  if (builder.error_id == 406 && position > builder.error_token.size()) {
    position -= builder.error_token.size();
  } else if (position > 0) {
    position -= 1;
  }
  std::size_t line = 1, column = 1;
  for (std::size_t k = 0; k < position && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::string where = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  if (!builder.error_path.empty()) where += builder.error_path + ": ";
  if (builder.error_id == 406) {  // nlohmann's out_of_range.406: number overflow
    throw InputError(where + "number '" + builder.error_token +
                     "' is out of range, expected a number of magnitude at most "
                     "1.7976931348623157e308");
  }
  std::string what = builder.error_what;
  // nlohmann's text is "[json.exception.parse_error.101] parse error at line 1, column 2: ...";
  // keep its explanation after the position, which is already given above.
  const std::size_t colon = what.find(": ");
  if (colon != std::string::npos) what = what.substr(colon + 2);
  throw InputError(where + "invalid JSON: " + what);
}

}  // namespace propsense::json_text
