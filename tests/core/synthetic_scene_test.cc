// Rendering of synthetic scenes, the random scene generator, and the error
// metrics used by the estimation tests.

#include "vsplan/core/sim/synthetic_scene.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace vsplan {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

CameraIntrinsics HandCamera(double xi) {
  CameraIntrinsics c;
  c.fx = 500.0;
  c.fy = 490.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.skew = 0.5;
  c.xi = xi;
  c.width = 640;
  c.height = 480;
  return c;
}

// A 4 x 3 grid of points at about 1 m, seen from a desired camera moved
// 0.2 m right and 0.05 m back, turned 10 degrees about y and 5 about z.
SyntheticScene HandScene() {
  SyntheticScene scene;
  scene.camera_true = HandCamera(0.6);
  scene.camera_estimate = HandCamera(0.6);
  scene.camera_estimate.fx = 520.0;
  scene.camera_estimate.cy = 250.0;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      scene.points_initial_m.emplace_back(-0.15 + 0.1 * i, -0.1 + 0.1 * k, 1.0 + 0.05 * ((i + k) % 3));
  scene.R_initial_desired = (Eigen::AngleAxisd(10.0 / kDegreesPerRadian, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(5.0 / kDegreesPerRadian, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  scene.t_initial_desired_m = Eigen::Vector3d(0.2, 0.0, -0.05);
  scene.camera_distance_m = scene.t_initial_desired_m.norm();
  return scene;
}

// Many points spread over the image for noise statistics.
SyntheticScene ManyPointScene(NoiseDistribution distribution, double magnitude, std::uint64_t seed) {
  SyntheticScene scene = HandScene();
  scene.points_initial_m.clear();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2);
  std::uniform_real_distribution<double> depth(0.9, 1.2);
  for (int j = 0; j < 2500; ++j) {
    const double x = lateral(rng);
    const double y = lateral(rng);
    scene.points_initial_m.emplace_back(x, y, depth(rng));
  }
  scene.noise = {distribution, magnitude, seed};
  return scene;
}

// Noisy minus clean pixels, in the draw order (u, v initial, u, v desired, per point).
std::vector<double> NoiseSamples(const EstimationProblem& noisy, const EstimationProblem& clean) {
  std::vector<double> samples;
  for (std::size_t j = 0; j < noisy.pixels_initial.size(); ++j) {
    const Eigen::Vector2d di = noisy.pixels_initial[j] - clean.pixels_initial[j];
    const Eigen::Vector2d dd = noisy.pixels_desired[j] - clean.pixels_desired[j];
    samples.insert(samples.end(), {di.x(), di.y(), dd.x(), dd.y()});
  }
  return samples;
}

TEST(RenderEstimationProblemTest, NoiselessPixelsAreTheProjectionsOfTheTruth) {
  const SyntheticScene scene = HandScene();
  const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const UnifiedCamera camera(scene.camera_true);
  ASSERT_EQ(problem->pixels_initial.size(), scene.points_initial_m.size());
  ASSERT_EQ(problem->pixels_desired.size(), scene.points_initial_m.size());
  for (std::size_t j = 0; j < scene.points_initial_m.size(); ++j) {
    const Eigen::Vector3d& p_initial = scene.points_initial_m[j];
    // p_initial = R p_desired + t  =>  p_desired = R^T (p_initial - t).
    const Eigen::Vector3d p_desired = scene.R_initial_desired.transpose() * (p_initial - scene.t_initial_desired_m);
    // No noise is added: the pixels are the projections, bit for bit.
    EXPECT_EQ(problem->pixels_initial[j], *camera.Project(p_initial)) << j;
    EXPECT_EQ(problem->pixels_desired[j], *camera.Project(p_desired)) << j;
  }
}

TEST(RenderEstimationProblemTest, DesiredViewUsesTheDesiredCameraPose) {
  // A point on the desired camera's optical axis projects to its principal
  // point: checks the frame convention p_initial = R p_desired + t.
  SyntheticScene scene = HandScene();
  scene.points_initial_m = {scene.t_initial_desired_m + scene.R_initial_desired * Eigen::Vector3d(0, 0, 0.8)};
  const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  constexpr double kTolerancePx = 1e-9;  // rounding of R^T (R d + t - t)
  EXPECT_NEAR(problem->pixels_desired[0].x(), scene.camera_true.cx, kTolerancePx);
  EXPECT_NEAR(problem->pixels_desired[0].y(), scene.camera_true.cy, kTolerancePx);
}

TEST(RenderEstimationProblemTest, CopiesEstimateScaleAndTargetModel) {
  SyntheticScene scene = HandScene();
  Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  ASSERT_TRUE(problem.ok());
  EXPECT_EQ(problem->camera.fx, 520.0);  // camera_estimate, not camera_true
  EXPECT_EQ(problem->camera.cy, 250.0);
  EXPECT_EQ(problem->camera.xi, 0.6);
  ASSERT_TRUE(problem->camera_distance_m.has_value());
  EXPECT_EQ(*problem->camera_distance_m, *scene.camera_distance_m);
  EXPECT_FALSE(problem->target_model_desired_m.has_value());

  scene.with_target_model = true;
  scene.camera_distance_m.reset();
  problem = RenderEstimationProblem(scene);
  ASSERT_TRUE(problem.ok());
  EXPECT_FALSE(problem->camera_distance_m.has_value());
  ASSERT_TRUE(problem->target_model_desired_m.has_value());
  ASSERT_EQ(problem->target_model_desired_m->size(), scene.points_initial_m.size());
  constexpr double kToleranceM = 1e-15;  // one rotation and subtraction of O(1) m values
  for (std::size_t j = 0; j < scene.points_initial_m.size(); ++j) {
    // Mapped back to the initial frame the model gives the true points.
    const Eigen::Vector3d back =
        scene.R_initial_desired * (*problem->target_model_desired_m)[j] + scene.t_initial_desired_m;
    EXPECT_LE((back - scene.points_initial_m[j]).norm(), 4 * kToleranceM) << j;
  }
}

TEST(RenderEstimationProblemTest, NoiseIsReproducibleInSeed) {
  const auto render = [](std::uint64_t seed) {
    return RenderEstimationProblem(ManyPointScene(NoiseDistribution::kGaussian, 1.0, seed)).value();
  };
  const EstimationProblem a = render(5);
  const EstimationProblem b = render(5);
  const EstimationProblem c = render(6);
  int differing = 0;
  for (std::size_t j = 0; j < a.pixels_initial.size(); ++j) {
    EXPECT_EQ(a.pixels_initial[j], b.pixels_initial[j]);
    EXPECT_EQ(a.pixels_desired[j], b.pixels_desired[j]);
    if (a.pixels_initial[j] != c.pixels_initial[j] && a.pixels_desired[j] != c.pixels_desired[j]) ++differing;
  }
  EXPECT_EQ(differing, static_cast<int>(a.pixels_initial.size()));
}

TEST(RenderEstimationProblemTest, NoiseDrawOrderIsUThenVInitialThenDesiredPerPoint) {
  const double magnitude = 1.5;
  const SyntheticScene scene = ManyPointScene(NoiseDistribution::kUniform, magnitude, 1234);
  SyntheticScene clean_scene = scene;
  clean_scene.noise.distribution = NoiseDistribution::kNone;
  const EstimationProblem noisy = RenderEstimationProblem(scene).value();
  const EstimationProblem clean = RenderEstimationProblem(clean_scene).value();
  // The documented stream: one mt19937_64(seed), one uniform(-m, m).
  std::mt19937_64 engine(1234);
  std::uniform_real_distribution<double> uniform(-magnitude, magnitude);
  constexpr double kTolerancePx = 1e-12;  // (p + d) - p recovers d up to ulp(p)
  for (const double sample : NoiseSamples(noisy, clean)) {
    ASSERT_NEAR(sample, uniform(engine), kTolerancePx);
  }
}

TEST(RenderEstimationProblemTest, UniformNoiseStaysWithinMagnitude) {
  const double magnitude = 0.75;
  SyntheticScene scene = ManyPointScene(NoiseDistribution::kUniform, magnitude, 77);
  SyntheticScene clean_scene = scene;
  clean_scene.noise.distribution = NoiseDistribution::kNone;
  const std::vector<double> samples =
      NoiseSamples(RenderEstimationProblem(scene).value(), RenderEstimationProblem(clean_scene).value());
  constexpr double kRoundingPx = 1e-12;
  double largest = 0.0;
  for (const double d : samples) {
    EXPECT_LE(std::abs(d), magnitude + kRoundingPx);
    largest = std::max(largest, std::abs(d));
  }
  // 10000 uniform draws: the largest is within 1 % of the bound unless the
  // range is wrong (probability of failing by chance (0.99)^10000 ~ 2e-44).
  EXPECT_GT(largest, 0.99 * magnitude);
}

TEST(RenderEstimationProblemTest, GaussianNoiseHasTheRequestedSigma) {
  const double sigma = 1.3;
  SyntheticScene scene = ManyPointScene(NoiseDistribution::kGaussian, sigma, 2024);
  SyntheticScene clean_scene = scene;
  clean_scene.noise.distribution = NoiseDistribution::kNone;
  const std::vector<double> samples =
      NoiseSamples(RenderEstimationProblem(scene).value(), RenderEstimationProblem(clean_scene).value());
  double sum = 0.0;
  double sum_squares = 0.0;
  for (const double d : samples) {
    sum += d;
    sum_squares += d * d;
  }
  const double n = static_cast<double>(samples.size());
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_squares / n - mean * mean);
  // 10000 samples: the sample std has a standard error of sigma / sqrt(2 n)
  // = 0.7 %, the mean sigma / sqrt(n) = 1 %; 10 % is > 10 standard errors.
  EXPECT_NEAR(std_dev, sigma, 0.1 * sigma);
  EXPECT_NEAR(mean, 0.0, 0.1 * sigma);
}

TEST(RenderEstimationProblemTest, ReportsPointsThatCannotBeSeen) {
  {
    SyntheticScene scene = HandScene();
    scene.points_initial_m[3] = Eigen::Vector3d(0.0, 0.0, -1.0);  // behind the initial camera
    const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
    ASSERT_FALSE(problem.ok());
    EXPECT_EQ(problem.error().code, ErrorCode::kPixelNotBackProjectable);
    EXPECT_NE(problem.error().message.find("point 3 "), std::string::npos) << problem.error().message;
    EXPECT_NE(problem.error().message.find("initial"), std::string::npos) << problem.error().message;
  }
  {
    // Visible from the initial camera, behind the desired one (which moved
    // 0.8 m forward).
    SyntheticScene scene = HandScene();
    scene.t_initial_desired_m = Eigen::Vector3d(0.2, 0.0, 0.8);
    scene.points_initial_m = {{0.2, 0.0, 1.2}, {0.25, 0.05, 1.3}, {0.15, -0.05, 1.25}, {0.0, 0.0, 0.5}};
    const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
    ASSERT_FALSE(problem.ok());
    EXPECT_EQ(problem.error().code, ErrorCode::kPixelNotBackProjectable);
    EXPECT_EQ(problem.error().message, "point 3 is not projectable in the desired view");
    EXPECT_NE(problem.error().message.find("desired"), std::string::npos) << problem.error().message;
  }
  {
    SyntheticScene scene = HandScene();
    scene.points_initial_m[2] = Eigen::Vector3d(2.0, 0.0, 1.0);  // u ~ 1200 px in a 640 px image
    const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
    ASSERT_FALSE(problem.ok());
    EXPECT_EQ(problem.error().code, ErrorCode::kPixelOutOfImage);
    EXPECT_NE(problem.error().message.find("point 2 "), std::string::npos) << problem.error().message;
    EXPECT_NE(problem.error().message.find("initial"), std::string::npos) << problem.error().message;
  }
  {
    // Noise pushes a point lying on the image edge out.
    SyntheticScene scene = HandScene();
    scene.camera_true.xi = 0.0;
    const UnifiedCamera camera(scene.camera_true);
    const std::optional<Eigen::Vector3d> edge_ray = camera.BackProject(Eigen::Vector2d(-0.5, 240.0));
    ASSERT_TRUE(edge_ray.has_value());
    const Eigen::Vector3d p_desired = *edge_ray / edge_ray->z();
    scene.points_initial_m = {scene.R_initial_desired * p_desired + scene.t_initial_desired_m};
    scene.noise = {NoiseDistribution::kUniform, 5.0, 3};
    // Find a seed whose second u draw (desired view) is negative.
    bool found = false;
    for (std::uint64_t seed = 0; seed < 100 && !found; ++seed) {
      scene.noise.seed = seed;
      std::mt19937_64 engine(seed);
      std::uniform_real_distribution<double> uniform(-5.0, 5.0);
      uniform(engine);
      uniform(engine);
      const double du_desired = uniform(engine);
      if (du_desired < -0.1) found = true;
    }
    ASSERT_TRUE(found);
    const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
    ASSERT_FALSE(problem.ok());
    EXPECT_EQ(problem.error().code, ErrorCode::kPixelOutOfImage);
    EXPECT_NE(problem.error().message.find("point 0 leaves the desired image"), std::string::npos)
        << problem.error().message;
  }
}

TEST(RenderEstimationProblemTest, InvalidTrueCameraIsAnError) {
  SyntheticScene scene = HandScene();
  scene.camera_true.fy = -1.0;
  const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  ASSERT_FALSE(problem.ok());
  EXPECT_EQ(problem.error().code, ErrorCode::kInvalidCamera);
  EXPECT_NE(problem.error().message.find("fy"), std::string::npos) << problem.error().message;
}

// The public scenario tests/data/scenarios/pinhole-dice-obstacle.json
// (Chesi 2009 §4), numbers copied by hand.
SyntheticScene DiceScenario() {
  SyntheticScene scene;
  scene.camera_true.fx = 400;
  scene.camera_true.fy = 300;
  scene.camera_true.cx = 320;
  scene.camera_true.cy = 240;
  scene.camera_true.width = 640;
  scene.camera_true.height = 480;
  scene.camera_estimate = scene.camera_true;
  scene.camera_estimate.fx = 430;
  scene.camera_estimate.fy = 275;
  scene.camera_estimate.cx = 338;
  scene.camera_estimate.cy = 250;
  scene.points_initial_m = {{-0.13999999999999999, -0.04, 0.55},
                            {-0.09999999999999999, 0.0, 0.55},
                            {-0.02, 0.009999999999999998, 0.59},
                            {0.0, 0.03, 0.6},
                            {0.02, 0.05, 0.61},
                            {0.09999999999999999, -0.05, 0.495},
                            {0.09999999999999999, -0.009999999999999998, 0.495},
                            {0.13999999999999999, -0.05, 0.505},
                            {0.13999999999999999, -0.009999999999999998, 0.505}};
  scene.R_initial_desired << 0.8209381969379894, 0.04636276875604324, -0.5691317689968437, -0.010639715776090998,
      0.997767309188753, 0.06593324777712231,  //
      0.5709179216458412, -0.04807172128714619, 0.8195985824512412;
  scene.t_initial_desired_m = Eigen::Vector3d(0.42, -0.05, 0.18);
  scene.noise = {NoiseDistribution::kUniform, 1.0, 11};
  scene.camera_distance_m = 0.4596737973824481;
  return scene;
}

TEST(RenderEstimationProblemTest, DiceScenarioIsFullyVisible) {
  const SyntheticScene scene = DiceScenario();
  constexpr double kFileRoundingTolerance = 1e-12;  // the file prints 16 digits
  EXPECT_LE((scene.R_initial_desired.transpose() * scene.R_initial_desired - Eigen::Matrix3d::Identity()).norm(),
            kFileRoundingTolerance);
  EXPECT_NEAR(scene.t_initial_desired_m.norm(), *scene.camera_distance_m, kFileRoundingTolerance);
  const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  ASSERT_TRUE(problem.ok()) << problem.error().message;
  const UnifiedCamera camera(scene.camera_true);
  ASSERT_EQ(problem->pixels_initial.size(), 9u);
  for (std::size_t j = 0; j < 9; ++j) {
    EXPECT_TRUE(camera.IsInImage(problem->pixels_initial[j])) << j;
    EXPECT_TRUE(camera.IsInImage(problem->pixels_desired[j])) << j;
  }
  EXPECT_EQ(problem->camera.fx, 430.0);
  EXPECT_EQ(problem->camera.cx, 338.0);
  EXPECT_EQ(*problem->camera_distance_m, 0.4596737973824481);
}

// ---------------------------------------------------------------------------

bool SameScene(const SyntheticScene& a, const SyntheticScene& b) {
  const auto same_camera = [](const CameraIntrinsics& x, const CameraIntrinsics& y) {
    return x.fx == y.fx && x.fy == y.fy && x.cx == y.cx && x.cy == y.cy && x.skew == y.skew && x.xi == y.xi &&
           x.width == y.width && x.height == y.height;
  };
  return same_camera(a.camera_true, b.camera_true) && same_camera(a.camera_estimate, b.camera_estimate) &&
         a.points_initial_m == b.points_initial_m && a.R_initial_desired == b.R_initial_desired &&
         a.t_initial_desired_m == b.t_initial_desired_m && a.noise.distribution == b.noise.distribution &&
         a.noise.magnitude_px == b.noise.magnitude_px && a.noise.seed == b.noise.seed &&
         a.camera_distance_m == b.camera_distance_m;
}

TEST(GenerateRandomSceneTest, DeterministicInSeed) {
  EXPECT_TRUE(SameScene(GenerateRandomScene(42), GenerateRandomScene(42)));
  EXPECT_FALSE(SameScene(GenerateRandomScene(42), GenerateRandomScene(43)));
  const RandomSceneOptions options{.pure_rotation_probability = 0.5};
  EXPECT_TRUE(SameScene(GenerateRandomScene(7, options), GenerateRandomScene(7, options)));
}

bool IsPlanar(const std::vector<Eigen::Vector3d>& points) {
  constexpr double kPlanarRatio = 1e-9;  // rounding of points built on a plane, vs >= 0.1 otherwise
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(points.size(), 3);
  for (std::size_t j = 0; j < points.size(); ++j) centred.row(j) = (points[j] - mean).transpose();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  return s(2) < kPlanarRatio * s(0);
}

// Checks one generated scene against the contract of GenerateRandomScene.
void ExpectValidScene(const SyntheticScene& scene, const RandomSceneOptions& options) {
  constexpr double kMinDepthM = 0.3;  // synthetic_scene.h: depth 0.3-2 m in both views
  constexpr double kMaxDepthM = 2.0;
  constexpr double kOrthonormalTolerance = 1e-12;
  const int n = static_cast<int>(scene.points_initial_m.size());
  EXPECT_GE(n, options.min_points);
  EXPECT_LE(n, options.max_points);
  EXPECT_GE(scene.camera_true.xi, 0.0);
  EXPECT_LE(scene.camera_true.xi, options.max_xi);
  EXPECT_FALSE(ValidateIntrinsics(scene.camera_true).has_value());
  EXPECT_FALSE(ValidateIntrinsics(scene.camera_estimate).has_value());
  EXPECT_EQ(scene.camera_estimate.xi, scene.camera_true.xi);
  EXPECT_LE(std::abs(scene.camera_estimate.fx / scene.camera_true.fx - 1.0), options.max_focal_error + 1e-12);
  EXPECT_LE(std::abs(scene.camera_estimate.fy / scene.camera_true.fy - 1.0), options.max_focal_error + 1e-12);
  EXPECT_LE((scene.R_initial_desired.transpose() * scene.R_initial_desired - Eigen::Matrix3d::Identity()).norm(),
            kOrthonormalTolerance);
  EXPECT_NEAR(scene.R_initial_desired.determinant(), 1.0, kOrthonormalTolerance);
  if (scene.camera_distance_m) {
    EXPECT_NEAR(*scene.camera_distance_m, scene.t_initial_desired_m.norm(), 1e-15);
    EXPECT_GT(*scene.camera_distance_m, 0.0);
  } else {
    EXPECT_EQ(scene.t_initial_desired_m.norm(), 0.0);  // only pure rotations have no scale
  }
  EXPECT_FALSE(scene.with_target_model);
  EXPECT_LE(scene.noise.magnitude_px, options.max_noise_px);
  EXPECT_NE(scene.noise.distribution, NoiseDistribution::kUniform);

  const UnifiedCamera camera(scene.camera_true);
  for (const Eigen::Vector3d& p_initial : scene.points_initial_m) {
    const Eigen::Vector3d p_desired = scene.R_initial_desired.transpose() * (p_initial - scene.t_initial_desired_m);
    EXPECT_GE(p_initial.z(), kMinDepthM);
    EXPECT_GE(p_desired.z(), kMinDepthM);
    EXPECT_LE(p_initial.z(), kMaxDepthM);
    EXPECT_LE(p_desired.z(), kMaxDepthM);
    const std::optional<Eigen::Vector2d> pixel_initial = camera.Project(p_initial);
    const std::optional<Eigen::Vector2d> pixel_desired = camera.Project(p_desired);
    ASSERT_TRUE(pixel_initial && pixel_desired);
    EXPECT_TRUE(camera.IsInImage(*pixel_initial)) << pixel_initial->transpose();
    EXPECT_TRUE(camera.IsInImage(*pixel_desired)) << pixel_desired->transpose();
  }
  const Result<EstimationProblem> problem = RenderEstimationProblem(scene);
  EXPECT_TRUE(problem.ok()) << problem.error().message;
}

TEST(GenerateRandomSceneTest, FiveHundredSeedsAreValid) {
  const RandomSceneOptions options;
  int planar = 0;
  int pinhole = 0;
  int large_xi = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    SCOPED_TRACE("seed = " + std::to_string(seed));
    const SyntheticScene scene = GenerateRandomScene(seed, options);
    ExpectValidScene(scene, options);
    EXPECT_GT(scene.t_initial_desired_m.norm(), 0.0);  // pure_rotation_probability = 0
    // A translating camera and a non-planar target need the essential matrix.
    if (!IsPlanar(scene.points_initial_m)) {
      EXPECT_GE(static_cast<int>(scene.points_initial_m.size()), kMinCorrespondencesEssential);
    }
    if (IsPlanar(scene.points_initial_m)) ++planar;
    if (scene.camera_true.xi == 0.0) ++pinhole;
    if (scene.camera_true.xi > 1.0) ++large_xi;
  }
  // Binomial(500, 0.3): standard deviation 0.02; 0.08 is 4 standard deviations.
  constexpr double kFractionTolerance = 0.08;
  EXPECT_NEAR(planar / 500.0, options.planar_probability, kFractionTolerance);
  EXPECT_NEAR(pinhole / 500.0, 0.3, kFractionTolerance);
  EXPECT_GT(large_xi, 0);
}

