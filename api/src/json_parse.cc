// ParseJson: nlohmann's DOM parser behind a SAX handler that tracks the JSON
// Pointer of the value being parsed, so that a number overflowing a double
// (nlohmann's out_of_range.406, e.g. 1e400) or a duplicate key is reported at
// its field instead of as an anonymous parse failure. Syntax errors are
// reported for the whole document, with nlohmann's line and column.

#include <set>
#include <string>
#include <vector>

#include "json_fields.h"

namespace vsplan::api::internal {
namespace {

// nlohmann's error id for "number overflow parsing".
constexpr int kNumberOverflowId = 406;

class PointerTrackingSax {
 public:
  explicit PointerTrackingSax(Json& result) : dom_(result, /*allow_exceptions=*/false) {}

  bool null() { return Leaf(dom_.null()); }
  bool boolean(bool value) { return Leaf(dom_.boolean(value)); }
  bool number_integer(Json::number_integer_t value) { return Leaf(dom_.number_integer(value)); }
  bool number_unsigned(Json::number_unsigned_t value) { return Leaf(dom_.number_unsigned(value)); }
  bool number_float(Json::number_float_t value, const Json::string_t& text) {
    return Leaf(dom_.number_float(value, text));
  }
  bool string(Json::string_t& value) { return Leaf(dom_.string(value)); }
  bool binary(Json::binary_t& value) { return Leaf(dom_.binary(value)); }

  bool start_object(std::size_t size) {
    frames_.push_back(Frame{});
    return dom_.start_object(size);
  }
  bool key(Json::string_t& key) {
    Frame& frame = frames_.back();
    frame.key = key;
    if (!frame.keys.insert(key).second) {
      Fail(error_codes::kInvalidJson, "is given twice");
      return false;
    }
    return dom_.key(key);
  }
  bool end_object() { return EndContainer(dom_.end_object()); }
  bool start_array(std::size_t size) {
    Frame frame;
    frame.is_array = true;
    frames_.push_back(std::move(frame));
    return dom_.start_array(size);
  }
  bool end_array() { return EndContainer(dom_.end_array()); }

  template <class Exception>
  bool parse_error(std::size_t /*position*/, const std::string& /*token*/, const Exception& error) {
    if (error.id == kNumberOverflowId) {
      Fail(error_codes::kNonFinite, "must be a finite number (it overflows a double)");
    } else {
      // The pointer of a syntax error would name a field that is not at fault.
      error_ = ApiError{std::string(error_codes::kInvalidJson), "",
                        std::string("the document is not valid JSON: ") + error.what()};
    }
    return false;
  }

  const std::optional<ApiError>& error() const { return error_; }

 private:
  // One open container: an array counts its elements, an object remembers the
  // key of the member being parsed and every key seen.
  struct Frame {
    bool is_array = false;
    std::size_t next_index = 0;
    std::string key;
    std::set<std::string> keys;
  };

  // The pointer of the value being parsed.
  JsonPointer CurrentPointer() const {
    JsonPointer pointer;
    for (const Frame& frame : frames_) {
      pointer = frame.is_array ? pointer / frame.next_index : pointer / frame.key;
    }
    return pointer;
  }

  // Called after a complete value: the enclosing array moves to its next element.
  bool Leaf(bool ok) {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().next_index;
    return ok;
  }
  bool EndContainer(bool ok) {
    frames_.pop_back();
    return Leaf(ok);
  }

  void Fail(std::string_view code, std::string_view text) {
    Violations violations;
    Field{nullptr, CurrentPointer(), &violations}.Report(code, text);
    error_ = violations.Take().front();
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Frame> frames_;
  std::optional<ApiError> error_;
};

}  // namespace

std::optional<Json> ParseJson(std::string_view text, Violations& violations) {
  Json result;
  PointerTrackingSax sax(result);
  const bool parsed = Json::sax_parse(text, &sax);
  if (parsed) return result;
  violations.Add(
      sax.error().value_or(ApiError{std::string(error_codes::kInvalidJson), "", "the document is not valid JSON"}));
  return std::nullopt;
}

}  // namespace vsplan::api::internal
