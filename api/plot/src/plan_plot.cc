#include "vsplan/api/plot/plan_plot.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

namespace vsplan::api {
namespace {

using Json = nlohmann::json;

// Layout in SVG user units (CSS px at 1:1).
constexpr double kPad = 16.0;
constexpr double kPanelWidth = 600.0;
constexpr double kPanelHeight = 450.0;
constexpr double kPanelGap = 32.0;
constexpr double kTitleHeight = 24.0;   // panel title above the plot area
constexpr double kLegendHeight = 46.0;  // two legend rows below it
constexpr double kFontSize = 13.0;
constexpr double kSmallFontSize = 11.0;
constexpr double kLineHeight = 18.0;
// Mean advance of a sans-serif character in font sizes: for wrapping header
// lines and spacing legend items (an estimate; the viewer's font decides).
constexpr double kCharWidth = 0.56;
// Written coordinates are clamped to this magnitude, so that a wild plan
// cannot produce numbers a viewer chokes on.
constexpr double kMaxCoordinate = 1e7;
// How far planned trajectories may be followed outside the sensor, as a
// fraction of its size, before the image panel clips them.
constexpr double kImageOverscan = 0.25;
// The path panel keeps this much room (screen units) around the fitted scene.
constexpr double kPathInset = 30.0;
// Frustum depth and axis length as fractions of the scene's extent (larger
// frusta without depth: the camera then only rotates).
constexpr double kFrustumFraction = 0.08;
constexpr double kRotationFrustumFraction = 0.2;
constexpr double kAxisFraction = 0.15;
// The normalized half-extent of a frustum is clamped to this (a fisheye's
// sensor corners can lie beyond 90 degrees).
constexpr double kMaxFrustumSlope = 0.8;
// Frusta are drawn at the samples nearest these w.
constexpr std::array<double, 5> kFrustumWs = {0.0, 0.25, 0.5, 0.75, 1.0};

// One colour per feature, by correspondence index (Tableau 10 with red and
// grey replaced: red marks the binding constraint, grey the outliers).
constexpr std::array<const char*, 10> kFeatureColours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#393b79", "#9467bd",
                                                         "#8c564b", "#e377c2", "#637939", "#bcbd22", "#17becf"};
constexpr const char* kBindingColour = "#e0001b";
constexpr const char* kMarginColour = "#333333";
constexpr const char* kOutlierColour = "#9e9e9e";
constexpr const char* kObstacleColour = "#c62828";
constexpr const char* kInitialColour = "#1565c0";
constexpr const char* kDesiredColour = "#2e7d32";
constexpr const char* kIntermediateColour = "#757575";

const char* FeatureColour(int point) {
  return kFeatureColours[static_cast<std::size_t>(point) % kFeatureColours.size()];
}

// ---------------------------------------------------------------------------
// Lenient reading: nullptr or nullopt for anything absent or malformed.

const Json* Member(const Json* object, const char* key) {
  if (object == nullptr || !object->is_object()) return nullptr;
  const auto it = object->find(key);
  return it == object->end() ? nullptr : &*it;
}

std::size_t Size(const Json* array) { return array != nullptr && array->is_array() ? array->size() : 0; }

const Json* Element(const Json* array, std::size_t index) {
  if (index >= Size(array)) return nullptr;
  return &(*array)[index];
}

std::optional<double> Number(const Json* value) {
  if (value == nullptr || !value->is_number()) return std::nullopt;
  const double x = value->get<double>();
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

// A non-negative integer that fits an int.
std::optional<int> Index(const Json* value) {
  if (value == nullptr || !value->is_number_integer()) return std::nullopt;
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (value->is_number_unsigned()) {
    const auto u = value->get<std::uint64_t>();
    return u <= kMax ? std::optional<int>(static_cast<int>(u)) : std::nullopt;
  }
  const auto i = value->get<std::int64_t>();
  return i >= 0 && static_cast<std::uint64_t>(i) <= kMax ? std::optional<int>(static_cast<int>(i)) : std::nullopt;
}

std::optional<bool> Bool(const Json* value) {
  if (value == nullptr || !value->is_boolean()) return std::nullopt;
  return value->get<bool>();
}

template <int N>
std::optional<Eigen::Matrix<double, N, 1>> Vector(const Json* value) {
  if (Size(value) != N) return std::nullopt;
  Eigen::Matrix<double, N, 1> vector;
  for (int i = 0; i < N; ++i) {
    const std::optional<double> x = Number(Element(value, static_cast<std::size_t>(i)));
    if (!x) return std::nullopt;
    vector(i) = *x;
  }
  return vector;
}

std::optional<Eigen::Matrix3d> MatrixRows(const Json* value) {
  if (Size(value) != 3) return std::nullopt;
  Eigen::Matrix3d matrix;
  for (int r = 0; r < 3; ++r) {
    const std::optional<Eigen::Vector3d> row = Vector<3>(Element(value, static_cast<std::size_t>(r)));
    if (!row) return std::nullopt;
    matrix.row(r) = row->transpose();
  }
  return matrix;
}

// Text from the plan as printable ASCII (anything else becomes '?'), at most
// 48 characters.
std::string Printable(std::string_view text) {
  constexpr std::size_t kMaxLabel = 48;
  std::string label;
  for (const char c : text.substr(0, kMaxLabel)) label += (c >= 0x20 && c <= 0x7e) ? c : '?';
  if (text.size() > kMaxLabel) label += "...";
  return label;
}

// A string field as Printable text; `fallback` when absent or not a string.
std::string Label(const Json* value, const char* fallback) {
  if (value == nullptr || !value->is_string()) return fallback;
  return Printable(value->get_ref<const std::string&>());
}

// ---------------------------------------------------------------------------
// What the picture needs from a plan.

struct CameraData {
  std::string model = "camera";
  std::optional<Eigen::Vector2d> size_px;  // width, height; both positive
  bool has_intrinsics = false;             // fx, fy nonzero, cx, cy present
  double fx = 1.0, fy = 1.0, cx = 0.0, cy = 0.0;
  double dead_zone_radius_px = 0.0;
};

struct ObstacleData {
  int index = 0;
  Eigen::Vector3d center_initial;
  double safe_distance = 0.0;
};

struct TargetData {
  int index = 0;
  Eigen::Vector3d point_initial;
  bool inlier = true;
};

struct PoseData {
  Eigen::Matrix3d R_initial_camera;
  Eigen::Vector3d t_initial_camera;
};

struct FeatureData {
  int point = 0;
  std::vector<std::optional<Eigen::Vector2d>> pixels;  // aligned with the samples
};

// A constraint minimum of plan_codec.h (a "margins" entry or the binding one).
struct MinimumData {
  std::string kind;
  std::optional<double> value, required, slack, w;
  std::optional<int> index;
  std::string side;  // image atoms only
};

struct PlotData {
  std::string status = "unknown";
  std::string method = "unknown";
  std::string solver;
  bool metric = true;
  bool has_depth = true;
  CameraData camera;
  double image_margin_px = 0.0;
  std::vector<ObstacleData> obstacles;
  std::size_t workspace_half_spaces = 0;
  std::vector<TargetData> targets;
  std::optional<Eigen::Matrix3d> R_initial_desired;
  std::optional<Eigen::Vector3d> t_initial_desired;
  std::vector<std::optional<PoseData>> samples;  // w = k / (N - 1)
  std::vector<FeatureData> features;
  bool has_image_trajectories = false;
  std::vector<MinimumData> margins;
  std::optional<MinimumData> binding;
};

CameraData ReadCamera(const Json* camera) {
  CameraData data;
  data.model = Label(Member(camera, "model"), "camera");
  const std::optional<double> width = Number(Member(camera, "width"));
  const std::optional<double> height = Number(Member(camera, "height"));
  if (width && height && *width > 0.0 && *height > 0.0) data.size_px = Eigen::Vector2d(*width, *height);
  const std::optional<double> fx = Number(Member(camera, "fx")), fy = Number(Member(camera, "fy"));
  const std::optional<double> cx = Number(Member(camera, "cx")), cy = Number(Member(camera, "cy"));
  if (fx && fy && cx && cy && *fx != 0.0 && *fy != 0.0) {
    data.has_intrinsics = true;
    data.fx = *fx;
    data.fy = *fy;
    data.cx = *cx;
    data.cy = *cy;
  }
  data.dead_zone_radius_px = std::max(0.0, Number(Member(camera, "dead_zone_radius_px")).value_or(0.0));
  return data;
}

void ReadConstraints(const Json* constraints, PlotData& data) {
  data.image_margin_px = Number(Member(constraints, "image_margin_px")).value_or(0.0);
  const Json* obstacles = Member(constraints, "obstacles");
  for (std::size_t k = 0; k < Size(obstacles); ++k) {
    const Json* obstacle = Element(obstacles, k);
    const std::optional<Eigen::Vector3d> center = Vector<3>(Member(obstacle, "center_m"));
    const std::optional<double> safe = Number(Member(obstacle, "safe_distance_m"));
    if (center && safe) data.obstacles.push_back({static_cast<int>(k), *center, std::max(0.0, *safe)});
  }
  data.workspace_half_spaces = Size(Member(constraints, "workspace"));
}

void ReadEstimate(const Json* estimate, PlotData& data) {
  data.has_depth = Bool(Member(estimate, "has_depth")).value_or(true);
  data.R_initial_desired = MatrixRows(Member(estimate, "R_initial_desired"));
  data.t_initial_desired = Vector<3>(Member(estimate, "t_initial_desired"));
  const Json* points = Member(estimate, "points_initial");
  const Json* inliers = Member(estimate, "inliers");
  for (std::size_t i = 0; i < Size(points); ++i) {
    const std::optional<Eigen::Vector3d> point = Vector<3>(Element(points, i));
    if (!point) continue;
    const bool inlier = Bool(Element(inliers, i)).value_or(true);
    data.targets.push_back({static_cast<int>(i), *point, inlier});
  }
}

void ReadTrajectory(const Json* trajectory, PlotData& data) {
  const Json* samples = Member(trajectory, "samples");
  for (std::size_t k = 0; k < Size(samples); ++k) {
    const Json* sample = Element(samples, k);
    const std::optional<Eigen::Matrix3d> R = MatrixRows(Member(sample, "R"));
    const std::optional<Eigen::Vector3d> t = Vector<3>(Member(sample, "t"));
    data.samples.push_back(R && t ? std::optional<PoseData>(PoseData{*R, *t}) : std::nullopt);
  }
}

void ReadImageTrajectories(const Json* trajectories, PlotData& data) {
  data.has_image_trajectories = trajectories != nullptr && trajectories->is_array();
  for (std::size_t i = 0; i < Size(trajectories); ++i) {
    const Json* entry = Element(trajectories, i);
    FeatureData feature;
    feature.point = Index(Member(entry, "point")).value_or(static_cast<int>(i));
    const Json* pixels = Member(entry, "pixels");
    for (std::size_t k = 0; k < Size(pixels); ++k) feature.pixels.push_back(Vector<2>(Element(pixels, k)));
    data.features.push_back(std::move(feature));
  }
}

MinimumData ReadMinimum(const Json* entry, std::string kind) {
  MinimumData minimum;
  minimum.kind = std::move(kind);
  minimum.value = Number(Member(entry, "value"));
  minimum.required = Number(Member(entry, "required"));
  minimum.slack = Number(Member(entry, "slack"));
  minimum.w = Number(Member(entry, "w"));
  minimum.index = Index(Member(entry, "index"));
  minimum.side = Label(Member(entry, "side"), "");
  return minimum;
}

// The order of the kinds in the header: the picture's own first.
int KindRank(const std::string& kind) {
  constexpr std::array<const char*, 5> kOrder = {"image_px", "dead_zone_px", "depth_m", "obstacle_m", "workspace_m"};
  const auto it = std::find(kOrder.begin(), kOrder.end(), kind);
  return static_cast<int>(it - kOrder.begin());
}

void ReadMargins(const Json* plan, PlotData& data) {
  const Json* margins = Member(plan, "margins");
  if (margins != nullptr && margins->is_object()) {
    for (const auto& [kind, entry] : margins->items()) data.margins.push_back(ReadMinimum(&entry, Printable(kind)));
    std::stable_sort(data.margins.begin(), data.margins.end(),
                     [](const MinimumData& a, const MinimumData& b) { return KindRank(a.kind) < KindRank(b.kind); });
  }
  const Json* binding = Member(Member(plan, "certificate"), "binding");
  if (binding != nullptr && binding->is_object())
    data.binding = ReadMinimum(binding, Label(Member(binding, "kind"), "?"));
}

PlotData ReadPlotData(const Json& plan) {
  PlotData data;
  data.status = Label(Member(&plan, "status"), "unknown");
  data.method = Label(Member(&plan, "method"), "unknown");
  const Json* solver = Member(&plan, "solver");
  if (solver != nullptr) {
    data.solver = Label(Member(solver, "name"), "?") + " (" + Label(Member(solver, "status"), "?") + ")";
  }
  data.metric = Bool(Member(&plan, "metric")).value_or(true);
  data.camera = ReadCamera(Member(&plan, "camera"));
  ReadConstraints(Member(&plan, "constraints"), data);
  ReadEstimate(Member(&plan, "estimate"), data);
  ReadTrajectory(Member(&plan, "trajectory"), data);
  ReadImageTrajectories(Member(&plan, "image_trajectories"), data);
  ReadMargins(&plan, data);
  return data;
}

// Linear interpolation at w of a sequence sampled at w_k = k / (n - 1);
// value_at(k) is an optional. Falls back to the nearer defined neighbour.
template <class Value, class ValueAt>
std::optional<Value> InterpolateAt(std::size_t n, double w, const ValueAt& value_at) {
  if (n == 0) return std::nullopt;
  if (n == 1) return value_at(0);
  const double f = std::clamp(w, 0.0, 1.0) * static_cast<double>(n - 1);
  const auto k0 = std::min(static_cast<std::size_t>(std::floor(f)), n - 1);
  const std::size_t k1 = std::min(k0 + 1, n - 1);
  const std::optional<Value> a = value_at(k0);
  const std::optional<Value> b = value_at(k1);
  if (a && b) return Value(*a + (f - static_cast<double>(k0)) * (*b - *a));
  return a ? a : b;
}

std::optional<Eigen::Vector3d> CameraCentreAt(const PlotData& data, double w) {
  return InterpolateAt<Eigen::Vector3d>(data.samples.size(), w, [&](std::size_t k) -> std::optional<Eigen::Vector3d> {
    if (!data.samples[k]) return std::nullopt;
    return data.samples[k]->t_initial_camera;
  });
}

std::optional<Eigen::Vector2d> PixelAt(const FeatureData& feature, double w) {
  return InterpolateAt<Eigen::Vector2d>(feature.pixels.size(), w, [&](std::size_t k) { return feature.pixels[k]; });
}

const FeatureData* FindFeature(const PlotData& data, std::optional<int> point) {
  if (!point) return nullptr;
  for (const FeatureData& feature : data.features) {
    if (feature.point == *point) return &feature;
  }
  return nullptr;
}

bool IsImageKind(const std::string& kind) { return kind == "image_px" || kind == "dead_zone_px"; }

bool IsFeatureKind(const std::string& kind) {
  return kind == "image_px" || kind == "depth_m" || kind == "dead_zone_px";
}

bool SameMinimum(const MinimumData& a, const std::optional<MinimumData>& b) {
  return b && a.kind == b->kind && a.index == b->index && a.w == b->w;
}

// ---------------------------------------------------------------------------
// Text and numbers.

std::string Escape(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

// Fixed notation with `decimals`, trailing zeros dropped; locale-independent.
std::string Fixed(double x, int decimals) {
  if (!std::isfinite(x)) x = 0.0;
  x = std::clamp(x, -kMaxCoordinate, kMaxCoordinate);
  std::array<char, 64> buffer{};
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), x, std::chars_format::fixed, decimals);
  if (error != std::errc()) return "0";
  std::string text(buffer.data(), end);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text == "-0" ? "0" : text;
}

// A scale factor: nine significant digits (SVG numbers may have an exponent).
std::string Significant(double x) {
  std::array<char, 64> buffer{};
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), x, std::chars_format::general, 9);
  return error == std::errc() && std::isfinite(x) ? std::string(buffer.data(), end) : "1";
}

