#include "vsplan/core/planners/plan_samples.h"

#include "vsplan/core/base/result.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/path/sampled_motion.h"

namespace vsplan {

PoseSample PlannedPose(const Plan& plan, double w) {
  if (plan.path) return {w, plan.path->R_initial_camera(w), plan.path->t_initial_camera(w)};
  VSPLAN_CHECK(plan.motion.has_value());
  const MotionPose pose = PoseAtTime(*plan.motion, w * MotionDuration(*plan.motion));
  return {w, pose.R_initial_camera, pose.t_initial_camera};
}

PlanSamples SamplePlan(const Plan& plan, const PlanningScene& scene, int count) {
  VSPLAN_CHECK(count >= 2);
  PlanSamples samples;
  const size_t features = scene.points_initial.size();
  samples.pixels.assign(features, {});
  samples.virtual_points.assign(features, {});
  for (int k = 0; k < count; ++k) {
    const PoseSample pose = PlannedPose(plan, static_cast<double>(k) / (count - 1));
    samples.poses.push_back(pose);
    for (size_t i = 0; i < features; ++i) {
      const std::optional<Eigen::Vector2d> pixel =
          CorrectedPixel(scene, static_cast<int>(i), pose.R_initial_camera, pose.t_initial_camera, pose.w);
      samples.pixels[i].push_back(pixel);
      samples.virtual_points[i].push_back(pixel ? scene.camera.LiftToVirtualPlane(*pixel) : std::nullopt);
    }
  }
  return samples;
}

}  // namespace vsplan
