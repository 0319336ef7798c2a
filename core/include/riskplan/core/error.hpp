#pragma once
// Exceptions thrown by riskplan for input a user can fix. Solver outcomes are status values, and
// expected misses (a point outside a map) are std::optional/bool, never exceptions.

#include <stdexcept>
#include <string>

namespace riskplan {

/// Base of every exception riskplan throws. what() is a message a user can act on: it names the
/// file, key or value that is wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value that is out of its domain: NaN, negative speed, unknown name, inconsistent sizes.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A file that cannot be read, written or parsed. The message starts with the file's path.
class FileError : public Error {
 public:
  using Error::Error;
};

/// Throws InputError("<what> must be finite, got <value>") when value is NaN or infinite.
void require_finite(double value, const std::string& what);

/// Throws InputError when value is not finite or is negative (zero is accepted).
void require_non_negative(double value, const std::string& what);

/// Throws InputError when value is not finite or not strictly positive.
void require_positive(double value, const std::string& what);

}  // namespace riskplan
