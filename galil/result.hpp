// The outcome of a protocol-layer operation that can fail on its input: a value, or the
// problem that prevented it. Nothing in the Galil protocol layer throws on bad bytes or
// bad arguments (it runs in the control loop); only loading the configuration throws.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace kurmet::galil {

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit, so `return value;` works
  static Result Problem(std::string problem) { return Result(std::move(problem), 0); }

  bool ok() const { return value_.has_value(); }
  /// The value; only when ok().
  const T& value() const { return *value_; }
  T& value() { return *value_; }
  /// Why there is no value; empty when ok().
  const std::string& problem() const { return problem_; }

 private:
  Result(std::string problem, int) : problem_(std::move(problem)) {}

  std::optional<T> value_;
  std::string problem_;
};

}  // namespace kurmet::galil
