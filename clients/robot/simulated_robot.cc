#include "simulated_robot.h"

namespace vsplan::robot {

void SimulatedRobot::AdvanceToNow() {
  const double elapsed = clock_.NowS() - simulator_.time_s();
  if (elapsed > 0.0) simulator_.Apply(held_, elapsed);
}

FeatureFrame SimulatedRobot::ReadFeatures() {
  AdvanceToNow();
  CameraView view = simulator_.Observe();
  return FeatureFrame{view.time_s, std::move(view.pixels)};
}

void SimulatedRobot::SendTwist(const CameraTwist& twist_camera) {
  AdvanceToNow();
  held_ = twist_camera;
}

}  // namespace vsplan::robot
