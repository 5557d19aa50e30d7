// certigeo::io — minimal result types for readers and writers.
//
// Every reader returns Result<T>: either a value or a human-readable error message.  Messages
// name the file and, for text formats, the 1-based line ("cameras.txt:7: ..."), or, for binary
// formats, the byte offset ("images.bin@1234: ...").  Nothing in certigeo::io throws on bad
// input; only calling value() on an error Result throws std::logic_error (a programming error).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace certigeo::io {

/// Success or an error message (for operations without a value, e.g. writers).
class Status {
 public:
  Status() = default;  ///< success
  static Status Ok() { return Status(); }
  static Status Error(std::string message) {
    Status s;
    s.error_ = std::move(message);
    s.failed_ = true;
    return s;
  }
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  /// Empty on success.
  const std::string& error() const { return error_; }

 private:
  std::string error_;
  bool failed_ = false;
};

/// A value of type T or an error message.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : error_(status.error()) {  // NOLINT: implicit from an error Status
    if (status.ok()) error_ = "internal error: Result constructed from an OK Status";
  }
  static Result Error(std::string message) { return Result(Status::Error(std::move(message))); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// Empty on success.
  const std::string& error() const { return error_; }

  const T& value() const& { Check(); return *value_; }
  T& value() & { Check(); return *value_; }
  T&& value() && { Check(); return std::move(*value_); }
  const T* operator->() const { Check(); return &*value_; }
  T* operator->() { Check(); return &*value_; }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }

  /// The error as a Status (OK if this holds a value).
  Status status() const { return ok() ? Status::Ok() : Status::Error(error_); }

 private:
  void Check() const {
    if (!value_) {
      std::string what = "certigeo::io::Result::value() on error: ";
      what += error_;
      throw std::logic_error(what);
    }
  }
  std::optional<T> value_;
  std::string error_;
};

}  // namespace certigeo::io
