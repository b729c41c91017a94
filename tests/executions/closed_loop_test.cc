// The closed loop end to end: POST /v1/executions with the plan request and
// no prior, vsplan-server and vsplan-robot --sim over loopback DDS, judged
// from the robot's --log against the scene's truth (robot_test_support.h:
// every feature in the image at every step, obstacles clear, the final image
// error within 1 px + 2 sigma of the noise).
//
// The scene (tests/data/closed_loop/planar-ambiguous-obstacle.json) is a
// planar target whose two views leave both homography decompositions: the
// plan route refuses it as ambiguous, the execution probes, settles the
// ambiguity from the robot's own motion and plans from the probe's end.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "execution_test_support.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan::execution_test {
namespace {

const std::filesystem::path kPlanarScene =
    std::filesystem::path(VSPLAN_TEST_DATA_DIR) / "closed_loop" / "planar-ambiguous-obstacle.json";

api::Scenario LoadScenarioAt(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  api::ApiResult<api::Scenario> scenario = api::ParseScenario(text.str());
  if (!scenario.ok()) throw std::runtime_error("bad scenario " + path.string());
  return std::move(scenario).value();
}

Eigen::Matrix3d RowsOf(const nlohmann::json& rows) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = rows.at(i).at(j).get<double>();
  return R;
}

double DegreesBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return LogSO3(a.transpose() * b).norm() * 180.0 / M_PI;
}

struct LoopRun {
  std::optional<Server> server;
  std::optional<robot_test::ChildProcess> robot;
  std::filesystem::path log;
  std::string robot_id;
};

// The planar scene without pixel noise (its intrinsics still believed off).
std::filesystem::path NoiseFreePlanarScene(const std::filesystem::path& directory) {
  std::ifstream in(kPlanarScene);
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["noise_px"] = {{"distribution", "none"}, {"magnitude", 0.0}, {"seed", 1}};
  const std::filesystem::path path = directory / "planar-ambiguous-obstacle-noise-free.json";
  std::ofstream(path) << scene.dump(1);
  return path;
}

void StartLoopRun(std::uint32_t domain_id, const std::string& name, const std::filesystem::path& scene, LoopRun* run,
                  const std::vector<std::string>& robot_flags = {}) {
  const std::filesystem::path directory = robot_test::TemporaryDirectory("closed-loop-" + name);
  run->log = directory / "robot.jsonl";
  run->robot_id = "loop-" + name;
  run->server = Server::Start(domain_id);
  ASSERT_TRUE(run->server.has_value());
  run->robot = StartRobot(scene, run->robot_id, domain_id, run->log, robot_flags);
  ASSERT_TRUE(run->robot.has_value());
}

std::vector<robot_test::LoggedStep> StopAndRead(LoopRun& run) {
  run.robot->Signal(SIGTERM);
  EXPECT_EQ(run.robot->Wait(10.0), std::optional<int>(0));
  return robot_test::ReadLog(run.log);
}

void ExpectJudgedReached(const api::Scenario& scenario, const std::vector<robot_test::LoggedStep>& steps) {
  ASSERT_FALSE(steps.empty());
  const robot_test::Judgement j = robot_test::JudgeLog(scenario, steps);
  EXPECT_TRUE(j.every_feature_in_image) << j.first_violation;
  EXPECT_TRUE(j.obstacles_clear) << j.first_violation;
  EXPECT_LE(j.final_image_error_px, j.image_tolerance_px);
  std::printf("closed loop: final image error %.3f px (limit %.2f), pose %.3f deg / %.4f m\n", j.final_image_error_px,
              j.image_tolerance_px, j.rotation_error_deg, j.translation_error_m);
}

