#pragma once
// The simulator as a robot (robot.h): core's eye-in-hand simulator with the
// scenario's true camera and scene, moved by the held twist up to the loop
// clock's present at every call.

#include "loop_clock.h"
#include "robot.h"
#include "vsplan/core/sim/eye_in_hand_simulator.h"

namespace vsplan::robot {

class SimulatedRobot : public Robot {
 public:
  // The clock must outlive the robot.
  SimulatedRobot(EyeInHandSimulator simulator, const LoopClock& clock)
      : simulator_(std::move(simulator)), clock_(clock) {}

  FeatureFrame ReadFeatures() override;
  void SendTwist(const CameraTwist& twist_camera) override;
  void Stop() override { SendTwist(CameraTwist{}); }
  std::optional<MotionPose> CameraPose() const override { return simulator_.pose(); }

 private:
  void AdvanceToNow();

  EyeInHandSimulator simulator_;
  const LoopClock& clock_;
  CameraTwist held_;
};

}  // namespace vsplan::robot
