#pragma once
// What the execution manager holds of one execution (execution_manager.h):
// its settings, the plan revision the robot tracks and its clock, the
// robot's feedback, the trace for the plot, and for a closed loop the loop's
// state. Guarded by the manager's mutex.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vsplan/core/estimation/known_motion_estimation.h"
#include "vsplan/core/path/motion_pose.h"
#include "vsplan/core/tracking/reference_clock.h"
#include "vsplan/core/tracking/tracked_plan.h"
#include "vsplan/dds/endpoints.h"
#include "vsplan/dds/messages.h"
#include "vsplan/service/executions/execution_manager.h"

namespace vsplan::service {

using ExecutionClock = std::chrono::steady_clock;

// A plan revision the robot tracks, or is about to.
struct TrackedRevision {
  std::uint32_t number = 1;
  std::string plan_id;
  std::shared_ptr<const nlohmann::json> plan_json;
  TrackedPlan plan;
  nlohmann::json summary = nlohmann::json::object();  // the worker's (margins, revision, ...)
  bool probe = false;                                 // followed by kinematics; never final
  double lambda1_per_s = 0.5;                         // its clock's
  // A plan followed by kinematics while planned features are hidden; never
  // final (the loop returns to image tracking once they are seen again).
  bool bridging = false;
  bool by_kinematics() const { return probe || bridging; }
};

// A revision published and waiting for the instant its references begin.
struct PendingSwitch {
  TrackedRevision revision;
  ExecutionClock::time_point switch_at;
};

// A replan asked of the planner, in flight.
struct PlanningJob {
  std::string reason;
  ExecutionClock::time_point submitted;
  ExecutionClock::time_point switch_at;  // the instant its revision was planned from
};

// The closed loop's state (docs/closed_loop.md).
struct LoopState {
  std::string request_json;
  std::size_t correspondences = 0;  // of the request
  bool replan_enabled = true;
  ExecutionPhase phase = ExecutionPhase::kTracking;
  nlohmann::json belief = nullptr;  // the resolved estimate (api/revision_codec.h), null before
  std::vector<RevisionRecord> revisions;
  std::vector<ReplanRecord> replans;
  std::vector<EstimateRecord> estimates;
  std::optional<PendingSwitch> pending;
  std::optional<PlanningJob> job;
  // The end of a probe: the robot's views over its last periods there.
  std::vector<dds::RobotFeedbackMessage> probe_window;
  std::optional<ExecutionClock::time_point> probe_end_since;  // the probe's clock passed kProbeEndW
  int probes = 0;
  // The robot's recent views with their kinematic poses, for replans
  // (one every kViewSpacingS, the last kRecentViews).
  std::deque<nlohmann::json> recent_views;
  // The views at the probes' ends: every later estimate is refined on them
  // too (the evidence that settled the hypotheses is not dropped).
  std::vector<nlohmann::json> probe_views;
  ExecutionClock::time_point last_view_kept;
  ExecutionClock::time_point last_replan;  // the last switch
  ExecutionClock::time_point last_job;     // the last revision job asked
  ExecutionClock::time_point last_estimate_check;
  bool replan_requested = false;
  int unseen_periods = 0;             // consecutive periods with a planned feature not seen
  int seen_periods = 0;               // consecutive periods with every bridged feature seen
  std::vector<int> bridged_features;  // the correspondences the image plan tracked before a bridge
};

struct ExecutionRecord {
  std::string id, plan_id;
  ExecutionSettings settings;
  TrackedRevision current;  // what the references are the clock for
  ExecutionState state = ExecutionState::kPending;
  std::string reason;
  ExecutionClock::time_point created, tracking_since, next_reference, last_start_sent, ended;
  ExecutionClock::time_point revision_since;  // the current revision's clock started here
  bool begun = false;
  bool cancel_requested = false;
  std::uint64_t control_seq = 0;
  std::uint64_t reference_seq = 0;
  ReferenceClock clock;
  std::optional<dds::Writer<dds::TrackingReferenceMessage>> references;
  ExecutionClock::time_point first_reference, last_reference;
  std::vector<std::uint32_t> published_revisions;  // TrackingPlan instances to dispose at the end
  // Feedback.
  bool acknowledged = false;
  std::optional<ExecutionClock::time_point> last_feedback;
  std::int64_t last_feedback_stamp_ns = 0;
  std::uint64_t last_robot_seq = 0;
  std::optional<dds::RobotFeedbackMessage> latest;
  // The camera dead-reckoned from the twists the robot reported (metres,
  // start frame), for a robot without kinematics.
  MotionPose T_initial_camera{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
  std::vector<ExecutedSample> trace;
  std::optional<LoopState> loop;
};

// The manager's private types (execution_manager.h), for its two sources.
struct ExecutionManager::Execution : ExecutionRecord {};

struct ExecutionManager::Endpoints {
  dds::Writer<dds::TrackingPlanMessage> plans;
  dds::Writer<dds::ExecutionControlMessage> control;
  dds::Reader<dds::RobotFeedbackMessage> feedback;
};

}  // namespace vsplan::service