TEST(ClosedLoop, AnAmbiguousPlanarTargetIsProbedSettledAndReached) {
  const api::Scenario scenario = LoadScenarioAt(kPlanarScene);
  LoopRun run;
  ASSERT_NO_FATAL_FAILURE(StartLoopRun(200, "probe", kPlanarScene, &run));
  const std::string request = SynthRequest(kPlanarScene);

  // Two views cannot settle it: the plan route says so and names the loop.
  const HttpAnswer refused = run.server->Request("POST", "/v1/plans", request);
  ASSERT_EQ(refused.status, 422) << refused.text.substr(0, 400);
  EXPECT_EQ(refused.body.value("code", ""), "ambiguous");
  EXPECT_NE(refused.text.find("/v1/executions"), std::string::npos) << refused.text.substr(0, 400);

  const nlohmann::json body = {{"robot_id", run.robot_id}, {"request", nlohmann::json::parse(request)}};
  const HttpAnswer started = run.server->Request("POST", "/v1/executions", body.dump());
  ASSERT_EQ(started.status, 202) << started.text.substr(0, 400);
  EXPECT_EQ(started.body.value("phase", ""), "probing");
  ASSERT_EQ(started.body["revisions"].size(), 1u);
  const nlohmann::json probe = started.body["revisions"][0];
  EXPECT_EQ(probe.value("kind", ""), "probe");
  const HttpAnswer stored = run.server->Request("GET", "/v1/plans/" + probe.value("plan_id", ""));
  ASSERT_EQ(stored.status, 200);
  EXPECT_EQ(stored.body.value("method", ""), "probe");
  EXPECT_TRUE(stored.body.value("certified", false));

  const std::string id = started.body["id"];
  const nlohmann::json end = WaitForEnd(*run.server, id, 150.0);
  EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 2000);
  const nlohmann::json& revisions = end["revisions"];
  ASSERT_GE(revisions.size(), 2u) << end.dump().substr(0, 2000);
  EXPECT_EQ(revisions[1].value("kind", ""), "plan");
  EXPECT_TRUE(revisions[1]["switched_at_s"].is_number());
  for (const nlohmann::json& revision : revisions) {
    const HttpAnswer plan = run.server->Request("GET", "/v1/plans/" + revision.value("plan_id", ""));
    EXPECT_TRUE(plan.body.value("certified", false)) << "revision " << revision.dump();
  }
  // The plot marks every revision the robot switched to on its timeline:
  // the probe by the kinematics, the rest in the image.
  const HttpAnswer plot = run.server->Request("GET", "/v1/executions/" + id + "/plot.svg");
  ASSERT_EQ(plot.status, 200);
  const auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = plot.text.find(needle); at != std::string::npos; at = plot.text.find(needle, at + 1)) ++n;
    return n;
  };
  std::size_t switched = 0;
  for (const nlohmann::json& revision : revisions) switched += revision["switched_at_s"].is_number() ? 1 : 0;
  EXPECT_EQ(count("<svg class=\"timeline\""), 1u);
  EXPECT_EQ(count("class=\"revision revision-kinematics\""), 1u);
  EXPECT_EQ(count("class=\"revision revision-image\""), switched - 1);

  // The probe chose the true decomposition: the settled desired pose is
  // nearer the truth than the other hypothesis is, and within its sigma.
  const nlohmann::json& estimates = end["estimates"];
  ASSERT_GE(estimates.size(), 2u);
  ASSERT_EQ(estimates[1].value("source", ""), "probe");
  const Eigen::Matrix3d R_true = scenario.scene.R_initial_desired;
  const nlohmann::json& settled = estimates[1]["estimate"];
  const double settled_error_deg = DegreesBetween(RowsOf(settled["R_start_desired"]), R_true);
  double worst_hypothesis_deg = 0.0;
  for (const nlohmann::json& hypothesis : estimates[0]["estimate"]["hypotheses"])
    worst_hypothesis_deg =
        std::max(worst_hypothesis_deg, DegreesBetween(RowsOf(hypothesis["R_initial_desired"]), R_true));
  EXPECT_LT(settled_error_deg, 0.5 * worst_hypothesis_deg);
  EXPECT_LT(settled_error_deg, 3.0 * settled["rotation_sigma_deg"].get<double>());

  const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
  ExpectJudgedReached(scenario, steps);
  // The robot followed the probe by its kinematics, then the plan.
  ASSERT_FALSE(steps.empty());
  EXPECT_GE(steps.back().revision, 2);
}

