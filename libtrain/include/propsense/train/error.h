#pragma once
// Error types shared by both libraries and the CLI.
//   InputError: bad user input (file, option, parameter) -> CLI exit code 2.
//   RunError:   a run that could not finish (diverged, solver failure) -> CLI exit code 1.
#include <stdexcept>
#include <string>

namespace propsense {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace propsense
