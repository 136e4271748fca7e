#pragma once
// Result<T, E>: the value of an operation that can fail in an expected way (a parse error, a cache
// miss, an HTTP error). Configuration and programmer errors are exceptions instead.

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace lipbench {

/// A failure with a human-readable message naming the file, field or request at fault.
struct Error {
  std::string message;
};

/// Wraps an error value so that `Result` can be constructed from it unambiguously.
template <typename E>
struct Unexpected {
  E error;
};

/// Makes an `Unexpected<Error>` from a message.
inline Unexpected<Error> fail(std::string message) { return {Error{std::move(message)}}; }

/// Either a value of type T or an error of type E. Accessing the wrong alternative throws
/// std::logic_error (a programmer error).
template <typename T, typename E = Error>
class Result {
 public:
  Result(T value) : storage_(std::in_place_index<0>, std::move(value)) {}
  template <typename F>
  Result(Unexpected<F> error) : storage_(std::in_place_index<1>, E(std::move(error.error))) {}

  /// True when the result holds a value.
  bool ok() const { return storage_.index() == 0; }
  explicit operator bool() const { return ok(); }

  /// The value; throws std::logic_error when the result is an error.
  T& value() & {
    check_value();
    return std::get<0>(storage_);
  }
  const T& value() const& {
    check_value();
    return std::get<0>(storage_);
  }
  T&& value() && {
    check_value();
    return std::get<0>(std::move(storage_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  /// The error; throws std::logic_error when the result is a value.
  const E& error() const {
    if (ok()) throw std::logic_error("Result::error() called on a value");
    return std::get<1>(storage_);
  }

 private:
  void check_value() const {
    if (!ok()) throw std::logic_error("Result::value() called on an error");
  }
  std::variant<T, E> storage_;
};

/// A Result with no value: success or an error.
struct Ok {};
template <typename E = Error>
using Status = Result<Ok, E>;

}  // namespace lipbench
