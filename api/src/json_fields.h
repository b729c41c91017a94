#pragma once
// Typed readers of JSON fields that report violations at the field's JSON
// Pointer instead of throwing, and the matching writers. Internal to
// vsplan_api: every codec reads and writes fields through these.
//
// A reader takes a Field (the value, or nullptr when absent, with its pointer)
// and returns std::nullopt after reporting when the value is unusable. An
// absent field yields std::nullopt without a report: whether absence is an
// error is decided by ObjectReader::Required / Optional.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "vsplan/api/json_error.h"

namespace vsplan::api::internal {

using Json = nlohmann::json;
using JsonPointer = nlohmann::json::json_pointer;

// Collects violations in the order they are found; the first
// kMaxReportedViolations are kept (a document of many bad elements would
// otherwise get an answer larger than itself), all are counted.
class Violations {
 public:
  static constexpr std::size_t kMaxReportedViolations = 64;

  void Add(ApiError error) {
    if (errors_.size() < kMaxReportedViolations) errors_.push_back(std::move(error));
    ++count_;
  }
  bool empty() const { return count_ == 0; }
  std::size_t count() const { return count_; }
  std::vector<ApiError> Take() { return std::move(errors_); }

 private:
  std::vector<ApiError> errors_;
  std::size_t count_ = 0;
};

// A client's text (a string value, a member name) as a message quotes it:
// at most kMaxQuotedBytes, so that no answer echoes a long string.
inline constexpr std::size_t kMaxQuotedBytes = 64;
std::string QuotedExcerpt(std::string_view text);

// One field to read. `value` is nullptr when the field is absent.
struct Field {
  const Json* value = nullptr;
  JsonPointer pointer;
  Violations* violations = nullptr;

  // Adds a violation whose message is the pointer followed by `text`, e.g.
  // "/camera/fx must be > 0, got -3".
  void Report(std::string_view code, std::string_view text) const;
};

// Whether reading something added violations: readers of whole objects
// return their value only when every member was fine.
class ViolationCheckpoint {
 public:
  explicit ViolationCheckpoint(const Field& field) : violations_(field.violations), count_(field.violations->count()) {}

  // `value` when nothing was reported since construction, else nullopt.
  template <class T>
  std::optional<T> Checked(T value) const {
    if (violations_->count() != count_) return std::nullopt;
    return value;
  }

 private:
  const Violations* violations_;
  std::size_t count_;
};

// "/a/b", or "the document" for the root pointer.
std::string DescribePointer(const JsonPointer& pointer);

// The closed or half-open interval a number must lie in.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;

  static NumberRange Any() { return {}; }
  static NumberRange Positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static NumberRange NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
};

// A coordinate in metres: within +-kMaxMetricLengthM (planning_scene.h).
NumberRange MetricCoordinate();
// A length in metres: in [0, kMaxMetricLengthM], or (0, ...] when positive.
NumberRange MetricLength(bool positive);

// Parses `text`. On failure reports invalid_json (syntax, duplicate key; at
// the pointer where parsing stopped) or non_finite (a number beyond the double
// range, e.g. 1e400, at its pointer) and returns nullopt.
std::optional<Json> ParseJson(std::string_view text, Violations& violations);

// A finite number in `range` (wrong_type, non_finite, out_of_range).
std::optional<double> ReadNumber(const Field& field, NumberRange range = NumberRange::Any());
// An integer in [min, max]; 640.0 counts as an integer, 640.5 does not.
std::optional<std::int64_t> ReadInt(const Field& field, std::int64_t min, std::int64_t max);
std::optional<bool> ReadBool(const Field& field);
std::optional<std::string> ReadString(const Field& field);
// The index in `choices` of a string field (invalid_value when not among them).
std::optional<std::size_t> ReadChoice(const Field& field, std::span<const std::string_view> choices);
// The enumerator whose wire name is `names[enumerator]`.
template <class Enum>
std::optional<Enum> ReadEnum(const Field& field, std::span<const std::string_view> names) {
  const std::optional<std::size_t> index = ReadChoice(field, names);
  if (!index) return std::nullopt;
  return static_cast<Enum>(*index);
}