// The largest change of the commanded twist between consecutive periods
// (m/s and rad/s combined, 1 m ~ 1 rad), over the steps in [from, to).
double LargestTwistStep(const std::vector<robot_test::LoggedStep>& steps, std::size_t from, std::size_t to) {
  double largest = 0.0;
  for (std::size_t i = std::max<std::size_t>(from, 1); i < to && i < steps.size(); ++i)
    largest = std::max(largest, (steps[i].linear_mps - steps[i - 1].linear_mps).norm() +
                                    (steps[i].angular_radps - steps[i - 1].angular_radps).norm());
  return largest;
}

// Without pixel noise the commanded twist is smooth, so that a jolt at the
// switch would stand out.
TEST(ClosedLoop, AReplanOnRequestSwitchesTheMovingRobotWithoutAJolt) {
  const std::filesystem::path scene = NoiseFreePlanarScene(robot_test::TemporaryDirectory("closed-loop-scene"));
  const api::Scenario scenario = LoadScenarioAt(scene);
  LoopRun run;
  ASSERT_NO_FATAL_FAILURE(StartLoopRun(201, "requested", scene, &run));
  const nlohmann::json body = {{"robot_id", run.robot_id}, {"request", nlohmann::json::parse(SynthRequest(scene))}};
  const HttpAnswer started = run.server->Request("POST", "/v1/executions", body.dump());
  ASSERT_EQ(started.status, 202) << started.text.substr(0, 400);
  const std::string id = started.body["id"];

  // Wait until the plan after the probe is tracked, a second into it.
  nlohmann::json now;
  for (int i = 0; i < 600; ++i) {
    now = run.server->Request("GET", "/v1/executions/" + id).body;
    if (now.value("revision", 0) >= 2 && now.value("phase", "") == "tracking") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(now.value("revision", 0), 2) << now.dump().substr(0, 2000);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const int before = now.value("revision", 0);
  const HttpAnswer asked = run.server->Request("POST", "/v1/executions/" + id + "/replan", "");
  ASSERT_EQ(asked.status, 202) << asked.text;

  const nlohmann::json end = WaitForEnd(*run.server, id, 150.0);
  EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 2000);
  const auto requested = std::find_if(end["replans"].begin(), end["replans"].end(), [](const nlohmann::json& replan) {
    return replan.value("reason", "") == "requested";
  });
  ASSERT_NE(requested, end["replans"].end()) << end["replans"].dump();
  ASSERT_EQ(requested->value("outcome", ""), "switched") << requested->dump();
  const int switched_to = requested->value("revision", 0);
  EXPECT_GT(switched_to, before);

  const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
  ExpectJudgedReached(scenario, steps);
  // The switch to the requested revision, seen by the robot: no jolt. The
  // twist changes across the switch by no more than it does from period to
  // period in the second before it (the new plan starts at the robot's pose
  // and velocity), with room for the tracking law's response to noise.
  const auto at = std::find_if(steps.begin(), steps.end(),
                               [&](const robot_test::LoggedStep& step) { return step.revision == switched_to; });
  ASSERT_NE(at, steps.end());
  const auto index = static_cast<std::size_t>(at - steps.begin());
  ASSERT_GT(index, 100u);
  const double across = LargestTwistStep(steps, index - 2, index + 3);
  const double before_switch = LargestTwistStep(steps, index - 100, index - 2);
  std::printf("replan switch: twist step %.5f across the switch, %.5f at most in the second before\n", across,
              before_switch);
  EXPECT_LE(across, 3.0 * before_switch + 0.002);
}

