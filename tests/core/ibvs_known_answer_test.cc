// The classic IBVS law on the eye-in-hand simulator against ViSP's 4-point
// tutorial (tutorial/visual-servo/ibvs/tutorial-ibvs-4pts.cpp, ViSP 3.5.0 from
// Debian: 191 iterations with lambda = 0.5, re-measured with ViSP in
// tests/bench/visp_peer): dt = 0.04 s, lambda = 0.5, interaction matrix at the
// current features with the true depths, pseudo-inverse, the exact
// exponential map, saturation at 1 m/s and 90 deg/s, stop when
// |e|^2 < 1e-4 (normalized coordinates, task.getError().sumSquare()).
//
// Iterations are counted as ViSP's loop counts them: iteration k measures the
// view after k commands; the answer is the first k whose error is below the
// threshold (191), and the pose quoted is the one measured there.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/core/control/control_laws.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/sim/eye_in_hand_simulator.h"

namespace vsplan {
namespace {

constexpr double kDegrees = std::numbers::pi / 180.0;
constexpr double kSamplingTimeS = 0.040;
constexpr double kLambda = 0.5;
constexpr double kConvergedSumSquare = 1e-4;

// ViSP's object: the square (+-0.1, +-0.1, 0) m, desired camera cdMo =
// translation (0, 0, 0.75).
std::vector<Eigen::Vector3d> ObjectPoints() {
  return {{-0.1, -0.1, 0.0}, {0.1, -0.1, 0.0}, {0.1, 0.1, 0.0}, {-0.1, 0.1, 0.0}};
}
const Eigen::Vector3d kDesiredTranslation(0.0, 0.0, 0.75);

struct TutorialRun {
  int converged_at = -1;            // first k with |e_k|^2 < threshold, -1 if none
  Eigen::Vector3d t_camera_object;  // ViSP's cMo translation where the loop stopped
  double farthest_m = 0.0;          // largest |cMo translation| over the measured views
  CameraTwist first_command;
};

// cMo = (t, theta u) in ViSP's order: the object's pose in the initial camera.
TutorialRun RunTutorial(const Eigen::Vector3d& t_camera_object, const Eigen::Vector3d& theta_u, int max_iterations) {
  const Eigen::Matrix3d R_camera_object = ExpSO3(theta_u);
  std::vector<Eigen::Vector3d> points_initial;
  std::vector<Eigen::Vector2d> desired;
  for (const Eigen::Vector3d& p : ObjectPoints()) {
    points_initial.push_back(R_camera_object * p + t_camera_object);
    const Eigen::Vector3d p_desired = p + kDesiredTranslation;
    desired.push_back(p_desired.head<2>() / p_desired.z());
  }
  // Normalized coordinates straight from the simulator's camera-frame points
  // (no pixels, as in the tutorial); the camera only sizes the image.
  EyeInHandSimulator sim(CameraIntrinsics{1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1, 1, 0.0}, points_initial, PixelNoise{});
  TutorialRun run;
  for (int k = 0; k < max_iterations; ++k) {
    std::vector<Eigen::Vector2d> current;
    std::vector<double> depths;
    double sum_square = 0.0;
    for (std::size_t j = 0; j < points_initial.size(); ++j) {
      const Eigen::Vector3d p = sim.PointInCamera(j);
      current.push_back(p.head<2>() / p.z());
      depths.push_back(p.z());
      sum_square += (current.back() - desired[j]).squaredNorm();
    }
    const MotionPose& pose = sim.pose();
    run.t_camera_object = pose.R_initial_camera.transpose() * (t_camera_object - pose.t_initial_camera);
    run.farthest_m = std::max(run.farthest_m, run.t_camera_object.norm());
    if (sum_square < kConvergedSumSquare) {
      run.converged_at = k;
      return run;
    }
    const CameraTwist command = SaturateTwist(IbvsTwist(current, desired, depths, kLambda), TwistLimits{});
    if (k == 0) run.first_command = command;
    sim.Apply(command, kSamplingTimeS);
  }
  return run;
}

// references.md quotes the final translation to 0.1 mm.
constexpr double kQuotedTranslationM = 5e-5;
// ... and the distances to 1 cm (12.68 m, 8.68 m) or 1 mm (1.068 m).
constexpr double kQuotedDistanceM = 5e-3;
constexpr double kQuotedDistanceFineM = 5e-4;
// The first command of the 180-degree case is exact up to rounding.
constexpr double kRoundingTwist = 1e-12;

TEST(IbvsKnownAnswerTest, ViSPTutorialConvergesIn191Iterations) {
  const TutorialRun run = RunTutorial({0.15, -0.1, 1.0}, {10 * kDegrees, -10 * kDegrees, 50 * kDegrees}, 1000);
  EXPECT_EQ(run.converged_at, 191);
  EXPECT_NEAR(run.t_camera_object.x(), 0.0025, kQuotedTranslationM);
  EXPECT_NEAR(run.t_camera_object.y(), -0.0016, kQuotedTranslationM);
  EXPECT_NEAR(run.t_camera_object.z(), 0.7586, kQuotedTranslationM);
  // Unsaturated throughout: the first command is well within 1 m/s, 90 deg/s.
  EXPECT_EQ(SaturationFactor(run.first_command, TwistLimits{}), 1.0);
}

TEST(IbvsKnownAnswerTest, ConundrumAt180DegreesIsAPureRetreat) {
  const TutorialRun run = RunTutorial({0.0, 0.0, 0.75}, {0.0, 0.0, std::numbers::pi}, 300);
  // Chaumette's conundrum: the first command only moves back along the axis.
  const Vector6d retreat = (Vector6d() << 0.0, 0.0, -0.75, 0.0, 0.0, 0.0).finished();
  EXPECT_LT((run.first_command.Stacked() - retreat).norm(), kRoundingTwist);
  EXPECT_EQ(run.converged_at, -1);
  EXPECT_NEAR(run.farthest_m, 12.68, kQuotedDistanceM);
}

TEST(IbvsKnownAnswerTest, ConundrumAt170DegreesRetreatsThenConverges) {
  const TutorialRun run = RunTutorial({0.0, 0.0, 0.75}, {0.0, 0.0, 170 * kDegrees}, 2000);
  EXPECT_EQ(run.converged_at, 526);
  EXPECT_NEAR(run.farthest_m, 8.68, kQuotedDistanceM);
}

TEST(IbvsKnownAnswerTest, RotationOf90DegreesAboutTheAxis) {
  const TutorialRun run = RunTutorial({0.0, 0.0, 0.75}, {0.0, 0.0, 90 * kDegrees}, 2000);
  EXPECT_EQ(run.converged_at, 197);
  EXPECT_NEAR(run.farthest_m, 1.068, kQuotedDistanceFineM);
}

}  // namespace
}  // namespace vsplan