// The elements of an array of [min_size, max_size] elements, each as a Field.
std::optional<std::vector<Field>> ReadArray(const Field& field, std::size_t min_size = 0,
                                            std::size_t max_size = std::numeric_limits<std::size_t>::max());
// Exactly 2 (3) finite numbers (each in `range`).
std::optional<Eigen::Vector2d> ReadVector2(const Field& field);
std::optional<Eigen::Vector3d> ReadVector3(const Field& field);
std::optional<Eigen::Vector3d> ReadBoundedVector3(const Field& field, NumberRange range);
// Three rows of three finite numbers.
std::optional<Eigen::Matrix3d> ReadMatrix3Rows(const Field& field);

// Every element of an array read with `read` (a function of const Field&
// returning std::optional<T>); nullopt when the array or any element is bad,
// after reporting them all.
// An array longer than `max_size` is reported (out_of_range) before any
// element is read.
template <class Read>
auto ReadArrayOf(const Field& field, Read read, std::size_t max_size = std::numeric_limits<std::size_t>::max())
    -> std::optional<std::vector<typename std::invoke_result_t<Read, const Field&>::value_type>> {
  using Element = typename std::invoke_result_t<Read, const Field&>::value_type;
  const std::optional<std::vector<Field>> elements = ReadArray(field, 0, max_size);
  if (!elements) return std::nullopt;
  std::vector<Element> values;
  bool all_read = true;
  for (const Field& element : *elements) {
    std::optional<Element> value = read(element);
    all_read = all_read && value.has_value();
    if (value) values.push_back(std::move(*value));
  }
  if (!all_read) return std::nullopt;
  return values;
}

// The members of one JSON object. Construction reports wrong_type when the
// field is present but not an object, and unknown_field for every key not in
// `allowed_keys`. On an absent or non-object field, members read as absent
// and nothing more is reported.
class ObjectReader {
 public:
  ObjectReader(const Field& field, std::initializer_list<std::string_view> allowed_keys);

  // True when the field is present and an object.
  bool present() const { return is_object_; }
  bool Has(std::string_view key) const;
  // The member; reports missing_field when this object is present but the
  // member is absent.
  Field Required(std::string_view key) const;
  // The member, absent without a report.
  Field Optional(std::string_view key) const;
  const Field& field() const { return field_; }

 private:
  Field field_;
  bool is_object_ = false;
};

// Parses `text` and decodes it with `decode` (const Json& -> ApiResult<T>).
template <class T, class Decode>
ApiResult<T> ParseAndDecode(std::string_view text, Decode decode) {
  Violations violations;
  const std::optional<Json> document = ParseJson(text, violations);
  if (!document) return violations.Take();
  return decode(*document);
}

// Runs `read` (Field -> std::optional<T>) on the whole document. A nlohmann
// exception that the readers failed to prevent becomes an invalid_json error:
// exceptions never leave vsplan_api.
template <class T, class Read>
ApiResult<T> ReadDocument(const Json& document, Read read) {
  Violations violations;
  try {
    std::optional<T> value = read(Field{&document, JsonPointer(), &violations});
    if (value) return std::move(*value);
  } catch (const nlohmann::json::exception& error) {
    violations.Add(ApiError{std::string(error_codes::kInvalidJson), "", error.what()});
  }
  if (violations.empty()) {  // A reader declined without saying why: a bug, reported anyway.
    violations.Add(ApiError{std::string(error_codes::kInvalidValue), "", "the document could not be decoded"});
  }
  return violations.Take();
}

// Writers, full double precision.
Json WriteVector(const Eigen::Vector2d& vector);
Json WriteVector(const Eigen::Vector3d& vector);
Json WriteMatrixRows(const Eigen::Matrix3d& matrix);

}  // namespace vsplan::api::internal
