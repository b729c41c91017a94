#pragma once
// Errors of the Cyclone DDS C API as values: every dds_* return code is
// checked and a negative one becomes a DdsError naming the call and
// dds_strretcode's text. Nothing here throws.

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace vsplan::dds {

struct DdsError {
  int code = 0;         // the dds_return_t (negative)
  std::string message;  // "dds_create_participant: Bad parameter"
};

// A value or the DdsError that prevented it.
template <class T>
class DdsResult {
 public:
  DdsResult(T value) : storage_(std::move(value)) {}         // NOLINT: implicit by design
  DdsResult(DdsError error) : storage_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(storage_); }
  T& value() & { return std::get<T>(storage_); }
  const T& value() const& { return std::get<T>(storage_); }
  T&& value() && { return std::get<T>(std::move(storage_)); }
  const DdsError& error() const { return std::get<DdsError>(storage_); }

 private:
  std::variant<T, DdsError> storage_;
};

// nullopt on success.
using DdsStatus = std::optional<DdsError>;

// The DdsError of a failed call: `code` < 0 from `call` (e.g.
// "dds_create_writer"), with dds_strretcode(code).
DdsError MakeDdsError(const char* call, int code);

}  // namespace vsplan::dds