// A coordinate or length in the SVG.
std::string Num(double x) { return Fixed(x, 3); }

// A value for a person: one decimal from 10 up, three below, scientific when tiny or huge.
std::string Quantity(double x) {
  const double magnitude = std::abs(x);
  if (magnitude != 0.0 && (magnitude < 1e-3 || magnitude >= 1e6)) {
    std::array<char, 64> buffer{};
    const auto [end, error] =
        std::to_chars(buffer.data(), buffer.data() + buffer.size(), x, std::chars_format::scientific, 2);
    return error == std::errc() ? std::string(buffer.data(), end) : "?";
  }
  return Fixed(x, magnitude >= 10.0 ? 1 : 3);
}

std::string Point2(const Eigen::Vector2d& q) { return Num(q.x()) + " " + Num(q.y()); }

// A "+" of half-size a centred at c.
std::string CrossPath(const Eigen::Vector2d& c, double a) {
  std::string d = "M" + Point2(c - Eigen::Vector2d(a, 0.0));
  d += " L" + Point2(c + Eigen::Vector2d(a, 0.0));
  d += " M" + Point2(c - Eigen::Vector2d(0.0, a));
  d += " L" + Point2(c + Eigen::Vector2d(0.0, a));
  return d;
}

std::string Attr(const char* name, std::string_view value) {
  return std::string(" ") + name + "=\"" + Escape(value) + "\"";
}
std::string Attr(const char* name, double value) { return Attr(name, Num(value)); }
std::string Attr(const char* name, int value) { return Attr(name, std::to_string(value)); }