// The execution of the scene's request, replanning or not, to its end.
nlohmann::json ExecuteToEnd(LoopRun& run, const std::filesystem::path& scene, bool replan) {
  const nlohmann::json body = {
      {"robot_id", run.robot_id}, {"request", nlohmann::json::parse(SynthRequest(scene))}, {"replan", replan}};
  const HttpAnswer started = run.server->Request("POST", "/v1/executions", body.dump());
  EXPECT_EQ(started.status, 202) << started.text.substr(0, 400);
  if (started.status != 202) return {};
  return WaitForEnd(*run.server, started.body["id"], 150.0);
}

// An occluder sweeps across the target after the probe: three of the six
// features vanish one after another for four seconds. A robot left to its
// image law stops with too few features (lost_features, its own guard);
// the loop follows the plan by the kinematics while they are hidden and
// returns to the image once they are seen.
TEST(ClosedLoop, FeaturesHiddenMidPathAreBridgedByTheKinematics) {
  const api::Scenario scenario = LoadScenarioAt(kPlanarScene);
  const std::vector<std::string> occluder = {"--occlude", "0:6:10", "--occlude", "1:6.5:10", "--occlude", "2:7:10"};
  for (const bool replan : {false, true}) {
    SCOPED_TRACE(replan ? "replanning" : "not replanning");
    LoopRun run;
    ASSERT_NO_FATAL_FAILURE(
        StartLoopRun(replan ? 202 : 203, replan ? "occluded" : "occluded-blind", kPlanarScene, &run, occluder));
    const nlohmann::json end = ExecuteToEnd(run, kPlanarScene, replan);
    const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
    if (!replan) {
      EXPECT_EQ(end.value("state", "?"), "lost_features") << end.dump().substr(0, 2000);
      continue;
    }
    EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 3000);
    std::vector<std::string> tracking;
    for (const nlohmann::json& revision : end["revisions"]) tracking.push_back(revision.value("tracking", ""));
    ASSERT_GE(tracking.size(), 4u) << end["revisions"].dump();
    EXPECT_EQ(tracking.front(), "kinematics");  // the probe
    EXPECT_NE(std::find(tracking.begin() + 2, tracking.end(), "kinematics"), tracking.end());
    EXPECT_EQ(tracking.back(), "image");
    const auto reasons = end["replans"];
    const auto has = [&](const std::string& reason) {
      return std::any_of(reasons.begin(), reasons.end(), [&](const nlohmann::json& r) {
        return r.value("reason", "") == reason && r.value("outcome", "") == "switched";
      });
    };
    EXPECT_TRUE(has("feature_lost")) << reasons.dump();
    EXPECT_TRUE(has("features_back")) << reasons.dump();
    // Back to the image once, after the occluder has gone (at 10 s), not
    // while a feature the image plan tracked is still hidden.
    const auto backs = std::count_if(reasons.begin(), reasons.end(), [](const nlohmann::json& r) {
      return r.value("reason", "") == "features_back" && r.value("outcome", "") == "switched";
    });
    EXPECT_EQ(backs, 1) << reasons.dump();
    for (const nlohmann::json& r : reasons) {
      if (r.value("reason", "") == "features_back") {
        EXPECT_GE(r.value("time_s", 0.0), 9.9) << r.dump();
      }
    }
    ExpectJudgedReached(scenario, steps);
  }
}

// A push in the middle of the plan (1.4 cm sideways, at 8 s,
// after the probe): the features jump about 10 px from their planned pixels,
// the loop replans from the pushed pose (tracking_error) and the robot
// reaches the desired view on a certified revision planned from where it
// was pushed to.
TEST(ClosedLoop, APushMidPathIsReplannedFromThePushedPose) {
  const api::Scenario scenario = LoadScenarioAt(kPlanarScene);
  LoopRun run;
  ASSERT_NO_FATAL_FAILURE(StartLoopRun(206, "push", kPlanarScene, &run, {"--push", "8:0.01,0.01,0"}));
  const nlohmann::json end = ExecuteToEnd(run, kPlanarScene, true);
  const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
  EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 3000);
  const auto& replans = end["replans"];
  const auto after_push = std::find_if(replans.begin(), replans.end(), [](const nlohmann::json& r) {
    return r.value("time_s", 0.0) >= 8.0 && r.value("outcome", "") == "switched";
  });
  ASSERT_NE(after_push, replans.end()) << replans.dump();
  EXPECT_EQ(after_push->value("reason", ""), "tracking_error") << after_push->dump();
  EXPECT_LT(after_push->value("time_s", 0.0), 8.5) << "the replan follows the push within half a second";
  ExpectJudgedReached(scenario, steps);
}

