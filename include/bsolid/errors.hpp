#pragma once
// Exceptions for bad data. A broken programming contract is an assert; anything a user's file or
// parameters can cause is one of these, with a message that says where and what.
#include <stdexcept>
#include <string>

namespace bsolid {

/// Base of every exception bsolid throws on bad data or parameters.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A knot vector that is not one: decreasing knots, a multiplicity above degree + 1, too few knots.
class InvalidKnots : public Error {
 public:
  using Error::Error;
};

/// A fitting or interpolation system that is singular or too ill-conditioned to trust.
class SingularSystem : public Error {
 public:
  using Error::Error;
};

/// Bad input data: names the file, the JSON pointer inside it (RFC 6901, e.g.
/// "/contours/3/points/7") and what is wrong. Either location may be empty when unknown.
class DataError : public Error {
 public:
  DataError(std::string file, std::string json_path, std::string reason)
      : Error(compose(file, json_path, reason)),
        file_(std::move(file)),
        path_(std::move(json_path)),
        reason_(std::move(reason)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& json_path() const noexcept { return path_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  static std::string compose(const std::string& file, const std::string& path,
                             const std::string& reason) {
    std::string m = file.empty() ? std::string() : file + ": ";
    if (!path.empty()) m += "at " + path + ": ";
    return m + reason;
  }
  std::string file_, path_, reason_;
};

/// An option the caller gave (a tool's flag, a FitOptions field, a Python keyword) that does not
/// apply to this input or clashes with another: the caller's usage, not the data, is at fault.
/// A DataError still (it names the file), so every handler of DataError handles it; the tools
/// tell it apart to exit 2 (usage) rather than 1 (data).
class OptionError : public DataError {
 public:
  using DataError::DataError;
};

}  // namespace bsolid
