// Error types of the toolchain.
//
// InputError: something a user supplied (a file, a field, a command-line value) is
// wrong; the message names the file, the line or key, and what was expected.
// NumericalError: the numerics failed (no convergence, a non-finite value, a singular
// matrix); the message says where and why.  Both end a command with a non-zero exit.
#pragma once

#include <stdexcept>
#include <string>

namespace heli {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace heli
