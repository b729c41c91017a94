#include "vsplan/core/sim/synthetic_scene.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "rotation_only.h"
#include "two_view_geometry.h"
#include "vsplan/core/base/result.h"

namespace vsplan {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------
// Rendering.

// The seeded pixel noise of a scene. One engine for the whole scene; each call
// to Add draws u first, then v (never both inside one expression: the order of
// evaluation of function arguments is unspecified in C++).
class NoiseSource {
 public:
  explicit NoiseSource(const PixelNoise& noise)
      : distribution_(noise.distribution),
        magnitude_(noise.magnitude_px),
        engine_(noise.seed),
        uniform_(-noise.magnitude_px, noise.magnitude_px),
        gaussian_(0.0, noise.magnitude_px > 0.0 ? noise.magnitude_px : 1.0) {
    VSPLAN_CHECK(std::isfinite(noise.magnitude_px) && noise.magnitude_px >= 0.0);
  }

  Eigen::Vector2d Add(const Eigen::Vector2d& pixel) {
    // A zero magnitude adds nothing; skipping it also keeps a zero sigma away
    // from std::normal_distribution (whose precondition is sigma > 0).
    if (distribution_ == NoiseDistribution::kNone || magnitude_ == 0.0) return pixel;
    const double du = Draw();
    const double dv = Draw();
    return pixel + Eigen::Vector2d(du, dv);
  }

 private:
  double Draw() { return distribution_ == NoiseDistribution::kUniform ? uniform_(engine_) : gaussian_(engine_); }

