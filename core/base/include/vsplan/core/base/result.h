#pragma once
// Result<T>: a value or a typed Error. The second error channel of `core`
// (docs/architecture.md, "Errors"): outcomes that can legitimately fail come back as
// values; programmer errors fail through VSPLAN_CHECK.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

#include "vsplan/core/base/error_code.h"

namespace vsplan {

// A failure that a caller can act upon: a stable code plus a human message
// naming what was wrong (the field, the index, the number).
struct Error {
  ErrorCode code;
  std::string message;
  // The JSON Pointer (RFC 6901) of the request field at fault, in the names
  // of the wire format ("/constraints/obstacles/2", "/camera/fx"); empty
  // when the error is about no single field (an estimation outcome).
  std::string field = {};
};

// The error with `prefix` put before its field: a validation that knows only
// the names inside one object (ValidateIntrinsics: "/fx") reported where
// that object sits in the request ("/camera" + "/fx").
inline Error WithFieldPrefix(Error error, const std::string& prefix) {
  error.field = prefix + error.field;
  return error;
}

template <class T>
class Result {
 public:
  Result(T value) : storage_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : storage_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(storage_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return std::get<T>(storage_); }
  T& value() & { return std::get<T>(storage_); }
  T&& value() && { return std::get<T>(std::move(storage_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Error& error() const { return std::get<Error>(storage_); }

 private:
  std::variant<T, Error> storage_;
};

[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "vsplan: check failed: %s at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace vsplan

// Programmer errors only (wrong sizes, broken invariants): never for user input.
#define VSPLAN_CHECK(condition) \
  ((condition) ? static_cast<void>(0) : ::vsplan::CheckFailed(#condition, __FILE__, __LINE__))
