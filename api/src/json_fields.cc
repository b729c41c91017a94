#include "json_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vsplan/core/scene/planning_scene.h"

namespace vsplan::api::internal {
namespace {

// The number as the wire would show it (shortest round-trip form).
std::string Show(double value) { return Json(value).dump(); }

std::string JoinQuoted(std::span<const std::string_view> words) {
  std::string joined;
  for (std::string_view word : words) {
    if (!joined.empty()) joined += ", ";
    joined += Json(std::string(word)).dump();
  }
  return joined;
}

// Reports that the field is not of the `expected` JSON type.
// Numbers are shown (640.5); other values by their type (string, object).
std::nullopt_t ReportWrongType(const Field& field, std::string_view expected) {
  const std::string got = field.value->is_number() ? field.value->dump() : field.value->type_name();
  field.Report(error_codes::kWrongType, "must be " + std::string(expected) + ", got " + got);
  return std::nullopt;
}

std::string DescribeRange(const NumberRange& range) {
  const std::string low = (range.min_exclusive ? "> " : ">= ") + Show(range.min);
  if (std::isinf(range.max)) return "must be " + low;
  return "must be " + low + " and <= " + Show(range.max);
}

bool InRange(double value, const NumberRange& range) {
  const bool above_min = range.min_exclusive ? value > range.min : value >= range.min;
  return above_min && value <= range.max;
}

// Whether a JSON integer, or a float with an integral value, lies in [min, max].
bool InIntegerRange(const Json& value, std::int64_t min, std::int64_t max) {
  // nlohmann keeps non-negative integers unsigned; beyond 2^63 - 1 they are above any max.
  constexpr auto kInt64Max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (value.is_number_unsigned() && value.get<std::uint64_t>() > kInt64Max) return false;
  if (value.is_number_integer()) {
    const std::int64_t integer = value.get<std::int64_t>();
    return integer >= min && integer <= max;
  }
  // For an integral value, number < max + 1 is number <= max; it also stays
  // exact at max = 2^63 - 1, whose nearest double is 2^63.
  const double number = value.get<double>();
  return number >= static_cast<double>(min) && number < static_cast<double>(max) + 1.0;
}

template <int N>
std::optional<Eigen::Matrix<double, N, 1>> ReadFixedVector(const Field& field, NumberRange range) {
  const std::optional<std::vector<Field>> elements = ReadArray(field, N, N);
  if (!elements) return std::nullopt;
  Eigen::Matrix<double, N, 1> vector;
  bool all_read = true;
  for (int i = 0; i < N; ++i) {
    const std::optional<double> number = ReadNumber((*elements)[i], range);
    all_read = all_read && number.has_value();
    vector[i] = number.value_or(0.0);
  }
  if (!all_read) return std::nullopt;
  return vector;
}

}  // namespace

NumberRange MetricCoordinate() { return {-kMaxMetricLengthM, kMaxMetricLengthM, false}; }

NumberRange MetricLength(bool positive) { return {0.0, kMaxMetricLengthM, positive}; }

std::string QuotedExcerpt(std::string_view text) {
  if (text.size() <= kMaxQuotedBytes) return std::string(text);
  return std::string(text.substr(0, kMaxQuotedBytes)) + "... (" + std::to_string(text.size()) + " bytes)";
}

std::string DescribePointer(const JsonPointer& pointer) {
  return pointer.empty() ? std::string("the document") : pointer.to_string();
}

void Field::Report(std::string_view code, std::string_view text) const {
  violations->Add(ApiError{std::string(code), pointer.to_string(), DescribePointer(pointer) + " " + std::string(text)});
}

std::optional<double> ReadNumber(const Field& field, NumberRange range) {
  if (field.value == nullptr) return std::nullopt;
  if (!field.value->is_number()) return ReportWrongType(field, "a number");
  const double value = field.value->get<double>();
  if (!std::isfinite(value)) {
    field.Report(error_codes::kNonFinite, "must be a finite number");
    return std::nullopt;
  }
  if (!InRange(value, range)) {
    field.Report(error_codes::kOutOfRange, DescribeRange(range) + ", got " + Show(value));
    return std::nullopt;
  }
  return value;
}

std::optional<std::int64_t> ReadInt(const Field& field, std::int64_t min, std::int64_t max) {
  if (field.value == nullptr) return std::nullopt;
  const Json& value = *field.value;
  if (value.is_number_float()) {
    // 640.0 is the integer 640; 640.5 is not an integer.
    const std::optional<double> number = ReadNumber(field);
    if (!number) return std::nullopt;
    if (*number != std::floor(*number)) return ReportWrongType(field, "an integer");
  } else if (!value.is_number_integer()) {
    return ReportWrongType(field, "an integer");
  }
  if (!InIntegerRange(value, min, max)) {
    field.Report(error_codes::kOutOfRange, "must be an integer in [" + std::to_string(min) + ", " +
                                               std::to_string(max) + "], got " + value.dump());
    return std::nullopt;
  }
  return value.is_number_float() ? static_cast<std::int64_t>(value.get<double>()) : value.get<std::int64_t>();
}

std::optional<bool> ReadBool(const Field& field) {
  if (field.value == nullptr) return std::nullopt;
  if (!field.value->is_boolean()) return ReportWrongType(field, "a boolean");
  return field.value->get<bool>();
}

std::optional<std::string> ReadString(const Field& field) {
  if (field.value == nullptr) return std::nullopt;
  if (!field.value->is_string()) return ReportWrongType(field, "a string");
  return field.value->get<std::string>();
}

std::optional<std::size_t> ReadChoice(const Field& field, std::span<const std::string_view> choices) {
  const std::optional<std::string> text = ReadString(field);
  if (!text) return std::nullopt;
  const auto found = std::find(choices.begin(), choices.end(), *text);
  if (found == choices.end()) {
    field.Report(error_codes::kInvalidValue,
                 "must be one of " + JoinQuoted(choices) + ", got " + QuotedExcerpt(field.value->dump()));
    return std::nullopt;
  }
  return static_cast<std::size_t>(found - choices.begin());
}

std::optional<std::vector<Field>> ReadArray(const Field& field, std::size_t min_size, std::size_t max_size) {
  if (field.value == nullptr) return std::nullopt;
  if (!field.value->is_array()) return ReportWrongType(field, "an array");
  const std::size_t size = field.value->size();
  if (size < min_size || size > max_size) {
    const std::string expected = min_size == max_size
                                     ? std::to_string(min_size)
                                     : "between " + std::to_string(min_size) + " and " + std::to_string(max_size);
    field.Report(error_codes::kOutOfRange, "must have " + expected + " elements, got " + std::to_string(size));
    return std::nullopt;
  }
  std::vector<Field> elements;
  elements.reserve(size);
  for (std::size_t i = 0; i < size; ++i) {
    elements.push_back(Field{&(*field.value)[i], field.pointer / i, field.violations});
  }
  return elements;
}

std::optional<Eigen::Vector2d> ReadVector2(const Field& field) { return ReadFixedVector<2>(field, NumberRange::Any()); }
std::optional<Eigen::Vector3d> ReadVector3(const Field& field) { return ReadFixedVector<3>(field, NumberRange::Any()); }
std::optional<Eigen::Vector3d> ReadBoundedVector3(const Field& field, NumberRange range) {
  return ReadFixedVector<3>(field, range);
}

std::optional<Eigen::Matrix3d> ReadMatrix3Rows(const Field& field) {
  const std::optional<std::vector<Field>> rows = ReadArray(field, 3, 3);
  if (!rows) return std::nullopt;
  Eigen::Matrix3d matrix;
  bool all_read = true;
  for (int i = 0; i < 3; ++i) {
    const std::optional<Eigen::Vector3d> row = ReadVector3((*rows)[i]);
    all_read = all_read && row.has_value();
    if (row) matrix.row(i) = row->transpose();
  }
  if (!all_read) return std::nullopt;
  return matrix;
}

ObjectReader::ObjectReader(const Field& field, std::initializer_list<std::string_view> allowed_keys) : field_(field) {
  if (field.value == nullptr) return;
  if (!field.value->is_object()) {
    ReportWrongType(field, "an object");
    return;
  }
  is_object_ = true;
  for (const auto& [key, value] : field.value->items()) {
    if (std::find(allowed_keys.begin(), allowed_keys.end(), key) != allowed_keys.end()) continue;
    if (key.size() > kMaxQuotedBytes) {
      // Its pointer would quote the whole name in `field` and the message.
      field.Report(error_codes::kUnknownField,
                   "has a member " + QuotedExcerpt(key) + " that is not a known field (known: " +
                       JoinQuoted(std::span<const std::string_view>(allowed_keys.begin(), allowed_keys.size())) + ")");
      continue;
    }
    Field{&value, field.pointer / key, field.violations}.Report(
        error_codes::kUnknownField,
        "is not a known field (known: " +
            JoinQuoted(std::span<const std::string_view>(allowed_keys.begin(), allowed_keys.size())) + ")");
  }
}

bool ObjectReader::Has(std::string_view key) const { return is_object_ && field_.value->contains(key); }

Field ObjectReader::Optional(std::string_view key) const {
  const std::string name(key);
  const Json* member = Has(key) ? &field_.value->at(name) : nullptr;
  return Field{member, field_.pointer / name, field_.violations};
}

Field ObjectReader::Required(std::string_view key) const {
  Field member = Optional(key);
  if (is_object_ && member.value == nullptr) member.Report(error_codes::kMissingField, "is required");
  return member;
}

Json WriteVector(const Eigen::Vector2d& vector) { return Json::array({vector.x(), vector.y()}); }

Json WriteVector(const Eigen::Vector3d& vector) { return Json::array({vector.x(), vector.y(), vector.z()}); }

Json WriteMatrixRows(const Eigen::Matrix3d& matrix) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(WriteVector(Eigen::Vector3d(matrix.row(i))));
  return rows;
}

}  // namespace vsplan::api::internal