// Kinematics ten times noisier and more biased than the simulator's
// default (0.5 mm and 0.05 deg of noise per report, a 1 % scale error, 1 deg
// and 5 mm of hand-eye error): the probe still settles the ambiguity, the
// loop reaches the desired view (the image law ends on the measured
// pixels), and the estimate it reports at the end is honest: the true
// desired pose within 3 of its stated sigmas.
TEST(ClosedLoop, BiasedKinematicsStillSettleTheProbeAndTheEstimateSaysHowWell) {
  const api::Scenario scenario = LoadScenarioAt(kPlanarScene);
  LoopRun run;
  ASSERT_NO_FATAL_FAILURE(
      StartLoopRun(207, "odometry", kPlanarScene, &run,
                   {"--odometry-noise-m", "5e-4", "--odometry-noise-deg", "0.05", "--odometry-scale-error", "0.01",
                    "--odometry-rotation-error-deg", "1", "--odometry-offset-error-m", "0.005"}));
  const nlohmann::json end = ExecuteToEnd(run, kPlanarScene, true);
  const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
  EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 3000);
  ExpectJudgedReached(scenario, steps);
  const nlohmann::json& last = end["estimates"].back()["estimate"];
  ASSERT_TRUE(last["rotation_sigma_deg"].is_number()) << end["estimates"].dump().substr(0, 2000);
  EXPECT_LT(DegreesBetween(RowsOf(last["R_start_desired"]), scenario.scene.R_initial_desired),
            3.0 * last["rotation_sigma_deg"].get<double>());
  const Eigen::Vector3d t(last["t_start_desired_m"][0].get<double>(), last["t_start_desired_m"][1].get<double>(),
                          last["t_start_desired_m"][2].get<double>());
  EXPECT_LT((t - scenario.scene.t_initial_desired_m).norm(), 3.0 * last["translation_sigma_m"].get<double>());
}

// The target drifts at 4 mm/s across the view from the start (a conveyor):
// the probe settles the ambiguity all the same (a still target fits its
// 13 mm, or a translating one when it does not), and the robot follows the
// moving desired view. Its integral term is what removes the lag: with the
// proportional law alone (--integral-factor 0) the robot trails the target
// by the drift over lambda2 and never says converged.
TEST(ClosedLoop, ADriftingTargetIsProbedSettledAndFollowedWithoutLag) {
  const api::Scenario scenario = LoadScenarioAt(kPlanarScene);
  double integral_final_px = 0.0;
  for (const bool integral : {true, false}) {
    SCOPED_TRACE(integral ? "integral" : "proportional only");
    LoopRun run;
    std::vector<std::string> flags = {"--target-drift", "0.004,-0.002,0"};
    if (!integral) flags.insert(flags.end(), {"--integral-factor", "0"});
    ASSERT_NO_FATAL_FAILURE(
        StartLoopRun(integral ? 208 : 209, integral ? "drift" : "drift-p", kPlanarScene, &run, flags));
    const nlohmann::json body = {{"robot_id", run.robot_id},
                                 {"request", nlohmann::json::parse(SynthRequest(kPlanarScene))},
                                 {"timeout_s", 45.0}};
    const HttpAnswer started = run.server->Request("POST", "/v1/executions", body.dump());
    ASSERT_EQ(started.status, 202) << started.text.substr(0, 400);
    const nlohmann::json end = WaitForEnd(*run.server, started.body["id"], 150.0);
    const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
    ASSERT_FALSE(steps.empty());
    ASSERT_TRUE(steps.back().target_offset_m.has_value());
    // The probe settled the ambiguity though the target moved during it.
    const auto& estimates = end["estimates"];
    EXPECT_TRUE(std::any_of(estimates.begin(), estimates.end(), [](const nlohmann::json& e) {
      return e.value("source", "") == "probe";
    })) << estimates.dump().substr(0, 2000);
    const robot_test::Judgement j = robot_test::JudgeLog(scenario, steps);
    if (!integral) {
      // Never converged while the target moves, and trailing it: its final
      // error is the lag (about 3 px here, at the noisy scene's 3 px
      // tolerance), several times the integral's.
      EXPECT_EQ(end.value("state", "?"), "timeout") << end.dump().substr(0, 2000);
      EXPECT_GT(j.final_image_error_px, 2.0 * integral_final_px) << "the proportional law was expected to lag";
      continue;
    }
    integral_final_px = j.final_image_error_px;
    EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 3000);
    ExpectJudgedReached(scenario, steps);
    std::printf("drifting target: converged %.1f mm from where it began\n",
                1000.0 * steps.back().target_offset_m->norm());
  }
}

