#pragma once
// When the closed loop acts, and on what (docs/closed_loop.md): the end of a
// probe and the view made there, the replan triggers, the jobs sent to the
// planner. Pure functions of the feedback and the plan; the execution
// manager (execution_manager_loop.cc) calls them on its streaming thread.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vsplan/core/closedloop/next_revision.h"
#include "vsplan/core/tracking/tracked_plan.h"
#include "vsplan/dds/messages.h"

namespace vsplan::service {

// A probe's clock runs at this lambda1 (1/s, Shen–Chesi (42)): its short
// path (at most 15 cm, probe_planner.h) is done to w = 0.99 in 3 s.
inline constexpr double kProbeLambda1PerS = 1.5;
// The probe is over once its clock passes this w and the robot is still:
// the camera is within 1 % of the probe's length of its end.
inline constexpr double kProbeEndW = 0.99;
// Still: the commanded twist averaged over the view's window below these
// (2 mm/s, 0.2 deg/s). The mean, not every sample: the pose law answers the
// kinematics' white noise with a zero-mean twist (0.5 mm of noise at
// lambda2 = 2/s is 1 mm/s a period) that would keep any one sample moving.
inline constexpr double kStillLinearMps = 0.002;
inline constexpr double kStillAngularRadps = 0.0035;
// The view at the end of a probe averages this many periods (0.2 s at
// 100 Hz): the pixel noise of the third view falls by sqrt(20).
inline constexpr int kProbeViewSamples = 20;
// Probes per execution: a probe's end that leaves several minima is probed
// again from there (its view kept), once.
inline constexpr int kMaxProbes = 2;
// A feature counts in the probe's view when it is seen in this share of
// the periods averaged. While a feature is missing there (an occluder
// passing), the view waits for it up to kProbeViewWaitS after the probe's
// clock passed kProbeEndW, then settles with the features it has.
inline constexpr double kProbeViewSeenShare = 0.8;
inline constexpr double kProbeViewWaitS = 3.0;
// A replanned revision is planned for the robot's state this long after the
// replan is asked (the planner takes tens of milliseconds; the switch waits
// for that instant when the plan comes early).
inline constexpr double kSwitchLeadS = 0.25;
// Replans are at least this far apart, or kMinSafetyReplanIntervalS for a
// feature that is not seen any more; at most kMaxReplans per execution.
inline constexpr double kMinReplanIntervalS = 1.0;
inline constexpr double kMinSafetyReplanIntervalS = 0.3;
inline constexpr int kMaxReplans = 20;
// A replan when the tracking error of a feature uses this share of the
// room the plan certified between the planned image trajectories and the
// image margin (the image atom's certified lower bound minus the required
// margin, px), and is above the floor (noise and the tracking law's lag).
inline constexpr double kErrorShareOfImageRoom = 0.5;
inline constexpr double kMinTrackingErrorBoundPx = 3.0;
// A planned feature not seen for this many periods in a row; the revision
// planned then is followed by the robot's kinematics (it needs no feature)
// until every feature the image plan before it tracked is seen again for
// kSeenPeriodsForImage periods in a row, when a replan returns to image
// tracking.
inline constexpr int kUnseenPeriodsForReplan = 5;
inline constexpr int kSeenPeriodsForImage = 10;
// The estimate is refined from the robot's recent views this often, and a
// refined desired pose this many sigmas from the plan's is a reason to
// replan.
inline constexpr double kEstimateCheckIntervalS = 2.0;
inline constexpr double kEstimateMovedSigmas = 3.0;
inline constexpr double kEstimateImprovedRatio = 0.5;
// The recent views kept for a replan: one every kViewSpacingS, the last
// kRecentViews (a moving target drifts little over them).
inline constexpr double kViewSpacingS = 0.5;
inline constexpr std::size_t kRecentViews = 3;

// A pose from the JSON of a revision summary: 3 rows of 3 and 3 numbers
// (throws nlohmann::json::exception on any other shape).
Eigen::Isometry3d PoseOf(const nlohmann::json& rows, const nlohmann::json& t);

// The pixels of a feedback sample by correspondence index (`count` entries).
ViewPixels PixelsOf(const dds::RobotFeedbackMessage& feedback, std::size_t count);

bool IsStill(const std::vector<dds::RobotFeedbackMessage>& window);

// The view at the end of a probe: each feature's mean pixel where it was
// seen in kProbeViewSeenShare of the window, the mean kinematic pose (the
// translations' mean, the rotation of the middle sample: the robot is
// still). nullopt when a sample has no kinematic pose.
std::optional<LoopView> AveragedView(const std::vector<dds::RobotFeedbackMessage>& window, std::size_t count);

// A view of one feedback sample with its kinematic pose (nullopt without).
std::optional<LoopView> ViewOf(const dds::RobotFeedbackMessage& feedback, std::size_t count);

// How the robot tracks: the largest distance of a planned feature from its
// planned pixel at the robot's w, and the planned features not seen.
struct TrackingStatus {
  double max_error_px = 0.0;
  int unseen = 0;
};
TrackingStatus StatusOf(const TrackedPlan& plan, const dds::RobotFeedbackMessage& feedback);

// Whether what the robot measures keeps the image constraint itself: every
// planned feature seen, inside the image shrunk by `margin_px` and out of
// the dead zone. An uncertified replan keeps the current plan while it does
// (the constraint the certificate protects, measured directly).
bool KeepsImageMargin(const TrackedPlan& plan, const dds::RobotFeedbackMessage& feedback, double margin_px);
// The same for the planned features seen, at least `min_seen` of them (a
// feature hidden by an occluder cannot be judged; the robot's own guard
// stops it below its minimum of features).
bool SeenFeaturesKeepImageMargin(const TrackedPlan& plan, const dds::RobotFeedbackMessage& feedback, double margin_px,
                                 int min_seen);
// The robot's default minimum of tracked features (vsplan-robot --min-features).
inline constexpr int kRobotMinFeatures = 4;

// The request's image margin (px; 0 when it names none).
double ImageMarginOf(const std::string& request_json);

// The tracking error a plan allows before a replan (px): kErrorShareOfImageRoom
// of its certified image room (summary "margins" "image_px": lower_bound -
// required), at least kMinTrackingErrorBoundPx; infinity when the plan has
// no image margin to speak of (a probe is followed by kinematics).
double TrackingErrorBoundPx(const nlohmann::json& summary);

// The job of the next revision (api/revision_codec.h); probes_left at a
// probe's end.
std::string RevisionJob(const std::string& request_json, const std::vector<nlohmann::json>& views,
                        const std::optional<RevisionStart>& start, const nlohmann::json& belief, int probes_left = 0);

// Whether a refined belief moved the desired pose beyond kEstimateMovedSigmas
// of the previous one's uncertainty (rotation or translation), or knows it
// much better (a sigma at most kEstimateImprovedRatio of the previous one's:
// the plan was made on an estimate the robot's views have since sharpened),
// and by how much (a sentence).
std::optional<std::string> EstimateMoved(const nlohmann::json& previous, const nlohmann::json& refined);

}  // namespace vsplan::service