TEST(GenerateRandomSceneTest, HonoursOptions) {
  RandomSceneOptions options;
  options.min_points = 8;
  options.max_points = 12;
  options.planar_probability = 1.0;
  options.max_xi = 0.0;
  options.max_noise_px = 0.5;
  options.max_focal_error = 0.0;
  options.pure_rotation_probability = 0.5;
  int pure_rotations = 0;
  for (std::uint64_t seed = 1000; seed < 1200; ++seed) {
    SCOPED_TRACE("seed = " + std::to_string(seed));
    const SyntheticScene scene = GenerateRandomScene(seed, options);
    ExpectValidScene(scene, options);
    EXPECT_TRUE(IsPlanar(scene.points_initial_m));
    EXPECT_EQ(scene.camera_true.xi, 0.0);
    EXPECT_EQ(scene.camera_estimate.fx, scene.camera_true.fx);
    EXPECT_EQ(scene.camera_estimate.cx, scene.camera_true.cx);
    if (scene.t_initial_desired_m.norm() == 0.0) ++pure_rotations;
  }
  // Binomial(200, 0.5): standard deviation 0.035.
  EXPECT_NEAR(pure_rotations / 200.0, 0.5, 0.15);
}

TEST(ErrorMetricsTest, RotationErrorResolvesTinyAngles) {
  const Eigen::Matrix3d R_a = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double angle = 1e-8;  // rad; acos((trace - 1) / 2) would return 0 or ~1e-6 deg here
  const Eigen::Matrix3d R_b =
      R_a * Eigen::AngleAxisd(angle, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  constexpr double kRelativeTolerance = 1e-3;
  EXPECT_NEAR(RotationErrorDeg(R_a, R_b), angle * kDegreesPerRadian, kRelativeTolerance * angle * kDegreesPerRadian);
  EXPECT_EQ(RotationErrorDeg(R_a, R_a), 0.0);
}

TEST(ErrorMetricsTest, RotationErrorKnownAngles) {
  constexpr double kToleranceDeg = 1e-10;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.4, 0.5).normalized();
  for (const double degrees : {0.5, 30.0, 90.0, 179.0}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees / kDegreesPerRadian, axis).toRotationMatrix();
    EXPECT_NEAR(RotationErrorDeg(Eigen::Matrix3d::Identity(), R), degrees, kToleranceDeg);
    EXPECT_NEAR(RotationErrorDeg(R, Eigen::Matrix3d::Identity()), degrees, kToleranceDeg);
  }
}

TEST(ErrorMetricsTest, DirectionErrorKnownAngles) {
  constexpr double kToleranceDeg = 1e-12;
  const Eigen::Vector3d a(1.0, 2.0, -0.5);
  const Eigen::Vector3d orthogonal = a.cross(Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_NEAR(DirectionErrorDeg(a, 3.0 * a), 0.0, kToleranceDeg);
  EXPECT_NEAR(DirectionErrorDeg(a, orthogonal), 90.0, kToleranceDeg);
  EXPECT_NEAR(DirectionErrorDeg(a, -a), 180.0, kToleranceDeg);
  // 1e-9 rad apart: atan2 of |a x b| resolves it where acos of the dot cannot.
  const double tiny = 1e-9;
  const Eigen::Vector3d b = Eigen::AngleAxisd(tiny, orthogonal.normalized()) * a;
  EXPECT_NEAR(DirectionErrorDeg(a, b), tiny * kDegreesPerRadian, 1e-3 * tiny * kDegreesPerRadian);
  EXPECT_TRUE(std::isnan(DirectionErrorDeg(a, Eigen::Vector3d::Zero())));
}

}  // namespace
}  // namespace vsplan