// A user states the camera distance 20 % too long. The plan made on it is
// certified for a scene that is not there: tracked in the image, the true
// path is shorter than the planned one and cuts into the obstacle's safe
// sphere (the robot's own obstacle guard is off, so that the plan alone is
// judged). The loop's known-motion estimate refutes the stated distance
// within the first second and replans on the measured scale.
TEST(ClosedLoop, AStatedDistanceTwentyPercentOffIsRefutedByTheKinematics) {
  const std::filesystem::path scene =
      std::filesystem::path(VSPLAN_TEST_DATA_DIR) / "closed_loop" / "obstacle-near-the-path.json";
  const api::Scenario scenario = LoadScenarioAt(scene);
  nlohmann::json request = nlohmann::json::parse(SynthRequest(scene));
  const double true_distance_m = request["scale"]["distance_m"].get<double>();
  request["scale"]["distance_m"] = 1.2 * true_distance_m;
  for (const bool replan : {false, true}) {
    SCOPED_TRACE(replan ? "replanning" : "not replanning");
    LoopRun run;
    ASSERT_NO_FATAL_FAILURE(
        StartLoopRun(replan ? 204 : 205, replan ? "scale" : "scale-blind", scene, &run, {"--obstacle-guard", "off"}));
    const nlohmann::json body = {{"robot_id", run.robot_id}, {"request", request}, {"replan", replan}};
    const HttpAnswer started = run.server->Request("POST", "/v1/executions", body.dump());
    ASSERT_EQ(started.status, 202) << started.text.substr(0, 400);
    const nlohmann::json end = WaitForEnd(*run.server, started.body["id"], 150.0);
    const std::vector<robot_test::LoggedStep> steps = StopAndRead(run);
    const robot_test::Judgement j = robot_test::JudgeLog(scenario, steps);
    if (!replan) {
      EXPECT_FALSE(j.obstacles_clear) << "the wrong plan was expected to cut into the obstacle";
      continue;
    }
    EXPECT_EQ(end.value("state", "?"), "converged") << end.dump().substr(0, 3000);
    ExpectJudgedReached(scenario, steps);
    // The loop's last estimate has the true scale, not the stated one.
    const nlohmann::json& last = end["estimates"].back()["estimate"];
    ASSERT_TRUE(last["t_start_desired_m"].is_array()) << end["estimates"].dump().substr(0, 2000);
    const Eigen::Vector3d t(last["t_start_desired_m"][0].get<double>(), last["t_start_desired_m"][1].get<double>(),
                            last["t_start_desired_m"][2].get<double>());
    EXPECT_NEAR(t.norm(), true_distance_m, 0.05 * true_distance_m);
  }
}

}  // namespace
}  // namespace vsplan::execution_test
