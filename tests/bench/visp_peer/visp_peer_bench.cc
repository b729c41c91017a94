// ViSP 3.5 (GPL, Debian's libvisp-dev) as the peer of vsplan's control-law
// benchmark: vpServo::computeControlLaw with the interaction matrix at the
// current features (vpServo::CURRENT, pseudo-inverse), eye-in-hand, for 4, 9
// and 50 points, as guide/references.md measured it; and, with --tutorial,
// the 4-point tutorial loop (tutorial-ibvs-4pts.cpp) run to |e|^2 < 1e-4 with
// its iteration count and final pose, the known answers vsplan's core tests
// assert. A benchmark peer only: nothing of vsplan links it.
//   build/tests/bench/visp_peer/vsplan_visp_peer_bench --tutorial
//   build/tests/bench/visp_peer/vsplan_visp_peer_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/vs/vpServo.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace {

// n object points: the tutorial's square for 4, a 3 x 3 grid for 9, a seeded
// random cloud otherwise (0.4 m box).
std::vector<vpPoint> ObjectPoints(int n) {
  std::vector<vpPoint> points;
  if (n == 4) {
    for (const auto& xy : {std::pair{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}})
      points.emplace_back(xy.first, xy.second, 0.0);
  } else if (n == 9) {
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) points.emplace_back(0.1 * i, 0.1 * j, 0.0);
  } else {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (int k = 0; k < n; ++k) points.emplace_back(u(rng), u(rng), u(rng) * 0.5);
  }
  return points;
}

void BM_ViSPComputeControlLaw(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<vpPoint> points = ObjectPoints(n);
  const vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  const vpHomogeneousMatrix cMo(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));
  // vpServo keeps pointers to the features: storage that never reallocates.
  std::vector<vpFeaturePoint> p(points.size()), pd(points.size());
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(0.5);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].track(cdMo);
    vpFeatureBuilder::create(pd[i], points[i]);
    points[i].track(cMo);
    vpFeatureBuilder::create(p[i], points[i]);
    task.addFeature(p[i], pd[i]);
  }
  for (auto _ : state) {
    vpColVector v = task.computeControlLaw();
    benchmark::DoNotOptimize(v.data);
  }
}
BENCHMARK(BM_ViSPComputeControlLaw)->Arg(4)->Arg(9)->Arg(50);

// The tutorial's loop until |e|^2 < 1e-4: the first iteration that measures
// it, and the pose measured there.
void RunTutorial(double tx, double ty, double tz, double rz_deg, double rx_deg, double ry_deg, int max_iterations) {
  std::vector<vpPoint> points = ObjectPoints(4);
  vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  vpHomogeneousMatrix cMo(tx, ty, tz, vpMath::rad(rx_deg), vpMath::rad(ry_deg), vpMath::rad(rz_deg));
  std::vector<vpFeaturePoint> p(4), pd(4);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(0.5);
  for (std::size_t i = 0; i < 4; ++i) {
    points[i].track(cdMo);
    vpFeatureBuilder::create(pd[i], points[i]);
    points[i].track(cMo);
    vpFeatureBuilder::create(p[i], points[i]);
    task.addFeature(p[i], pd[i]);
  }
  vpSimulatorCamera robot;
  robot.setSamplingTime(0.040);
  vpHomogeneousMatrix wMc;
  robot.getPosition(wMc);
  const vpHomogeneousMatrix wMo = wMc * cMo;
  double farthest = 0.0;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    robot.getPosition(wMc);
    cMo = wMc.inverse() * wMo;
    farthest = std::max(farthest, cMo.getTranslationVector().frobeniusNorm());
    for (std::size_t i = 0; i < 4; ++i) {
      points[i].track(cMo);
      vpFeatureBuilder::create(p[i], points[i]);
    }
    const vpColVector v = task.computeControlLaw();
    if (task.getError().sumSquare() < 0.0001) {
      std::printf("  converged at iteration %d; cMo t = (%.6f, %.6f, %.6f) m; farthest %.6f m\n", iteration, cMo[0][3],
                  cMo[1][3], cMo[2][3], farthest);
      return;
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  std::printf("  not converged after %d iterations; farthest %.6f m\n", max_iterations, farthest);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--tutorial") == 0) {
    std::printf("tutorial-ibvs-4pts (lambda 0.5, dt 0.04 s, stop at |e|^2 < 1e-4):\n");
    RunTutorial(0.15, -0.1, 1.0, 50, 10, -10, 1000);
    std::printf("Chaumette conundrum, theta_z = 180 deg, 300 iterations:\n");
    RunTutorial(0, 0, 0.75, 180, 0, 0, 300);
    std::printf("theta_z = 170 deg:\n");
    RunTutorial(0, 0, 0.75, 170, 0, 0, 2000);
    std::printf("theta_z = 90 deg:\n");
    RunTutorial(0, 0, 0.75, 90, 0, 0, 2000);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
