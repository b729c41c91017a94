// vsplan-robot --sim --plan on every public scenario, judged from its --log
// against camera_true (the judgement of ../shared/eval/check_robot.py): the
// max-min plan's desired view is reached (final image error of the true
// features within 1 px + 2 sigma of the scene's noise), no feature leaves the
// image and every obstacle stays clear at every control step. The pose error
// is reported beside it, and compared with the pose the noisy desired pixels
// allow at best (what no image-based loop can beat); without noise the pose
// itself must be within 0.5 degrees and 1 % of the displacement.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot_test_support.h"
#include "vsplan/core/sim/synthetic_scene.h"

namespace vsplan::robot_test {
namespace {

constexpr double kPoseToleranceDeg = 0.5;
constexpr double kPoseToleranceRatio = 0.01;

struct RobotRun {
  int exit_code = -1;
  Judgement judgement;
};

RobotRun RunRobot(const std::filesystem::path& scenario_path, const api::Scenario& scenario,
                  const std::filesystem::path& plan_path, const std::filesystem::path& log_path,
                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {VSPLAN_ROBOT_PATH,  "--sim", scenario_path.string(), "--plan",
                                   plan_path.string(), "--log", log_path.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  RobotRun run;
  run.exit_code = RunCommand(argv, 120.0).value_or(-1);
  run.judgement = JudgeLog(scenario, ReadLog(log_path));
  return run;
}

void Record(const Judgement& j, const std::string& prefix = "") {
  ::testing::Test::RecordProperty(prefix + "final_image_error_px", std::to_string(j.final_image_error_px));
  ::testing::Test::RecordProperty(prefix + "rotation_error_deg", std::to_string(j.rotation_error_deg));
  ::testing::Test::RecordProperty(prefix + "translation_error_mm", std::to_string(1000 * j.translation_error_m));
  ::testing::Test::RecordProperty(prefix + "steps", j.steps);
}

void ExpectReached(const RobotRun& run) {
  const Judgement& j = run.judgement;
  EXPECT_EQ(run.exit_code, 0) << "vsplan-robot did not report converged";
  EXPECT_TRUE(j.every_feature_in_image) << j.first_violation;
  EXPECT_TRUE(j.obstacles_clear) << j.first_violation;
  EXPECT_LE(j.final_image_error_px, j.image_tolerance_px);
}

class TrackingOnScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(TrackingOnScenario, MaxMinPlanReachesTheDesiredView) {
  const std::string name = GetParam();
  const std::filesystem::path directory = TemporaryDirectory(name);
  const api::Scenario scenario = LoadScenario(name);
  const PlannedScenario planned = PlanScenario(scenario, PlannerMethod::kMaxMin);
  WritePlan(planned.run, directory / "plan.json");
  const RobotRun run = RunRobot(ScenarioPath(name), scenario, directory / "plan.json", directory / "run.jsonl");
  ExpectReached(run);
  Record(run.judgement);
  // The best any image-based loop can do with these noisy desired pixels.
  const NoiseLimitedPose best = BestPoseForDesiredPixels(scenario, planned.request);
  const SyntheticScene& scene = scenario.scene;
  const double best_rotation_deg = RotationErrorDeg(best.R_initial_camera, scene.R_initial_desired);
  const double best_translation_m = (best.t_initial_camera - scene.t_initial_desired_m).norm();
  RecordProperty("noise_limited_rotation_error_deg", std::to_string(best_rotation_deg));
  RecordProperty("noise_limited_translation_error_mm", std::to_string(1000 * best_translation_m));
  // The loop ends where the noise lets it: at the noise-limited pose, to the
  // pose tolerance.
  const double from_best_deg = RotationErrorDeg(run.judgement.final_R, best.R_initial_camera);
  const double from_best_m = (run.judgement.final_t - best.t_initial_camera).norm();
  const double scale = std::max(run.judgement.displacement_m, scene.points_initial_m.front().norm());
  EXPECT_LT(from_best_deg, kPoseToleranceDeg);
  EXPECT_LT(from_best_m, kPoseToleranceRatio * scale);
  std::printf(
      "%s: final image error %.2f px (limit %.1f); pose %.2f deg, %.1f mm (%.1f %% of %.0f mm); "
      "noise-limited pose %.2f deg, %.1f mm (the run ends %.2f deg, %.1f mm from it); %d steps\n",
      name.c_str(), run.judgement.final_image_error_px, run.judgement.image_tolerance_px,
      run.judgement.rotation_error_deg, 1000 * run.judgement.translation_error_m,
      100 * run.judgement.translation_error_m / std::max(run.judgement.displacement_m, 1e-9),
      1000 * run.judgement.displacement_m, best_rotation_deg, 1000 * best_translation_m, from_best_deg,
      1000 * from_best_m, run.judgement.steps);
}

TEST_P(TrackingOnScenario, WithoutNoiseThePoseIsReachedToo) {
  const std::string name = GetParam();
  const std::filesystem::path directory = TemporaryDirectory(name + "-noise-free");
  const std::filesystem::path scenario_path = WriteNoiseFreeScenario(name, directory);
  api::Scenario scenario = LoadScenario(name);
  scenario.scene.noise = PixelNoise{};
  const PlannedScenario planned = PlanScenario(scenario, PlannerMethod::kMaxMin);
  WritePlan(planned.run, directory / "plan.json");
  const RobotRun run = RunRobot(scenario_path, scenario, directory / "plan.json", directory / "run.jsonl");
  ExpectReached(run);
  Record(run.judgement);
  EXPECT_LT(run.judgement.rotation_error_deg, kPoseToleranceDeg);
  // A pure rotation has no displacement: 1 % of the target's distance then.
  const double scale = std::max(run.judgement.displacement_m, scenario.scene.points_initial_m.front().norm());
  EXPECT_LT(run.judgement.translation_error_m, kPoseToleranceRatio * scale);
  std::printf("%s without noise: final image error %.3f px; pose %.3f deg, %.2f mm\n", name.c_str(),
              run.judgement.final_image_error_px, run.judgement.rotation_error_deg,
              1000 * run.judgement.translation_error_m);
}

INSTANTIATE_TEST_SUITE_P(Public, TrackingOnScenario,
                         ::testing::Values("fisheye-rotation-obstacle", "fisheye-translation-obstacle",
                                           "pinhole-dice-obstacle", "pinhole-visibility", "pinhole-conundrum-170deg",
                                           "pbvs-wang-known-target"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

TEST(TrackingTest, PbvsSampledMotionIsTrackedToo) {
  const api::Scenario scenario = LoadScenario("pbvs-wang-known-target");
  const std::filesystem::path directory = TemporaryDirectory("pbvs-motion");
  const PlannedScenario planned = PlanScenario(scenario, PlannerMethod::kPbvs);
  ASSERT_TRUE(planned.run.plan.motion.has_value());
  WritePlan(planned.run, directory / "plan.json");
  const RobotRun run =
      RunRobot(ScenarioPath("pbvs-wang-known-target"), scenario, directory / "plan.json", directory / "run.jsonl");
  ExpectReached(run);
  Record(run.judgement);
}

// The same simulator with the classic law, straight to the desired
// features: on the 170-degree rotation about the optical axis it retreats
// along the axis (Chaumette's conundrum) where the planned pure rotation does
// not move the centre at all.
TEST(TrackingTest, ClassicIbvsRetreatsOnTheConundrumWhereThePlanDoesNot) {
  const api::Scenario scenario = LoadScenario("pinhole-conundrum-170deg");
  const std::filesystem::path directory = TemporaryDirectory("conundrum-ibvs");
  const PlannedScenario planned = PlanScenario(scenario, PlannerMethod::kMaxMin);
  WritePlan(planned.run, directory / "plan.json");
  const std::filesystem::path scenario_path = ScenarioPath("pinhole-conundrum-170deg");
  const RobotRun tracking = RunRobot(scenario_path, scenario, directory / "plan.json", directory / "tracking.jsonl");
  const RobotRun ibvs = RunRobot(scenario_path, scenario, directory / "plan.json", directory / "ibvs.jsonl",
                                 {"--law", "ibvs", "--lambda2", "0.5"});
  ExpectReached(tracking);
  RecordProperty("tracking_farthest_mm", std::to_string(1000 * tracking.judgement.farthest_m));
  RecordProperty("ibvs_farthest_mm", std::to_string(1000 * ibvs.judgement.farthest_m));
  std::printf("conundrum: farthest centre %.1f mm tracking the plan, %.1f mm with classic IBVS\n",
              1000 * tracking.judgement.farthest_m, 1000 * ibvs.judgement.farthest_m);
  EXPECT_LT(tracking.judgement.farthest_m, 0.05);
  EXPECT_GT(ibvs.judgement.farthest_m, 10 * tracking.judgement.farthest_m);
}

}  // namespace
}  // namespace vsplan::robot_test
