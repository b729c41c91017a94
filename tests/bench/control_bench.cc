// The robot's control step (issue: the robot side §3): the tracking law of
// Shen–Chesi (43) and classic IBVS on n virtual-plane point features, the
// whole per-period controller (planned features s_p(w), ds_p/dw, lifting,
// pose refinement for the depths of (44), the law, saturation), against the
// target of 10 µs for 9 points and ViSP's vpServo::computeControlLaw (run
// tests/bench/visp_peer beside it in the same session: control_law_bench.sh).
//   build/tests/bench/vsplan_control_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "vsplan/core/control/camera_twist.h"
#include "vsplan/core/control/control_laws.h"
#include "vsplan/core/control/feature_depth.h"
#include "vsplan/core/geometry/rotation.h"
#include "vsplan/core/sim/eye_in_hand_simulator.h"
#include "vsplan/core/tracking/reference_clock.h"
#include "vsplan/core/tracking/tracking_controller.h"

namespace vsplan {
namespace {

struct Features {
  std::vector<Eigen::Vector2d> current, planned, derivative;
  std::vector<double> depths;
};

// n points in a 0.4 m box 1 m ahead, seen from a slightly moved camera.
Features MakeFeatures(int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2), depth(0.8, 1.2), small(-0.01, 0.01);
  Features f;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d p(lateral(rng), lateral(rng), depth(rng));
    f.current.push_back(p.head<2>() / p.z());
    f.planned.push_back(f.current.back() + Eigen::Vector2d(small(rng), small(rng)));
    f.derivative.emplace_back(small(rng) * 10, small(rng) * 10);
    f.depths.push_back(p.z());
  }
  return f;
}

void BM_TrackingLaw(benchmark::State& state) {
  const Features f = MakeFeatures(static_cast<int>(state.range(0)));
  const TwistLimits limits;
  for (auto _ : state) {
    const CameraTwist twist = TrackingTwist(f.current, f.planned, f.derivative, f.depths, PathRate(0.5, 0.3), 2.0);
    benchmark::DoNotOptimize(SaturateTwist(twist, limits));
  }
}
BENCHMARK(BM_TrackingLaw)->Arg(4)->Arg(9)->Arg(50);

void BM_IbvsLaw(benchmark::State& state) {
  const Features f = MakeFeatures(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(IbvsTwist(f.current, f.planned, f.depths, 0.5));
}
BENCHMARK(BM_IbvsLaw)->Arg(4)->Arg(9)->Arg(50);

void BM_PoseRefinement(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2), depth(0.8, 1.2);
  const MotionPose truth{ExpSO3(Eigen::Vector3d(0.02, -0.01, 0.03)), Eigen::Vector3d(0.01, 0.0, 0.02)};
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> observed;
  for (int j = 0; j < n; ++j) {
    points.emplace_back(lateral(rng), lateral(rng), depth(rng));
    const Eigen::Vector3d p = truth.R_initial_camera.transpose() * (points.back() - truth.t_initial_camera);
    observed.push_back(p.head<2>() / p.z());
  }
  for (auto _ : state) benchmark::DoNotOptimize(RefineCameraPose(points, observed, MotionPose{}));
}
BENCHMARK(BM_PoseRefinement)->Arg(9)->Arg(50);

// A plan of n points: the camera moves 0.3 m and turns 20 degrees along a
// bent degree-2 path.
TrackedPlan MakePlan(int n) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2), depth(0.9, 1.1);
  TrackedPlan plan;
  plan.scene.camera = UnifiedCamera(CameraIntrinsics{600.0, 600.0, 319.5, 239.5, 0.0, 0.0, 640, 480, 0.0});
  plan.scene.metric = true;
  for (int j = 0; j < n; ++j) {
    plan.scene.points_initial.emplace_back(lateral(rng), lateral(rng), depth(rng));
    plan.scene.correspondence_index.push_back(j);
    plan.scene.pixel_correction_initial.emplace_back(0.3, -0.2);
    plan.scene.pixel_correction_desired.emplace_back(-0.1, 0.4);
  }
  plan.scene.R_initial_desired = ExpSO3(Eigen::Vector3d(0.1, -0.3, 0.2));
  plan.scene.t_initial_desired = Eigen::Vector3d(0.15, -0.1, 0.2);
  plan.path = CameraPath(plan.scene.R_initial_desired, plan.scene.t_initial_desired, 2, 2,
                         {Eigen::Vector4d(0.02, -0.03, 0.05, 0.01)}, {Eigen::Vector3d(0.05, 0.04, 0.02)});
  return plan;
}

// One control period of vsplan-robot's controller at w = 0.3, the view
// measured 1 px off the plan.
void BM_ControllerStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TrackedPlan plan = MakePlan(n);
  const PlannedFeatures planned = EvaluatePlannedFeatures(plan, 0.3);
  std::vector<std::optional<Eigen::Vector2d>> measured;
  for (const PlannedFeature& f : planned.features) measured.push_back(*f.pixel + Eigen::Vector2d(1.0, -1.0));
  TrackingController controller(plan, ControllerOptions{});
  const ReferenceClock clock{0.713, 0.3, 0.5, 2.0, false};
  for (auto _ : state) benchmark::DoNotOptimize(controller.Step(measured, clock));
}
BENCHMARK(BM_ControllerStep)->Arg(9)->Arg(50);

}  // namespace
}  // namespace vsplan

BENCHMARK_MAIN();
