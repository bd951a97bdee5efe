// Exceptions thrown at lpvimo's API boundary. Every message says what was wrong and where.
#pragma once

#include <stdexcept>
#include <string>

namespace lpvimo {

/// Base of every lpvimo exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration file or value is missing, ill-typed, out of range or unknown.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A sensor message or data file is invalid (NaN, stamps going back, wrong size, missing file).
class InputError : public Error {
 public:
  using Error::Error;
};

/// A number as an error message shows it: shortest form, 6 significant digits ("0", "1e+308";
/// std::to_string prints "0.000000" and 300 digits).
std::string message_number(double value);

}  // namespace lpvimo