  NoiseDistribution distribution_;
  double magnitude_;
  std::mt19937_64 engine_;
  std::uniform_real_distribution<double> uniform_;
  std::normal_distribution<double> gaussian_;
};

// The noisy pixel of point `index` in one view, or the error naming the point.
Result<Eigen::Vector2d> RenderPixel(const UnifiedCamera& camera, const Eigen::Vector3d& p_camera, std::size_t index,
                                    const char* view, NoiseSource& noise) {
  const std::optional<Eigen::Vector2d> clean = camera.Project(p_camera);
  if (!clean) {
    return Error{ErrorCode::kPixelNotBackProjectable,
                 "point " + std::to_string(index) + " is not projectable in the " + view + " view"};
  }
  const Eigen::Vector2d pixel = noise.Add(*clean);
  if (!camera.IsInImage(pixel)) {
    char where[96];
    std::snprintf(where, sizeof(where), ": (%.3f, %.3f)", pixel.x(), pixel.y());
    return Error{ErrorCode::kPixelOutOfImage,
                 "point " + std::to_string(index) + " leaves the " + view + " image" + where};
  }
  return pixel;
}

// ---------------------------------------------------------------------------
// Random scenes. All draws come from one std::mt19937_64 seeded with the
// scene seed, in program order.

double Uniform(std::mt19937_64& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

// Always one draw, so that the stream does not depend on the probability.
bool Bernoulli(std::mt19937_64& rng, double probability) {
  const double u = Uniform(rng, 0.0, 1.0);
  return probability >= 1.0 || u < probability;
}

// Uniform on the unit sphere (Archimedes: z uniform in [-1, 1]).
Eigen::Vector3d RandomUnitVector(std::mt19937_64& rng) {
  const double z = Uniform(rng, -1.0, 1.0);
  const double azimuth = Uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const double radius = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {radius * std::cos(azimuth), radius * std::sin(azimuth), z};
}

// SplitMix64 finalizer (Steele, Lea, Flood 2014): decorrelates the noise seed
// from the scene seed.
std::uint64_t MixSeed(std::uint64_t seed) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The field of view is drawn, not the focal length: a pinhole with fx in
// [250, 900] px on a 640 px wide image has a horizontal half-angle theta in
// [19.6, 52] degrees. A unified camera widens it by up to 60 % (theta up to
// 83 degrees, inside the image disk for every xi) and fx then follows from
// the image of a ray at theta: x = sin(theta) / (cos(theta) + xi). Its
// resolution at the centre, fx / (1 + xi) px per radian, is therefore lower
// than the pinhole's. 1280x960 images (20 %) scale fx by 2.
CameraIntrinsics RandomCamera(std::mt19937_64& rng, const RandomSceneOptions& options) {
  CameraIntrinsics camera;
  const bool large = Bernoulli(rng, 0.2);
  camera.width = large ? 1280 : 640;
  camera.height = large ? 960 : 480;
  const bool pinhole = options.max_xi <= 0.0 || Bernoulli(rng, 0.3);
  camera.xi = pinhole ? 0.0 : Uniform(rng, 0.0, options.max_xi);
  const double pinhole_fx = Uniform(rng, 250.0, 900.0);
  const double half_width = 0.5 * camera.width;
  const double half_angle = std::atan(320.0 / pinhole_fx) * (1.0 + 0.6 * std::min(camera.xi, 1.0));
  camera.fx = half_width * (std::cos(half_angle) + camera.xi) / std::sin(half_angle);
  camera.fy = camera.fx * (1.0 + Uniform(rng, -0.03, 0.03));
  camera.cx = 0.5 * (camera.width - 1) + Uniform(rng, -0.05, 0.05) * camera.width;
  camera.cy = 0.5 * (camera.height - 1) + Uniform(rng, -0.05, 0.05) * camera.height;
  return camera;
}

// Calibration error: fx, fy scaled by (1 + e), e uniform in [-max, max]; the
// principal point moved by up to max * 0.2 * fx (resp. fy); xi exact.
CameraIntrinsics PerturbCamera(std::mt19937_64& rng, const CameraIntrinsics& truth, double max_error) {
  CameraIntrinsics estimate = truth;
  estimate.fx = truth.fx * (1.0 + Uniform(rng, -max_error, max_error));
  estimate.fy = truth.fy * (1.0 + Uniform(rng, -max_error, max_error));
  estimate.cx = truth.cx + Uniform(rng, -max_error, max_error) * 0.2 * truth.fx;
  estimate.cy = truth.cy + Uniform(rng, -max_error, max_error) * 0.2 * truth.fy;
  return estimate;
}

// Gaussian pixel noise with sigma uniform in [0, max]; none in 10 % of scenes.
PixelNoise RandomNoise(std::mt19937_64& rng, std::uint64_t scene_seed, double max_noise_px) {
  PixelNoise noise;
  noise.seed = MixSeed(scene_seed);
  if (Bernoulli(rng, 0.1)) return noise;
  noise.magnitude_px = Uniform(rng, 0.0, max_noise_px);
  noise.distribution = noise.magnitude_px > 0.0 ? NoiseDistribution::kGaussian : NoiseDistribution::kNone;
  return noise;
}

struct TargetDraw {
  std::vector<Eigen::Vector3d> points_initial;
  Eigen::Vector3d center_initial;
  double distance = 0.0;                                // of the centre along the optical axis, m
  std::optional<Eigen::Vector3d> plane_normal_initial;  // planar targets only
};

// The smallest angle between the optical axis and the rays of the four image
// edge midpoints, radians (90 degrees where an edge lies outside the image
// disk).
double HalfFieldOfView(const UnifiedCamera& camera) {
  const CameraIntrinsics& c = camera.intrinsics();
  const Eigen::Vector2d edges[] = {{c.cx, -0.5}, {c.cx, c.height - 0.5}, {-0.5, c.cy}, {c.width - 0.5, c.cy}};
  double smallest = 0.5 * std::numbers::pi;
  for (const Eigen::Vector2d& edge : edges) {
    if (const std::optional<Eigen::Vector3d> ray = camera.BackProject(edge))
      smallest = std::min(smallest, std::acos(std::clamp(ray->z(), -1.0, 1.0)));
  }
  return smallest;
}

// Target centre on the optical axis at D in [0.5, 1.5] m. Points in a box
// around it, or, planar, in a square on a plane through the centre whose
// normal is within 40 degrees of the optical axis. The box is 0.3 D deep; its
// lateral half-extent is max(0.15, U(0.35, 0.6) tan(min(fov / 2, 45 deg))) D,
// so that the target covers a good part of the image of a wide camera too
// (a fixed 0.3 D covers ~10 % of the width of a 160-degree fisheye), and never
// less than the 0.3 D of a narrow one.
TargetDraw RandomTarget(std::mt19937_64& rng, int num_points, bool planar, double half_field_of_view) {
  TargetDraw target;
  target.distance = Uniform(rng, 0.5, 1.5);
  target.center_initial = Eigen::Vector3d(0.0, 0.0, target.distance);
  const double cover = Uniform(rng, 0.35, 0.6);
  const double lateral =
      target.distance * std::max(0.15, cover * std::tan(std::min(half_field_of_view, 45.0 * kRadiansPerDegree)));
  const double depth = 0.15 * target.distance;
  Eigen::Matrix3d plane_frame = Eigen::Matrix3d::Identity();  // columns: u1, u2, normal
  if (planar) {
    const double tilt = Uniform(rng, 0.0, 40.0 * kRadiansPerDegree);
    const double azimuth = Uniform(rng, 0.0, 2.0 * std::numbers::pi);
    const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0.0);
    plane_frame = Eigen::AngleAxisd(tilt, axis).toRotationMatrix();
    target.plane_normal_initial = plane_frame.col(2);
  }
  target.points_initial.reserve(num_points);
  for (int j = 0; j < num_points; ++j) {
    const double a = Uniform(rng, -lateral, lateral);
    const double b = Uniform(rng, -lateral, lateral);
    const double c = planar ? 0.0 : Uniform(rng, -depth, depth);
    target.points_initial.push_back(target.center_initial + plane_frame * Eigen::Vector3d(a, b, c));
  }
  return target;
}

// The rotation whose z axis points along `forward`, x = e_y x z, y = z x x
// (no roll with respect to the initial camera). Precondition: forward not
// parallel to e_y.
Eigen::Matrix3d LookAt(const Eigen::Vector3d& forward) {
  Eigen::Matrix3d R;
  R.col(2) = forward.normalized();
  R.col(0) = Eigen::Vector3d::UnitY().cross(R.col(2)).normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

struct PoseDraw {
  Eigen::Matrix3d R_initial_desired;
  Eigen::Vector3d t_initial_desired_m;
  bool pure_rotation = false;
};

// Either a look-at of the target centre from a baseline of 0.1-0.6 D in a
// random direction, rolled by up to 60 degrees and perturbed by up to 5
// degrees in pitch and yaw; or (pure rotation) t = 0 and a rotation of up to
// 60 degrees about a random axis.
PoseDraw RandomDesiredPose(std::mt19937_64& rng, const TargetDraw& target, bool pure_rotation,
                           const RandomSceneOptions& options) {
  PoseDraw pose;
  if (pure_rotation) {
    pose.pure_rotation = true;
    const double angle = Uniform(rng, 0.0, 60.0 * kRadiansPerDegree);
    pose.R_initial_desired = Eigen::AngleAxisd(angle, RandomUnitVector(rng)).toRotationMatrix();
    pose.t_initial_desired_m.setZero();
    return pose;
  }
  const double baseline = Uniform(rng, options.min_baseline_ratio, options.max_baseline_ratio) * target.distance;
  pose.t_initial_desired_m = baseline * RandomUnitVector(rng);
  // The centre is at depth D and |t| <= 0.6 D, so `forward` has z >= 0.4 D:
  // never parallel to e_y.
  const Eigen::Vector3d forward = target.center_initial - pose.t_initial_desired_m;
  const double roll = Uniform(rng, -60.0, 60.0) * kRadiansPerDegree;
  const double pitch = Uniform(rng, -5.0, 5.0) * kRadiansPerDegree;
  const double yaw = Uniform(rng, -5.0, 5.0) * kRadiansPerDegree;
  pose.R_initial_desired = LookAt(forward) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                           Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return pose;
}

// Acceptance thresholds of a random scene.
constexpr double kMinDepthM = 0.3;  // header: depth 0.3-2 m in both views
constexpr double kMaxDepthM = 2.0;
constexpr double kMinBorderPx = 10.0;
// Noise of more than 6 sigma is below 1e-8 per coordinate: rendering the
// scene then fails with kPixelOutOfImage practically never.
constexpr double kBorderPerNoiseSigma = 6.0;
constexpr double kMinSingularValueRatio = 0.1;  // thinnest / widest extent of the points
constexpr double kMinDepthSpreadRatio = 0.15;   // of D, non-planar targets
constexpr double kMaxPlaneViewingAngleDeg = 75.0;
constexpr int kMaxAttempts = 1000;

bool InsideWithBorder(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel, double border) {
  return pixel.x() >= border - 0.5 && pixel.y() >= border - 0.5 && pixel.x() <= camera.width - 0.5 - border &&
         pixel.y() <= camera.height - 0.5 - border;
}

bool SeenWell(const UnifiedCamera& camera, const Eigen::Vector3d& p_camera, double border) {
  if (!(p_camera.z() >= kMinDepthM && p_camera.z() <= kMaxDepthM)) return false;
  const std::optional<Eigen::Vector2d> pixel = camera.Project(p_camera);
  return pixel && InsideWithBorder(camera.intrinsics(), *pixel, border);
}

// Singular values of the centred point cloud, largest first.
Eigen::Vector3d SpreadSingularValues(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(points.size(), 3);
  for (std::size_t j = 0; j < points.size(); ++j) centred.row(j) = (points[j] - mean).transpose();
  return Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
}

bool WellConditioned(const TargetDraw& target, const PoseDraw& pose) {
  const Eigen::Vector3d s = SpreadSingularValues(target.points_initial);
  if (target.plane_normal_initial) {
    if (s(1) < kMinSingularValueRatio * s(0)) return false;  // collinear
    // The plane must not be seen edge-on from the desired camera.
    const Eigen::Vector3d to_center = target.center_initial - pose.t_initial_desired_m;
    return std::abs(target.plane_normal_initial->dot(to_center.normalized())) >=
           std::cos(kMaxPlaneViewingAngleDeg * kRadiansPerDegree);
  }
  if (s(2) < kMinSingularValueRatio * s(0)) return false;  // nearly coplanar
  double min_z = std::numeric_limits<double>::infinity();
  double max_z = -min_z;
  for (const Eigen::Vector3d& p : target.points_initial) {
    min_z = std::min(min_z, p.z());
    max_z = std::max(max_z, p.z());
  }
  return max_z - min_z >= kMinDepthSpreadRatio * target.distance;
}

// A translating scene must be told from a pure rotation: the best rotation
// explaining the true bearings leaves an RMS transfer error of at least
// kMinParallaxPx (otherwise it is, to any estimator, a rotation at 1 px of noise).
constexpr double kMinParallaxPx = 3.0;

bool HasParallax(const UnifiedCamera& camera, const TargetDraw& target, const PoseDraw& pose) {
  if (pose.pure_rotation) return true;
  std::vector<BearingPair> pairs;
  std::vector<int> indices;
  for (const Eigen::Vector3d& p_initial : target.points_initial) {
    const Eigen::Vector3d p_desired = pose.R_initial_desired.transpose() * (p_initial - pose.t_initial_desired_m);
    const Eigen::Vector3d f_initial = p_initial.normalized(), f_desired = p_desired.normalized();
    pairs.push_back({f_initial, f_desired, camera.PixelsPerRadian(f_initial), camera.PixelsPerRadian(f_desired)});
    indices.push_back(static_cast<int>(indices.size()));
  }
  const Eigen::Matrix3d R = FitRotation(pairs, indices);
  double sum_squared = 0.0;
  for (const BearingPair& pair : pairs) sum_squared += std::pow(RotationTransferErrorPx(R, pair), 2);
  return std::sqrt(sum_squared / static_cast<double>(pairs.size())) >= kMinParallaxPx;
}

bool Acceptable(const UnifiedCamera& camera, double border, const TargetDraw& target, const PoseDraw& pose) {
  const Eigen::Matrix3d R_desired_initial = pose.R_initial_desired.transpose();
  for (const Eigen::Vector3d& p_initial : target.points_initial) {
    if (!SeenWell(camera, p_initial, border)) return false;
    if (!SeenWell(camera, R_desired_initial * (p_initial - pose.t_initial_desired_m), border)) return false;
  }
  return WellConditioned(target, pose) && HasParallax(camera, target, pose);
}

}  // namespace

Result<EstimationProblem> RenderEstimationProblem(const SyntheticScene& scene) {
  if (std::optional<Error> error = ValidateIntrinsics(scene.camera_true)) {
    error->message = "camera_true: " + error->message;
    return WithFieldPrefix(*error, "/camera_true");
  }
  const UnifiedCamera camera(scene.camera_true);
  NoiseSource noise(scene.noise);
  EstimationProblem problem;
  problem.camera = scene.camera_estimate;
  problem.camera_distance_m = scene.camera_distance_m;
  std::vector<Eigen::Vector3d> target_model_desired_m;
  const Eigen::Matrix3d R_desired_initial = scene.R_initial_desired.transpose();
  for (std::size_t j = 0; j < scene.points_initial_m.size(); ++j) {
    const Eigen::Vector3d& p_initial = scene.points_initial_m[j];
    const Eigen::Vector3d p_desired = R_desired_initial * (p_initial - scene.t_initial_desired_m);
    Result<Eigen::Vector2d> pixel_initial = RenderPixel(camera, p_initial, j, "initial", noise);
    if (!pixel_initial) return pixel_initial.error();
    Result<Eigen::Vector2d> pixel_desired = RenderPixel(camera, p_desired, j, "desired", noise);
    if (!pixel_desired) return pixel_desired.error();
    problem.pixels_initial.push_back(*pixel_initial);
    problem.pixels_desired.push_back(*pixel_desired);
    target_model_desired_m.push_back(p_desired);
  }
  if (scene.with_target_model) problem.target_model_desired_m = std::move(target_model_desired_m);
  return problem;
}

SyntheticScene GenerateRandomScene(std::uint64_t seed, const RandomSceneOptions& options) {
  VSPLAN_CHECK(options.min_points >= kMinCorrespondencesPlanar && options.min_points <= options.max_points);
  VSPLAN_CHECK(options.planar_probability >= 0.0 && options.planar_probability <= 1.0);
  VSPLAN_CHECK(options.pure_rotation_probability >= 0.0 && options.pure_rotation_probability <= 1.0);
  VSPLAN_CHECK(options.max_xi >= 0.0 && options.max_noise_px >= 0.0 && options.max_focal_error >= 0.0 &&
               options.max_focal_error < 1.0);

  std::mt19937_64 rng(seed);
  SyntheticScene scene;
  scene.camera_true = RandomCamera(rng, options);
  scene.camera_estimate = PerturbCamera(rng, scene.camera_true, options.max_focal_error);
  scene.noise = RandomNoise(rng, seed, options.max_noise_px);
  const UnifiedCamera camera(scene.camera_true);
  const double border = std::max(kMinBorderPx, kBorderPerNoiseSigma * options.max_noise_px);

  // The kind of scene is drawn once, so that rejection below cannot bias the
  // planar and pure-rotation fractions or the number of points; only the
  // geometry is redrawn until it is acceptable.
  // A translating camera and a non-planar target need the essential matrix,
  // hence at least 8 points (when max_points allows it).
  const bool planar = Bernoulli(rng, options.planar_probability);
  const bool pure_rotation = Bernoulli(rng, options.pure_rotation_probability);
  const int min_points = planar || pure_rotation
                             ? options.min_points
                             : std::min(options.max_points, std::max(options.min_points, kMinCorrespondencesEssential));
  const int num_points = std::uniform_int_distribution<int>(min_points, options.max_points)(rng);
  const double half_field_of_view = HalfFieldOfView(camera);
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const TargetDraw target = RandomTarget(rng, num_points, planar, half_field_of_view);
    const PoseDraw pose = RandomDesiredPose(rng, target, pure_rotation, options);
    if (!Acceptable(camera, border, target, pose)) continue;
    scene.points_initial_m = target.points_initial;
    scene.R_initial_desired = pose.R_initial_desired;
    scene.t_initial_desired_m = pose.t_initial_desired_m;
    // A pure rotation has no camera-centre distance a user could give (a zero
    // distance is not a valid scale).
    if (!pose.pure_rotation) scene.camera_distance_m = pose.t_initial_desired_m.norm();
    scene.with_target_model = false;
    return scene;
  }
  VSPLAN_CHECK(!"GenerateRandomScene: no acceptable scene within kMaxAttempts draws");
  return scene;  // unreachable
}

double RotationErrorDeg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::Matrix3d R = R_a.transpose() * R_b;
  // |vee((R - R^T) / 2)| = sin(angle), (trace - 1) / 2 = cos(angle): atan2 keeps
  // full relative precision at small angles, where acos of the trace loses it.
  const Eigen::Vector3d sine_axis(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double sine = 0.5 * sine_axis.norm();
  const double cosine = 0.5 * (R.trace() - 1.0);
  return std::atan2(sine, cosine) / kRadiansPerDegree;
}

double DirectionErrorDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // A zero vector has no direction: NaN, which fails every comparison.
  if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kRadiansPerDegree;
}

}  // namespace vsplan