std::string TextElement(double x, double y, std::string_view text, const std::string& attributes = "") {
  return "<text" + Attr("x", x) + Attr("y", y) + attributes + ">" + Escape(text) + "</text>\n";
}

// Characters of UTF-8 text (continuation bytes not counted).
std::size_t CharCount(std::string_view text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

double TextWidth(std::string_view text, double font_size) {
  return static_cast<double>(CharCount(text)) * kCharWidth * font_size;
}

// Joins items with " · " into lines of at most max_chars characters (an item
// longer than that gets a line of its own).
std::vector<std::string> WrapItems(const std::vector<std::string>& items, std::size_t max_chars) {
  std::vector<std::string> lines;
  std::string line;
  for (const std::string& item : items) {
    if (!line.empty() && CharCount(line) + 3 + CharCount(item) > max_chars) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " · ") + item;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// The unit of the plan's lengths (plan_codec.h): metres, units of
// |t_initial_desired|, or none for a pure rotation (points are bearings).
std::string LengthUnit(const PlotData& data) {
  if (data.metric) return "m";
  return data.has_depth ? "|t|" : "";
}

// The display name and unit of a constraint kind of plan_codec.h.
std::pair<std::string, std::string> KindNameAndUnit(const std::string& kind, const std::string& length_unit) {
  if (kind == "image_px") return {"image", "px"};
  if (kind == "dead_zone_px") return {"dead zone", "px"};
  if (kind == "depth_m") return {"depth", length_unit};
  if (kind == "obstacle_m") return {"obstacle", length_unit};
  if (kind == "workspace_m") return {"workspace", length_unit};
  return {kind, ""};
}

const char* IndexNoun(const std::string& kind) {
  if (kind == "obstacle_m") return "obstacle";
  if (kind == "workspace_m") return "half-space";
  return "point";
}

// "image 149.6 px ≥ 5 (point 6, bottom, w = 1)"; with the slack when asked.
std::string DescribeMinimum(const MinimumData& m, const std::string& length_unit, bool with_slack) {
  const auto [name, unit] = KindNameAndUnit(m.kind, length_unit);
  std::string text = name;
  if (m.value) text += " " + Quantity(*m.value) + (unit.empty() ? "" : " " + unit);
  if (m.required) text += " ≥ " + Quantity(*m.required);
  if (with_slack && m.slack) text += ", slack " + Quantity(*m.slack);
  std::vector<std::string> where;
  if (m.index) where.push_back(std::string(IndexNoun(m.kind)) + " " + std::to_string(*m.index));
  if (!m.side.empty()) where.push_back(m.side);
  if (m.w) where.push_back("w = " + Fixed(*m.w, 3));
  for (std::size_t i = 0; i < where.size(); ++i) text += (i == 0 ? " (" : ", ") + where[i];
  if (!where.empty()) text += ")";
  return text;
}

// ---------------------------------------------------------------------------
// Geometry helpers.

struct Bounds2 {
  double x0 = std::numeric_limits<double>::infinity(), y0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity(), y1 = -std::numeric_limits<double>::infinity();

  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  void Include(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
  void Include(const Bounds2& other) {
    if (other.empty()) return;
    Include(other.x0, other.y0);
    Include(other.x1, other.y1);
  }
  Bounds2 Intersect(const Bounds2& other) const {
    Bounds2 result;
    result.x0 = std::max(x0, other.x0);
    result.y0 = std::max(y0, other.y0);
    result.x1 = std::min(x1, other.x1);
    result.y1 = std::min(y1, other.y1);
    return result;
  }
  Bounds2 Grown(double dx, double dy) const { return Bounds2{x0 - dx, y0 - dy, x1 + dx, y1 + dy}; }
};

// The top-left corner of a panel (its title row); the plot area follows.
struct PanelBox {
  double x = 0.0;
  double y = 0.0;
  double PlotTop() const { return y + kTitleHeight; }
  double LegendTop() const { return PlotTop() + kPanelHeight; }
};

// A legend row: symbol + text items laid out left to right, wrapping once
// past the panel width.
class LegendWriter {
 public:
  LegendWriter(const PanelBox& box, std::string& svg) : box_(box), svg_(svg), x_(box.x) {}

  // `symbol` is SVG drawn in a 16 x 12 cell whose centre is (0, 0).
  void Item(const std::string& symbol, std::string_view text) {
    const double width = 22.0 + TextWidth(text, kSmallFontSize) + 14.0;
    if (x_ > box_.x && x_ + width > box_.x + kPanelWidth) {
      x_ = box_.x;
      row_ += 1;
    }
    const double y = box_.LegendTop() + 14.0 + row_ * 17.0;
    svg_ += "<g" + Attr("transform", "translate(" + Num(x_ + 8.0) + " " + Num(y - 4.0) + ")") + ">" + symbol + "</g>\n";
    svg_ += TextElement(x_ + 22.0, y, text, Attr("font-size", kSmallFontSize));
    x_ += width;
  }

 private:
  const PanelBox& box_;
  std::string& svg_;
  double x_;
  int row_ = 0;
};

// ---------------------------------------------------------------------------
// The image panel, drawn in pixel coordinates inside a transformed group.

struct PixelFrame {
  Bounds2 extent;      // pixels shown
  double scale = 1.0;  // screen units per pixel
  double offset_x = 0.0, offset_y = 0.0;
  // A screen length (stroke, marker size) in pixels.
  double Px(double screen) const { return screen / scale; }
};

Bounds2 SensorBounds(const CameraData& camera) {
  if (!camera.size_px) return {};
  return Bounds2{-0.5, -0.5, camera.size_px->x() - 0.5, camera.size_px->y() - 0.5};
}

Bounds2 PixelBounds(const PlotData& data) {
  Bounds2 bounds;
  for (const FeatureData& feature : data.features) {
    for (const std::optional<Eigen::Vector2d>& p : feature.pixels) {
      if (p) bounds.Include(p->x(), p->y());
    }
  }
  return bounds;
}

// The sensor plus where the trajectories go near it; the data alone without
// an image size; a VGA frame when there is nothing.
Bounds2 ImageExtent(const PlotData& data) {
  const Bounds2 sensor = SensorBounds(data.camera);
  const Bounds2 pixels = PixelBounds(data);
  if (!sensor.empty()) {
    Bounds2 extent = sensor;
    const Bounds2 overscan = sensor.Grown(kImageOverscan * sensor.width(), kImageOverscan * sensor.height());
    extent.Include(pixels.Intersect(overscan));
    return extent;
  }
  if (!pixels.empty()) {
    const double grow = 0.05 * std::max({pixels.width(), pixels.height(), 1.0});
    return pixels.Grown(grow, grow);
  }
  return Bounds2{-0.5, -0.5, 639.5, 479.5};
}

PixelFrame FitPixels(const PlotData& data, const PanelBox& box) {
  PixelFrame frame;
  frame.extent = ImageExtent(data);
  const double width = std::max(frame.extent.width(), 1e-9);
  const double height = std::max(frame.extent.height(), 1e-9);
  frame.scale = std::min(kPanelWidth / width, kPanelHeight / height);
  frame.offset_x = box.x + 0.5 * (kPanelWidth - width * frame.scale) - frame.extent.x0 * frame.scale;
  frame.offset_y = box.PlotTop() + 0.5 * (kPanelHeight - height * frame.scale) - frame.extent.y0 * frame.scale;
  return frame;
}

std::string StrokeAttributes(const char* colour, double width) {
  return Attr("fill", "none") + Attr("stroke", colour) + Attr("stroke-width", width);
}

void AppendSensor(const PlotData& data, const PixelFrame& frame, std::string& svg) {
  const Bounds2 sensor = SensorBounds(data.camera);
  if (!sensor.empty()) {
    svg += "<rect class=\"image-border\"" + Attr("x", sensor.x0) + Attr("y", sensor.y0) +
           Attr("width", sensor.width()) + Attr("height", sensor.height()) + Attr("fill", "#f7f7f7") +
           Attr("stroke", "#222222") + Attr("stroke-width", frame.Px(1.2)) + "/>\n";
  }
  const double m = data.image_margin_px;
  if (data.camera.size_px && m > 0.0) {
    const double width = data.camera.size_px->x() - 1.0 - 2.0 * m;
    const double height = data.camera.size_px->y() - 1.0 - 2.0 * m;
    if (width > 0.0 && height > 0.0) {
      svg += "<rect class=\"image-margin\"" + Attr("x", m) + Attr("y", m) + Attr("width", width) +
             Attr("height", height) + StrokeAttributes("#555555", frame.Px(1.0)) +
             Attr("stroke-dasharray", Num(frame.Px(6.0)) + " " + Num(frame.Px(4.0))) + "/>\n";
    }
  }
  const CameraData& camera = data.camera;
  if (!camera.has_intrinsics) return;
  if (camera.dead_zone_radius_px > 0.0) {
    svg += "<circle class=\"dead-zone\"" + Attr("cx", camera.cx) + Attr("cy", camera.cy) +
           Attr("r", camera.dead_zone_radius_px) + Attr("fill", "#000000") + Attr("fill-opacity", "0.08") +
           Attr("stroke", "#555555") + Attr("stroke-width", frame.Px(1.0)) +
           Attr("stroke-dasharray", Num(frame.Px(4.0)) + " " + Num(frame.Px(3.0))) + "/>\n";
  }
  svg += "<path class=\"principal-point\"" + Attr("d", CrossPath({camera.cx, camera.cy}, frame.Px(5.0))) +
         StrokeAttributes("#999999", frame.Px(1.0)) + "/>\n";
}

// The side of the margin rectangle an image atom bounds, drawn over it.
void AppendBindingSide(const PlotData& data, const PixelFrame& frame, std::string& svg) {
  if (!data.binding || data.binding->kind != "image_px" || !data.camera.size_px) return;
  const double m = data.image_margin_px;
  const double right = data.camera.size_px->x() - 1.0 - m;
  const double bottom = data.camera.size_px->y() - 1.0 - m;
  const std::string& side = data.binding->side;
  double x0 = m, y0 = m, x1 = right, y1 = bottom;
  if (side == "left") {
    x1 = m;
  } else if (side == "right") {
    x0 = right;
  } else if (side == "top") {
    y1 = m;
  } else if (side == "bottom") {
    y0 = bottom;
  } else {
    return;
  }
  svg += "<line class=\"binding-side\"" + Attr("x1", x0) + Attr("y1", y0) + Attr("x2", x1) + Attr("y2", y1) +
         Attr("stroke", kBindingColour) + Attr("stroke-width", frame.Px(2.5)) + "/>\n";
}

// The path data of a feature's trajectory: a null pixel ends a subpath; a
// lone pixel is a zero-length segment (a dot with round caps).
std::string TrajectoryPathData(const FeatureData& feature) {
  std::string d;
  std::optional<Eigen::Vector2d> subpath_start;
  int subpath_points = 0;
  const auto close_lone_point = [&] {
    if (subpath_points == 1) d += " L" + Num(subpath_start->x()) + " " + Num(subpath_start->y());
  };
  for (const std::optional<Eigen::Vector2d>& p : feature.pixels) {
    if (!p) {
      close_lone_point();
      subpath_points = 0;
      continue;
    }
    const std::string point = Num(p->x()) + " " + Num(p->y());
    if (subpath_points == 0) {
      d += (d.empty() ? "M" : " M") + point;
      subpath_start = p;
    } else {
      d += " L" + point;
    }
    ++subpath_points;
  }
  close_lone_point();
  return d;
}

void AppendFeature(const FeatureData& feature, const PixelFrame& frame, std::string& svg) {
  const char* colour = FeatureColour(feature.point);
  svg += "<path class=\"feature-trajectory\"" + Attr("data-point", feature.point) +
         Attr("d", TrajectoryPathData(feature)) + StrokeAttributes(colour, frame.Px(1.6)) +
         Attr("stroke-linejoin", "round") + Attr("stroke-linecap", "round") + "/>\n";
  if (!feature.pixels.empty() && feature.pixels.front()) {
    const Eigen::Vector2d& p = *feature.pixels.front();
    svg += "<circle class=\"initial-marker\"" + Attr("data-point", feature.point) + Attr("cx", p.x()) +
           Attr("cy", p.y()) + Attr("r", frame.Px(5.0)) + Attr("fill", "#ffffff") + Attr("fill-opacity", "0.7") +
           Attr("stroke", colour) + Attr("stroke-width", frame.Px(1.8)) + "/>\n";
    svg += TextElement(p.x() + frame.Px(7.0), p.y() - frame.Px(6.0), std::to_string(feature.point),
                       Attr("font-size", frame.Px(kSmallFontSize)) + Attr("fill", colour));
  }
  if (!feature.pixels.empty() && feature.pixels.back()) {
    const Eigen::Vector2d& p = *feature.pixels.back();
    const double a = frame.Px(4.5);
    const std::string d = "M" + Num(p.x() - a) + " " + Num(p.y() - a) + " L" + Num(p.x() + a) + " " + Num(p.y() + a) +
                          " M" + Num(p.x() - a) + " " + Num(p.y() + a) + " L" + Num(p.x() + a) + " " + Num(p.y() - a);
    svg += "<path class=\"desired-marker\"" + Attr("data-point", feature.point) + Attr("data-u", p.x()) +
           Attr("data-v", p.y()) + Attr("d", d) + StrokeAttributes(colour, frame.Px(2.2)) +
           Attr("stroke-linecap", "round") + "/>\n";
  }
}

// A ring where a feature-kind minimum occurs, with its label.
void AppendImageMinimum(const PlotData& data, const MinimumData& m, bool binding, const PixelFrame& frame,
                        std::string& svg) {
  const FeatureData* feature = FindFeature(data, m.index);
  if (feature == nullptr || !m.w) return;
  const std::optional<Eigen::Vector2d> p = PixelAt(*feature, *m.w);
  if (!p) return;
  const char* colour = binding ? kBindingColour : kMarginColour;
  svg += std::string("<circle class=\"") + (binding ? "binding-marker" : "margin-marker") + "\"" +
         Attr("data-kind", m.kind) + Attr("cx", p->x()) + Attr("cy", p->y()) + Attr("r", frame.Px(binding ? 11 : 8)) +
         StrokeAttributes(colour, frame.Px(binding ? 2.5 : 1.2)) +
         (binding ? "" : Attr("stroke-dasharray", Num(frame.Px(3.0)) + " " + Num(frame.Px(2.0)))) + "/>\n";
  const std::string label = (binding ? "binding: " : "min ") + KindNameAndUnit(m.kind, LengthUnit(data)).first;
  const bool left = p->x() > frame.extent.x0 + 0.75 * frame.extent.width();
  svg += TextElement(p->x() + frame.Px(left ? -13.0 : 13.0), p->y() + frame.Px(binding ? 4.0 : 16.0), label,
                     Attr("font-size", frame.Px(kSmallFontSize)) + Attr("fill", colour) +
                         (left ? Attr("text-anchor", "end") : std::string()));
}

void AppendImageMinima(const PlotData& data, const PixelFrame& frame, std::string& svg) {
  for (const MinimumData& m : data.margins) {
    if (IsImageKind(m.kind) && !SameMinimum(m, data.binding)) AppendImageMinimum(data, m, false, frame, svg);
  }
  if (data.binding && IsFeatureKind(data.binding->kind)) AppendImageMinimum(data, *data.binding, true, frame, svg);
}

std::string ImagePanelTitle(const PlotData& data) {
  std::string title = "image: " + data.camera.model;
  if (data.camera.size_px) title += " " + Num(data.camera.size_px->x()) + " × " + Num(data.camera.size_px->y()) + " px";
  title += " · planned feature trajectories";
  if (!data.has_image_trajectories) title += " (none in this plan)";
  return title;
}

std::string CircleSymbol(const char* colour, double r, const std::string& extra = "") {
  return "<circle r=\"" + Num(r) + "\"" + StrokeAttributes(colour, 1.6) + extra + "/>";
}

void AppendImageLegend(const PlotData& data, const PanelBox& box, std::string& svg) {
  LegendWriter legend(box, svg);
  legend.Item(CircleSymbol("#333333", 4.5), "initial (w = 0)");
  legend.Item("<path d=\"M-4 -4 L4 4 M-4 4 L4 -4\"" + StrokeAttributes("#333333", 2.0) + "/>", "desired (w = 1)");
  legend.Item("<path d=\"M-8 2 Q0 -8 8 2\"" + StrokeAttributes(kFeatureColours[0], 1.6) + "/>",
              "planned trajectory (colour: feature)");
  if (data.image_margin_px > 0.0) {
    legend.Item(
        "<line x1=\"-8\" y1=\"0\" x2=\"8\" y2=\"0\"" + StrokeAttributes("#555555", 1.0) + " stroke-dasharray=\"4 2\"/>",
        "margin " + Quantity(data.image_margin_px) + " px");
  }
  if (data.camera.dead_zone_radius_px > 0.0) {
    legend.Item("<circle r=\"5\" fill=\"#000000\" fill-opacity=\"0.08\" stroke=\"#555555\" stroke-dasharray=\"2 1\"/>",
                "dead zone " + Quantity(data.camera.dead_zone_radius_px) + " px");
  }
  legend.Item(CircleSymbol(kMarginColour, 5.0, " stroke-dasharray=\"2 1.5\""), "smallest margin");
  legend.Item(CircleSymbol(kBindingColour, 5.5, ""), "binding constraint");
}

void AppendImagePanel(const PlotData& data, const PanelBox& box, std::string& svg) {
  const PixelFrame frame = FitPixels(data, box);
  svg += "<g class=\"image-panel\">\n";
  svg += TextElement(box.x, box.y + 15.0, ImagePanelTitle(data), Attr("font-weight", "bold"));
  svg += "<g" +
         Attr("transform", "translate(" + Num(frame.offset_x) + " " + Num(frame.offset_y) + ") scale(" +
                               Significant(frame.scale) + ")") +
         ">\n";
  const Bounds2& e = frame.extent;
  svg += "<defs><clipPath id=\"vsplan-image-clip\"><rect" + Attr("x", e.x0) + Attr("y", e.y0) +
         Attr("width", e.width()) + Attr("height", e.height()) + "/></clipPath></defs>\n";
  AppendSensor(data, frame, svg);
  AppendBindingSide(data, frame, svg);
  svg += "<g clip-path=\"url(#vsplan-image-clip)\">\n";
  for (const FeatureData& feature : data.features) AppendFeature(feature, frame, svg);
  AppendImageMinima(data, frame, svg);
  svg += "</g>\n</g>\n";
  if (!data.has_image_trajectories) {
    svg += TextElement(box.x + 0.5 * kPanelWidth, box.PlotTop() + 0.5 * kPanelHeight,
                       "no planned trajectory in this plan", Attr("text-anchor", "middle") + Attr("fill", "#666666"));
  }
  AppendImageLegend(data, box, svg);
  svg += "</g>\n";
}

// ---------------------------------------------------------------------------
// The path panel: a fixed oblique orthographic view, fitted to the panel.

// Screen axes of the view (right, down), orthonormal, in the initial camera
// frame. The viewer looks from the right of, above and behind the initial
// camera: x points right and a little down, y (down) down, z (forward)
// recedes to the upper right, 62 degrees from x on the screen.
struct ObliqueView {
  Eigen::Vector3d right;
  Eigen::Vector3d down;

  static ObliqueView Make() {
    const Eigen::Vector3d toward_viewer = Eigen::Vector3d(0.6, -0.8, -1.0).normalized();
    const Eigen::Vector3d down = (Eigen::Vector3d::UnitY() - toward_viewer.y() * toward_viewer).normalized();
    return ObliqueView{down.cross(-toward_viewer), down};
  }
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const { return {right.dot(p), down.dot(p)}; }
};

struct ScreenFit {
  ObliqueView view;
  double scale = 1.0;  // screen units per scene unit
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();

  Eigen::Vector2d operator()(const Eigen::Vector3d& p) const { return offset + scale * view.Project(p); }
};

struct Frustum {
  double w = 0.0;
  std::string label;
  const char* colour = kIntermediateColour;
  Eigen::Vector3d apex;
  std::array<Eigen::Vector3d, 4> corners;  // top-left, top-right, bottom-right, bottom-left of the image
};

// Normalized image-plane corners (x, y at z = 1) of the sensor.
std::array<Eigen::Vector2d, 4> SensorCornerRays(const CameraData& camera) {
  double left = -0.5, right = 0.5, top = -0.375, bottom = 0.375;
  if (camera.has_intrinsics && camera.size_px) {
    const auto clamp = [](double x) { return std::clamp(x, -kMaxFrustumSlope, kMaxFrustumSlope); };
    left = clamp((-0.5 - camera.cx) / camera.fx);
    right = clamp((camera.size_px->x() - 0.5 - camera.cx) / camera.fx);
    top = clamp((-0.5 - camera.cy) / camera.fy);
    bottom = clamp((camera.size_px->y() - 0.5 - camera.cy) / camera.fy);
  }
  return {Eigen::Vector2d(left, top), Eigen::Vector2d(right, top), Eigen::Vector2d(right, bottom),
          Eigen::Vector2d(left, bottom)};
}

Frustum MakeFrustum(const CameraData& camera, const PoseData& pose, double depth, double w) {
  Frustum frustum;
  frustum.w = w;
  frustum.apex = pose.t_initial_camera;
  const std::array<Eigen::Vector2d, 4> rays = SensorCornerRays(camera);
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d corner_camera = depth * Eigen::Vector3d(rays[i].x(), rays[i].y(), 1.0);
    frustum.corners[i] = pose.t_initial_camera + pose.R_initial_camera * corner_camera;
  }
  return frustum;
}

// Frusta at the samples nearest kFrustumWs; without samples, the initial
// camera and the estimated desired one.
std::vector<Frustum> MakeFrusta(const PlotData& data, double depth) {
  std::vector<Frustum> frusta;
  const std::size_t n = data.samples.size();
  std::vector<std::size_t> used;
  for (const double w : kFrustumWs) {
    if (n == 0) break;
    const auto k = static_cast<std::size_t>(std::lround(w * static_cast<double>(n - 1)));
    if (!data.samples[k] || std::find(used.begin(), used.end(), k) != used.end()) continue;
    used.push_back(k);
    const double w_k = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
    Frustum frustum = MakeFrustum(data.camera, *data.samples[k], depth, w_k);
    frustum.label = "w = " + Fixed(w_k, 2);
    frustum.colour = k == 0 ? kInitialColour : (k == n - 1 ? kDesiredColour : kIntermediateColour);
    frusta.push_back(std::move(frustum));
  }
  if (n == 0 && data.R_initial_desired && data.t_initial_desired) {
    frusta.push_back(MakeFrustum(data.camera, {Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()}, depth, 0.0));
    frusta.back().label = "initial";
    frusta.back().colour = kInitialColour;
    frusta.push_back(MakeFrustum(data.camera, {*data.R_initial_desired, *data.t_initial_desired}, depth, 1.0));
    frusta.back().label = "desired (estimate)";
    frusta.back().colour = kDesiredColour;
  }
  return frusta;
}

std::vector<Eigen::Vector3d> CameraCentres(const PlotData& data) {
  std::vector<Eigen::Vector3d> centres;
  for (const std::optional<PoseData>& pose : data.samples) {
    if (pose) centres.push_back(pose->t_initial_camera);
  }
  if (centres.empty() && data.t_initial_desired) centres = {Eigen::Vector3d::Zero(), *data.t_initial_desired};
  return centres;
}

// The length of the diagonal of the box around the camera centres, targets
// and obstacles (with the initial camera); 1 when that is empty or a point.
double SceneExtent(const PlotData& data, const std::vector<Eigen::Vector3d>& centres) {
  Eigen::AlignedBox3d box(Eigen::Vector3d::Zero());
  for (const Eigen::Vector3d& c : centres) box.extend(c);
  for (const TargetData& target : data.targets) box.extend(target.point_initial);
  for (const ObstacleData& o : data.obstacles) {
    box.extend(o.center_initial + Eigen::Vector3d::Constant(o.safe_distance));
    box.extend(o.center_initial - Eigen::Vector3d::Constant(o.safe_distance));
  }
  const double extent = box.diagonal().norm();
  return std::isfinite(extent) && extent > 1e-12 ? std::min(extent, kMaxCoordinate) : 1.0;
}

ScreenFit FitScene(const PlotData& data, const std::vector<Eigen::Vector3d>& centres,
                   const std::vector<Frustum>& frusta, double axis_length, const PanelBox& box) {
  ScreenFit fit;
  fit.view = ObliqueView::Make();
  Bounds2 bounds;
  const auto include = [&](const Eigen::Vector3d& p, double radius) {
    const Eigen::Vector2d q = fit.view.Project(p);
    bounds.Include(q.x() - radius, q.y() - radius);
    bounds.Include(q.x() + radius, q.y() + radius);
  };
  include(Eigen::Vector3d::Zero(), 0.0);
  for (int axis = 0; axis < 3; ++axis) include(axis_length * Eigen::Vector3d::Unit(axis), 0.0);
  for (const Eigen::Vector3d& c : centres) include(c, 0.0);
  for (const Frustum& f : frusta) {
    for (const Eigen::Vector3d& corner : f.corners) include(corner, 0.0);
  }
  for (const TargetData& target : data.targets) include(target.point_initial, 0.0);
  for (const ObstacleData& o : data.obstacles) include(o.center_initial, o.safe_distance);
  const double width = std::max(bounds.width(), 1e-12);
  const double height = std::max(bounds.height(), 1e-12);
  fit.scale = std::min((kPanelWidth - 2.0 * kPathInset) / width, (kPanelHeight - 2.0 * kPathInset) / height);
  const Eigen::Vector2d centre(0.5 * (bounds.x0 + bounds.x1), 0.5 * (bounds.y0 + bounds.y1));
  fit.offset = Eigen::Vector2d(box.x + 0.5 * kPanelWidth, box.PlotTop() + 0.5 * kPanelHeight) - fit.scale * centre;
  return fit;
}

std::string LineElement(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& attributes) {
  return "<line" + Attr("x1", a.x()) + Attr("y1", a.y()) + Attr("x2", b.x()) + Attr("y2", b.y()) + attributes + "/>\n";
}

void AppendAxes(const ScreenFit& fit, double axis_length, std::string& svg) {
  const Eigen::Vector2d origin = fit(Eigen::Vector3d::Zero());
  constexpr std::array<const char*, 3> kNames = {"x", "y", "z"};
  svg += "<g class=\"axes\">\n";
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector2d end = fit(axis_length * Eigen::Vector3d::Unit(axis));
    svg += LineElement(origin, end, Attr("stroke", "#444444") + Attr("stroke-width", 1.2));
    const Eigen::Vector2d direction =
        (end - origin).norm() > 1e-9 ? Eigen::Vector2d((end - origin).normalized()) : Eigen::Vector2d(1.0, 0.0);
    const Eigen::Vector2d label = end + 9.0 * direction + Eigen::Vector2d(0.0, 4.0);
    svg += TextElement(label.x(), label.y(), kNames[static_cast<std::size_t>(axis)],
                       Attr("font-size", kSmallFontSize) + Attr("text-anchor", "middle") + Attr("fill", "#444444"));
  }
  svg += "</g>\n";
}

void AppendObstacles(const PlotData& data, const ScreenFit& fit, std::string& svg) {
  for (const ObstacleData& o : data.obstacles) {
    const Eigen::Vector2d c = fit(o.center_initial);
    const bool binding = data.binding && data.binding->kind == "obstacle_m" && data.binding->index == o.index;
    svg += "<circle class=\"obstacle\"" + Attr("data-index", o.index) + Attr("cx", c.x()) + Attr("cy", c.y()) +
           Attr("r", o.safe_distance * fit.scale) + Attr("fill", kObstacleColour) + Attr("fill-opacity", "0.12") +
           Attr("stroke", binding ? kBindingColour : kObstacleColour) + Attr("stroke-width", binding ? 2.0 : 1.0) +
           "/>\n";
    const std::string cross = CrossPath(c, 3.0);
    svg += "<path" + Attr("d", cross) + StrokeAttributes(kObstacleColour, 1.0) + "/>\n";
    svg += TextElement(c.x() + 5.0, c.y() - 5.0, "obstacle " + std::to_string(o.index),
                       Attr("font-size", kSmallFontSize) + Attr("fill", kObstacleColour));
  }
}

void AppendTargets(const PlotData& data, const ScreenFit& fit, std::string& svg) {
  const Eigen::Vector2d origin = fit(Eigen::Vector3d::Zero());
  for (const TargetData& target : data.targets) {
    const Eigen::Vector2d p = fit(target.point_initial);
    if (!data.has_depth) svg += LineElement(origin, p, Attr("stroke", "#cccccc") + Attr("stroke-width", 0.8));
    const char* colour = target.inlier ? FeatureColour(target.index) : kOutlierColour;
    svg += "<circle class=\"target-point\"" + Attr("data-point", target.index) + Attr("cx", p.x()) + Attr("cy", p.y()) +
           Attr("r", 3.5) + Attr("fill", target.inlier ? colour : "none") + Attr("stroke", colour) +
           Attr("stroke-width", 1.2) + "/>\n";
  }
}

void AppendCameraPath(const std::vector<Eigen::Vector3d>& centres, bool planned, const ScreenFit& fit,
                      std::string& svg) {
  if (centres.empty()) return;
  std::string points;
  for (const Eigen::Vector3d& c : centres) {
    if (!points.empty()) points += ' ';
    points += Num(fit(c).x());
    points += ',';
    points += Num(fit(c).y());
  }
  if (planned) {
    svg += "<polyline class=\"camera-path\"" + Attr("points", points) + StrokeAttributes("#111111", 1.8) +
           Attr("stroke-linejoin", "round") + "/>\n";
  } else {
    svg += "<polyline class=\"estimate-baseline\"" + Attr("points", points) + StrokeAttributes("#777777", 1.2) +
           Attr("stroke-dasharray", "5 4") + "/>\n";
  }
}

void AppendFrustum(const Frustum& f, const ScreenFit& fit, std::string& svg) {
  const Eigen::Vector2d apex = fit(f.apex);
  std::array<Eigen::Vector2d, 4> c;
  for (std::size_t i = 0; i < 4; ++i) c[i] = fit(f.corners[i]);
  std::string d;
  for (const Eigen::Vector2d& corner : c) d += "M" + Point2(apex) + " L" + Point2(corner) + " ";
  d += "M" + Point2(c[0]) + " L" + Point2(c[1]) + " L" + Point2(c[2]) + " L" + Point2(c[3]) + " Z";
  svg += "<g class=\"frustum\"" + Attr("data-w", f.w) + ">";
  svg += "<path" + Attr("d", d) + Attr("fill", f.colour) + Attr("fill-opacity", "0.06") + Attr("stroke", f.colour) +
         Attr("stroke-width", 1.1) + Attr("stroke-linejoin", "round") + "/>";
  // The top edge of the image (y up in the camera) drawn thick, for the roll.
  svg += "<line" + Attr("x1", c[0].x()) + Attr("y1", c[0].y()) + Attr("x2", c[1].x()) + Attr("y2", c[1].y()) +
         Attr("stroke", f.colour) + Attr("stroke-width", 2.6) + "/>";
  const Eigen::Vector2d label = 0.5 * (c[1] + c[2]);
  svg += "</g>\n" +
         TextElement(label.x() + 4.0, label.y(), f.label, Attr("font-size", kSmallFontSize) + Attr("fill", f.colour));
}

// A small label beside p, to its right, or to its left in the right quarter
// of the panel (so that it stays inside).
std::string SideLabel(const Eigen::Vector2d& p, const PanelBox& box, double dy, std::string_view text,
                      const char* colour) {
  const bool left = p.x() > box.x + 0.75 * kPanelWidth;
  return TextElement(
      p.x() + (left ? -10.0 : 10.0), p.y() + dy, text,
      Attr("font-size", kSmallFontSize) + Attr("fill", colour) + (left ? Attr("text-anchor", "end") : std::string()));
}

// The camera at a minimum's w, joined to what it is measured against (an
// obstacle centre, a target point for depth), ringed and labelled.
void AppendPathMinimum(const PlotData& data, const MinimumData& m, bool binding, const ScreenFit& fit,
                       const PanelBox& box, std::string& svg) {
  if (!m.w) return;
  const std::optional<Eigen::Vector3d> camera = CameraCentreAt(data, *m.w);
  if (!camera) return;
  std::optional<Eigen::Vector3d> other;
  for (const ObstacleData& o : data.obstacles) {
    if (m.kind == "obstacle_m" && m.index == o.index) other = o.center_initial;
  }
  for (const TargetData& t : data.targets) {
    if (m.kind == "depth_m" && m.index == t.index) other = t.point_initial;
  }
  const char* colour = binding ? kBindingColour : kMarginColour;
  const Eigen::Vector2d p = fit(*camera);
  if (other) {
    svg += LineElement(p, fit(*other),
                       Attr("stroke", colour) + Attr("stroke-width", 1.2) + Attr("stroke-dasharray", "4 3"));
  }
  svg += std::string("<circle class=\"") + (binding ? "binding-marker" : "margin-marker") + "\"" +
         Attr("data-kind", m.kind) + Attr("cx", p.x()) + Attr("cy", p.y()) + Attr("r", binding ? 7.0 : 5.5) +
         StrokeAttributes(colour, binding ? 2.2 : 1.2) + "/>\n";
  const auto [name, unit] = KindNameAndUnit(m.kind, LengthUnit(data));
  std::string label = std::string(binding ? "binding: " : "min ") + (m.kind == "obstacle_m" ? "clearance" : name);
  // Image-side values are read in the image panel; here only where on the path.
  if (m.value && !IsImageKind(m.kind)) label += " " + Quantity(*m.value) + (unit.empty() ? "" : " " + unit);
  label += " (w = " + Fixed(*m.w, 2) + ")";
  svg += SideLabel(p, box, binding ? -8.0 : 14.0, label, colour);
}

void AppendPathMinima(const PlotData& data, const ScreenFit& fit, const PanelBox& box, std::string& svg) {
  for (const MinimumData& m : data.margins) {
    if ((m.kind == "obstacle_m" || m.kind == "workspace_m") && !SameMinimum(m, data.binding))
      AppendPathMinimum(data, m, false, fit, box, svg);
  }
  if (data.binding) AppendPathMinimum(data, *data.binding, true, fit, box, svg);
}

// 1, 2 or 5 times a power of ten, at most `length`.
double NiceLength(double length) {
  if (!(length > 0.0) || !std::isfinite(length)) return 1.0;
  const double power = std::pow(10.0, std::floor(std::log10(length)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * power <= length) return step * power;
  }
  return power;
}

// A scale bar in the bottom-right corner of the plot area (the initial
// camera, and so the axes, tend to sit lower left in this view).
void AppendScaleBar(const PlotData& data, const ScreenFit& fit, const PanelBox& box, std::string& svg) {
  const double length = NiceLength(0.2 * kPanelWidth / fit.scale);
  const std::string label = Quantity(length) + " " + (data.has_depth ? LengthUnit(data) : "(unit bearings)");
  const double x1 = box.x + kPanelWidth - 12.0;
  const double x0 = x1 - length * fit.scale;
  const double y = box.PlotTop() + kPanelHeight - 12.0;
  std::string d = "M" + Num(x0) + " " + Num(y - 4.0);
  d += " L" + Num(x0) + " " + Num(y);
  d += " L" + Num(x1) + " " + Num(y);
  d += " L" + Num(x1) + " " + Num(y - 4.0);
  svg += "<path class=\"scale-bar\"" + Attr("d", d) + StrokeAttributes("#222222", 1.2) + "/>\n";
  svg += TextElement(x0 - 6.0, y, label, Attr("font-size", kSmallFontSize) + Attr("text-anchor", "end"));
}

void AppendPathLegend(const PlotData& data, const PanelBox& box, std::string& svg) {
  LegendWriter legend(box, svg);
  legend.Item("<line x1=\"-8\" y1=\"0\" x2=\"8\" y2=\"0\"" + StrokeAttributes("#111111", 1.8) + "/>",
              "camera centre t(w)");
  legend.Item("<path d=\"M-8 0 L6 -5 L6 5 Z\"" + StrokeAttributes(kInitialColour, 1.1) + "/>",
              "camera at w = 0 (blue) … 1 (green); thick edge: image top");
  legend.Item("<circle r=\"3.5\" fill=\"" + std::string(kFeatureColours[0]) + "\"/>",
              data.has_depth ? "target points (hollow: outliers)" : "target bearings (no depth)");
  if (!data.obstacles.empty()) {
    legend.Item("<circle r=\"5\" fill=\"" + std::string(kObstacleColour) + "\" fill-opacity=\"0.12\" stroke=\"" +
                    kObstacleColour + "\"/>",
                "obstacle (radius: safe distance)");
  }
  if (data.workspace_half_spaces > 0) {
    legend.Item("", "workspace: " + std::to_string(data.workspace_half_spaces) + " half-spaces (not drawn)");
  }
}

void AppendPathPanel(const PlotData& data, const PanelBox& box, std::string& svg) {
  const std::vector<Eigen::Vector3d> centres = CameraCentres(data);
  const double extent = SceneExtent(data, centres);
  const std::vector<Frustum> frusta =
      MakeFrusta(data, (data.has_depth ? kFrustumFraction : kRotationFrustumFraction) * extent);
  const double axis_length = kAxisFraction * extent;
  const ScreenFit fit = FitScene(data, centres, frusta, axis_length, box);
  svg += "<g class=\"path-panel\">\n";
  svg += TextElement(box.x, box.y + 15.0, "3D camera path · oblique view of the initial camera frame",
                     Attr("font-weight", "bold"));
  svg += "<rect" + Attr("x", box.x) + Attr("y", box.PlotTop()) + Attr("width", kPanelWidth) +
         Attr("height", kPanelHeight) + StrokeAttributes("#dddddd", 1.0) + "/>\n";
  AppendAxes(fit, axis_length, svg);
  AppendObstacles(data, fit, svg);
  AppendTargets(data, fit, svg);
  AppendCameraPath(centres, !data.samples.empty(), fit, svg);
  for (const Frustum& frustum : frusta) AppendFrustum(frustum, fit, svg);
  AppendPathMinima(data, fit, box, svg);
  AppendScaleBar(data, fit, box, svg);
  if (data.samples.empty()) {
    svg += TextElement(box.x + 0.5 * kPanelWidth, box.PlotTop() + 16.0, "no planned trajectory in this plan",
                       Attr("text-anchor", "middle") + Attr("fill", "#666666"));
  }
  AppendPathLegend(data, box, svg);
  svg += "</g>\n";
}

// ---------------------------------------------------------------------------
// The document.

std::vector<std::string> HeaderLines(const PlotData& data, std::size_t max_chars) {
  std::vector<std::string> first = {"vsplan plan", "status: " + data.status, "method: " + data.method};
  if (!data.solver.empty()) first.push_back("solver: " + data.solver);
  const std::string unit = LengthUnit(data);
  first.push_back(unit.empty() ? "pure rotation: bearings, no lengths" : "lengths in " + unit);
  std::vector<std::string> margins;
  for (const MinimumData& m : data.margins) margins.push_back(DescribeMinimum(m, unit, false));
  if (margins.empty()) margins.push_back("none in this plan");
  margins.front() = "smallest margins: " + margins.front();
  const std::string binding =
      "binding: " + (data.binding ? DescribeMinimum(*data.binding, unit, true) : std::string("none"));
  std::vector<std::string> lines = WrapItems(first, max_chars);
  for (const std::string& line : WrapItems(margins, max_chars)) lines.push_back(line);
  lines.push_back(binding);
  return lines;
}

const char* StatusColour(const std::string& status) {
  if (status == "certified") return "#2e7d32";
  if (status == "unknown") return "#9e9e9e";
  return kBindingColour;
}

std::string RenderDocument(const PlotData& data, PlotView view) {
  const bool image = view != PlotView::kPath;
  const bool path = view != PlotView::kImage;
  const int panels = (image ? 1 : 0) + (path ? 1 : 0);
  const double width = 2.0 * kPad + panels * kPanelWidth + (panels - 1) * kPanelGap;
  const auto max_chars = static_cast<std::size_t>((width - 2.0 * kPad - 16.0) / (kCharWidth * kFontSize));
  const std::vector<std::string> header = HeaderLines(data, max_chars);
  const double panel_top = kPad + static_cast<double>(header.size()) * kLineHeight + 6.0;
  const double height = panel_top + kTitleHeight + kPanelHeight + kLegendHeight + kPad;
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"" + Attr("width", width) + Attr("height", height) +
         Attr("viewBox", "0 0 " + Num(width) + " " + Num(height)) + Attr("font-family", "sans-serif") +
         Attr("font-size", kFontSize) + ">\n";
  svg += "<title>" + Escape("vsplan plan (" + data.status + ", " + data.method + ")") + "</title>\n";
  svg += "<rect" + Attr("width", width) + Attr("height", height) + Attr("fill", "#ffffff") + "/>\n";
  svg += "<g class=\"header\">\n<circle" + Attr("cx", kPad + 5.0) + Attr("cy", kPad + 8.0) + Attr("r", 5.0) +
         Attr("fill", StatusColour(data.status)) + "/>\n";
  for (std::size_t i = 0; i < header.size(); ++i) {
    svg += TextElement(kPad + 16.0, kPad + 12.5 + static_cast<double>(i) * kLineHeight, header[i],
                       i == 0 ? Attr("font-weight", "bold") : std::string());
  }
  svg += "</g>\n";
  PanelBox box{kPad, panel_top};
  if (image) {
    AppendImagePanel(data, box, svg);
    box.x += kPanelWidth + kPanelGap;
  }
  if (path) AppendPathPanel(data, box, svg);
  svg += "</svg>\n";
  return svg;
}

// What is returned if rendering itself fails (memory): still a valid SVG.
std::string FallbackSvg() {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"400\" height=\"40\" "
         "viewBox=\"0 0 400 40\"><text x=\"10\" y=\"25\" font-family=\"sans-serif\">"
         "vsplan: the plan could not be drawn</text></svg>\n";
}

}  // namespace

std::optional<PlotView> ParsePlotView(std::string_view text) {
  if (text == "image") return PlotView::kImage;
  if (text == "path") return PlotView::kPath;
  if (text == "both") return PlotView::kBoth;
  return std::nullopt;
}

std::string RenderPlanSvg(const nlohmann::json& plan, PlotView view) {
  // The readers never throw; this only contains allocation failures, so that
  // no exception leaves the api layer.
  try {
    return RenderDocument(ReadPlotData(plan), view);
  } catch (...) {
    return FallbackSvg();
  }
}

}  // namespace vsplan::api
