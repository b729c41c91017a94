// The closed loop of ExecutionManager (execution_manager.h,
// docs/closed_loop.md): the end of a probe, the replan triggers, the jobs
// and their answers, the switch to a new revision. Runs on the streaming
// thread under the manager's mutex, but StartLoop and RequestReplan.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "closed_loop_policy.h"
#include "execution_record.h"
#include "vsplan/api/revision_codec.h"
#include "vsplan/api/tracked_plan_codec.h"
#include "vsplan/core/tracking/switch_prediction.h"
#include "vsplan/service/executions/execution_manager.h"

namespace vsplan::service {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// The planning budget of a revision job (ms): a probe's end waits for it at
// rest; a replan is planned while the robot moves, for an instant
// kSwitchLeadS ahead, and a late one is still used.
constexpr double kRevisionBudgetMs = 2000.0;
constexpr double kReplanBudgetMs = 1000.0;
// A revision's references begin at least this long after its plan was
// written (the robot ignores references for a revision it does not hold).
constexpr double kPlanDeliveryS = 0.05;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The estimate of a plan (its "estimate" member), for the record.
json EstimateOfPlan(const json& plan) {
  const json estimate = plan.value("estimate", json::object());
  json record = {{"R_start_desired", estimate.value("R_initial_desired", json(nullptr))},
                 {"t_start_desired", estimate.value("t_initial_desired", json(nullptr))},
                 {"metric", estimate.value("metric", json(nullptr))},
                 {"ambiguous", estimate.value("ambiguous", json(false))}};
  if (estimate.contains("uncertainty")) record["uncertainty"] = estimate["uncertainty"];
  if (estimate.contains("hypotheses")) record["hypotheses"] = estimate["hypotheses"];
  return record;
}

// The belief of a revision, for the record (what the robot's views made of the estimate).
json EstimateOfBelief(const json& belief) {
  return {{"R_start_desired", belief.value("R_start_desired", json(nullptr))},
          {"t_start_desired_m", belief.value("t_start_desired_m", json(nullptr))},
          {"metres_per_unit", belief.value("metres_per_unit", json(nullptr))},
          {"rotation_sigma_deg", belief.value("rotation_sigma_deg", json(nullptr))},
          {"translation_sigma_m", belief.value("translation_sigma_m", json(nullptr))},
          {"rms_px", belief.value("rms_px", json(nullptr))},
          {"target_translates", belief.value("target_translates", false)},
          {"target_offset_m", belief.value("target_offset_m", json(nullptr))},
          {"target_offset_sigma_m", belief.value("target_offset_sigma_m", json(nullptr))}};
}

RevisionRecord RecordOf(int number, const std::string& kind, const std::string& reason, const RevisionAnswer& answer,
                        double planned_at_s) {
  const json revision = answer.summary.value("revision", json::object());
  return {number,
          kind,
          reason,
          answer.plan_id,
          planned_at_s,
          std::nullopt,
          answer.summary.value("margins", json(nullptr)),
          revision.value("probe", json(nullptr)),
          answer.summary.value("planning_ms", 0.0)};
}

// Why a planned revision is not certified: its status, its binding
// constraint and the plan id (stored: GET /v1/plans/{id} shows it all).
std::string UncertifiedWhy(const RevisionAnswer& answer) {
  std::string why = "plan " + answer.plan_id + " of status " + answer.summary.value("status", std::string("?"));
  const json binding = answer.summary.value("binding", json(nullptr));
  if (binding.is_object())
    why += ", binding " + binding.value("kind", std::string("?")) + " " + std::to_string(binding.value("index", -1)) +
           " at w = " + std::to_string(binding.value("w", 0.0)) + " (lower bound " +
           std::to_string(binding.value("lower_bound", 0.0)) + ", required " +
           std::to_string(binding.value("required", 0.0)) + ")";
  return why;
}

bool IsProbe(const RevisionAnswer& answer) {
  return answer.summary.value("revision", json::object()).value("kind", "") == "probe";
}

}  // namespace

std::optional<TrackedPlan> TrackedPlanOfRevision(const RevisionAnswer& answer) {
  if (!answer.plan) return std::nullopt;
  api::ApiResult<TrackedPlan> tracked = api::DecodeTrackedPlan(*answer.plan);
  if (!tracked.ok()) return std::nullopt;
  TrackedPlan plan = std::move(tracked).value();
  const json revision = answer.summary.value("revision", json::object());
  plan.mode = IsProbe(answer) ? TrackingMode::kPose : TrackingMode::kImage;
  try {
    plan.T_start_initial = PoseOf(revision.at("R_start_initial"), revision.at("t_start_initial_m"));
  } catch (const json::exception&) {
    return std::nullopt;
  }
  return plan;
}

namespace {

std::size_t CorrespondencesOf(const std::string& request_json) {
  return json::parse(request_json).at("correspondences").size();
}

}  // namespace

ExecutionManager::StartResult ExecutionManager::StartLoop(LoopStart start, const ExecutionSettings& settings) {
  VSPLAN_CHECK(planner_ != nullptr && start.first.plan);
  const bool probe = IsProbe(start.first);
  auto e = std::make_unique<Execution>();
  e->plan_id = start.first.plan_id;
  e->settings = settings;
  e->current = {1,
                start.first.plan_id,
                start.first.plan,
                std::move(start.tracked),
                start.first.summary,
                probe,
                probe ? kProbeLambda1PerS : settings.lambda1_per_s};
  LoopState loop;
  loop.request_json = std::move(start.request_json);
  loop.correspondences = CorrespondencesOf(loop.request_json);
  loop.replan_enabled = start.replan;
  loop.phase = probe ? ExecutionPhase::kProbing : ExecutionPhase::kTracking;
  const json& hypotheses = start.first.plan->value("estimate", json::object()).value("hypotheses", json::array());
  loop.revisions.push_back(RecordOf(1, probe ? "probe" : "plan",
                                    probe ? "the two views leave " + std::to_string(hypotheses.size()) +
                                                " hypotheses: a probe certified under every one settles them"
                                          : "the request's two views",
                                    start.first, 0.0));
  loop.revisions.back().switched_at_s = 0.0;
  loop.revisions.back().tracking = probe ? "kinematics" : "image";
  loop.estimates.push_back({0.0, "two_views", EstimateOfPlan(*start.first.plan)});
  e->loop = std::move(loop);
  return Insert(std::move(e));
}

ExecutionManager::ReplanResult ExecutionManager::RequestReplan(const std::string& id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = executions_.find(id);
  if (it == executions_.end()) return {};
  Execution& e = *it->second;
  const bool accepted = e.loop && !IsEndState(e.state) && e.loop->replan_enabled;
  if (accepted) e.loop->replan_requested = true;
  return {SnapshotOf(e, Clock::now()), accepted};
}

void ExecutionManager::FollowLoop(Execution& e, const dds::RobotFeedbackMessage& f, Clock::time_point now) {
  LoopState& loop = *e.loop;
  if (f.revision != e.current.number || loop.job || loop.pending) return;
  if (const std::optional<LoopView> view = ViewOf(f, loop.correspondences);
      view && Seconds(now - loop.last_view_kept) >= kViewSpacingS) {
    loop.recent_views.push_back(api::EncodeLoopView(*view));
    if (loop.recent_views.size() > kRecentViews) loop.recent_views.pop_front();
    loop.last_view_kept = now;
  }
  if (e.current.probe) {
    FollowProbe(e, f, now);
  } else if (loop.replan_enabled && f.T_start_camera) {
    if (const std::optional<std::string> reason = ReplanReason(e, f, now)) SubmitReplan(e, f, *reason, now);
  }
}

void ExecutionManager::FollowProbe(Execution& e, const dds::RobotFeedbackMessage& f, Clock::time_point now) {
  LoopState& loop = *e.loop;
  if (e.clock.w < kProbeEndW) {
    loop.probe_window.clear();
    loop.probe_end_since.reset();
    return;
  }
  if (!loop.probe_end_since) loop.probe_end_since = now;
  // The last kProbeViewSamples periods, once the robot is still over them.
  loop.probe_window.push_back(f);
  if (loop.probe_window.size() > static_cast<std::size_t>(kProbeViewSamples))
    loop.probe_window.erase(loop.probe_window.begin());
  if (loop.probe_window.size() < static_cast<std::size_t>(kProbeViewSamples) || !IsStill(loop.probe_window)) return;
  const std::optional<LoopView> view = AveragedView(loop.probe_window, loop.correspondences);
  const bool every_feature = view && std::all_of(view->pixels.begin(), view->pixels.end(),
                                                 [](const std::optional<Eigen::Vector2d>& p) { return p.has_value(); });
  if (view && !every_feature && Seconds(now - *loop.probe_end_since) < kProbeViewWaitS) return;
  loop.probe_window.clear();
  if (!view) {
    End(e, ExecutionState::kFailed, "the robot reports no kinematic pose: the end of a probe needs it", true);
    return;
  }
  ++loop.probes;
  loop.probe_views.push_back(api::EncodeLoopView(*view));
  SubmitJob(e, RevisionJob(loop.request_json, loop.probe_views, std::nullopt, nullptr, kMaxProbes - loop.probes),
            "probe_end", now, now);
}

std::optional<std::string> ExecutionManager::ReplanReason(Execution& e, const dds::RobotFeedbackMessage& f,
                                                          Clock::time_point now) {
  LoopState& loop = *e.loop;
  const TrackingStatus status = StatusOf(e.current.plan, f);
  loop.unseen_periods = status.unseen > 0 ? loop.unseen_periods + 1 : 0;
  // Seen again: every feature the image plan before the bridge tracked, not
  // only the bridging plan's (made while one was hidden, it does not have it).
  const ViewPixels seen = PixelsOf(f, loop.correspondences);
  const bool every_feature = std::all_of(loop.bridged_features.begin(), loop.bridged_features.end(),
                                         [&](int j) { return seen.at(static_cast<std::size_t>(j)).has_value(); });
  loop.seen_periods = every_feature ? loop.seen_periods + 1 : 0;
  // The rate bound: since the last switch or the last job, whichever is later
  // (a replan that was not used counts too).
  const double since_replan_s = Seconds(now - std::max(loop.last_replan, loop.last_job));
  // Back from kinematics to the image once every feature is seen again (not
  // counted against kMaxReplans: it ends what feature_lost began).
  if (e.current.bridging) {
    if (loop.seen_periods >= kSeenPeriodsForImage && since_replan_s >= kMinSafetyReplanIntervalS)
      return "features_back";
    if (loop.replan_requested && since_replan_s >= kMinSafetyReplanIntervalS) return "requested";
    return std::nullopt;
  }
  // Replans that acted count against kMaxReplans; an estimate check whose
  // estimate had not moved did not act.
  const auto replans = std::count_if(loop.replans.begin(), loop.replans.end(),
                                     [](const ReplanRecord& r) { return r.outcome != "discarded"; });
  if (replans >= kMaxReplans) return std::nullopt;
  if (loop.replan_requested && since_replan_s >= kMinSafetyReplanIntervalS) return "requested";
  if (loop.unseen_periods >= kUnseenPeriodsForReplan && since_replan_s >= kMinSafetyReplanIntervalS)
    return "feature_lost";
  if (status.max_error_px > TrackingErrorBoundPx(e.current.summary) && since_replan_s >= kMinReplanIntervalS)
    return "tracking_error";
  if (loop.recent_views.size() >= 2 && Seconds(now - loop.last_estimate_check) >= kEstimateCheckIntervalS &&
      since_replan_s >= kMinReplanIntervalS)
    return "estimate_check";
  return std::nullopt;
}

void ExecutionManager::SubmitReplan(Execution& e, const dds::RobotFeedbackMessage& f, const std::string& reason,
                                    Clock::time_point now) {
  LoopState& loop = *e.loop;
  loop.replan_requested = false;
  if (reason == "estimate_check") loop.last_estimate_check = now;
  const Clock::time_point switch_at = now + std::chrono::microseconds(static_cast<long long>(kSwitchLeadS * 1e6));
  const double w_switch =
      ClockAt(Seconds(switch_at - e.revision_since), e.current.lambda1_per_s, e.settings.lambda2_per_s).w;
  const SwitchPrediction prediction =
      PredictAtSwitch(e.current.plan, std::clamp(f.w, 0.0, 1.0), *f.T_start_camera, PixelsOf(f, loop.correspondences),
                      w_switch, e.current.lambda1_per_s);
  const RevisionStart start{prediction.T_start_camera, prediction.pixels,
                            InitialRate{prediction.velocity_camera.linear_camera_mps,
                                        prediction.velocity_camera.angular_camera_radps, e.settings.lambda1_per_s}};
  std::vector<json> views = loop.probe_views;
  views.insert(views.end(), loop.recent_views.begin(), loop.recent_views.end());
  SubmitJob(e, RevisionJob(loop.request_json, views, start, loop.belief), reason, now, switch_at);
}

void ExecutionManager::SubmitJob(Execution& e, const std::string& job_json, const std::string& reason,
                                 Clock::time_point now, Clock::time_point switch_at) {
  LoopState& loop = *e.loop;
  loop.job = PlanningJob{reason, now, switch_at};
  loop.last_job = now;
  if (loop.phase == ExecutionPhase::kTracking) loop.phase = ExecutionPhase::kReplanning;
  const std::string id = e.id;
  const double budget_ms = reason == "probe_end" ? kRevisionBudgetMs : kReplanBudgetMs;
  planner_->Submit(job_json, budget_ms, [this, id](RevisionAnswer answer) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      answers_.push_back({id, std::move(answer)});
    }
    wake_.notify_all();
  });
}

void ExecutionManager::TakeAnswers(Clock::time_point now) {
  std::vector<Answer> answers;
  answers.swap(answers_);
  for (Answer& answer : answers) {
    const auto it = executions_.find(answer.execution_id);
    if (it == executions_.end() || IsEndState(it->second->state) || !it->second->loop) continue;
    ApplyAnswer(*it->second, std::move(answer.answer), now);
  }
}

void ExecutionManager::ApplyAnswer(Execution& e, RevisionAnswer answer, Clock::time_point now) {
  LoopState& loop = *e.loop;
  if (!loop.job) return;
  const PlanningJob job = *loop.job;
  loop.job.reset();
  if (loop.phase == ExecutionPhase::kReplanning) loop.phase = ExecutionPhase::kTracking;
  const double time_s = Seconds(now - e.created);
  const bool certified = answer.ok && answer.summary.value("certified", false);
  const std::string why = answer.ok ? UncertifiedWhy(answer) : answer.code + ": " + answer.message;
  const json belief = answer.summary.value("revision", json::object()).value("belief", json(nullptr));
  if (!belief.is_null())
    loop.estimates.push_back({time_s, job.reason == "probe_end" ? "probe" : "replan", EstimateOfBelief(belief)});
  if (job.reason == "probe_end") {
    if (!certified)
      return End(e, ExecutionState::kFailed, "the probe's end did not give a certified plan: " + why, true);
    if (IsProbe(answer))
      return Adopt(e, std::move(answer), "probe",
                   "the probe's end left several minima: another probe from there, certified under each", now, now);
    return Adopt(e, std::move(answer), "plan", "the probe settled the estimate", now, now);
  }
  // A replan is planned for the robot's state at its switch instant; one that
  // cannot reach the robot by then starts somewhere the robot is not (a jump
  // of the planned features, an uncertified transient): it is not used.
  const double late_s =
      Seconds(now + std::chrono::microseconds(static_cast<long long>(kPlanDeliveryS * 1e6)) - job.switch_at);
  if (certified && late_s > 0.0) {
    loop.replans.push_back(
        {time_s,
         job.reason,
         "kept",
         "the replan came " + std::to_string(late_s) + " s too late for its switch instant; the current plan goes on",
         {}});
    return;
  }
  std::optional<std::string> moved;
  if (job.reason == "estimate_check") {
    moved = EstimateMoved(loop.belief.is_null() ? json(nullptr) : loop.belief, belief);
    if (loop.belief.is_null() && certified) moved = "the first estimate refined on the robot's views";
    if (!moved) {
      loop.replans.push_back({time_s, job.reason, "discarded", "the refined estimate is within its uncertainty", {}});
      return;
    }
  }
  if (!certified) return KeepOrStop(e, job, why, time_s);
  const std::string reason = moved ? "estimate_moved: " + *moved : job.reason;
  loop.replans.push_back(
      {time_s, moved ? "estimate_moved" : job.reason, "switched", reason, static_cast<int>(e.current.number) + 1});
  // Hidden features: the new plan is followed by the kinematics, which need
  // a metric plan (the belief's; a two-view plan without scale is not).
  const bool bridging =
      job.reason == "feature_lost" && !loop.belief.is_null() && answer.plan && answer.plan->value("metric", false);
  Adopt(e, std::move(answer), "replan", reason, now, job.switch_at, bridging);
}

void ExecutionManager::KeepOrStop(Execution& e, const PlanningJob& job, const std::string& why, double time_s) {
  LoopState& loop = *e.loop;
  // The current plan still holds for what the robot sees when its tracking
  // error is within the plan's bound or the measured image keeps the margin;
  // with a feature hidden, when the features seen keep it (the robot stops
  // itself below its minimum of features).
  const double margin_px = ImageMarginOf(loop.request_json);
  const bool holds =
      e.latest && (job.reason == "feature_lost"
                       ? SeenFeaturesKeepImageMargin(e.current.plan, *e.latest, margin_px, kRobotMinFeatures)
                       : StatusOf(e.current.plan, *e.latest).max_error_px <= TrackingErrorBoundPx(e.current.summary) ||
                             KeepsImageMargin(e.current.plan, *e.latest, margin_px));
  if (holds || job.reason == "estimate_check") {
    loop.replans.push_back(
        {time_s,
         job.reason,
         "kept",
         "the replan is not certified (" + why + "); the current plan still holds for what the robot sees",
         {}});
    return;
  }
  loop.replans.push_back({time_s, job.reason, "stopped", "the replan is not certified (" + why + ")", {}});
  End(e, ExecutionState::kFailed,
      "the robot left what its plan certifies (" + job.reason + ") and no replan certifies: " + why, true);
}

void ExecutionManager::Adopt(Execution& e, RevisionAnswer answer, const std::string& kind, const std::string& reason,
                             Clock::time_point now, Clock::time_point switch_at, bool bridging) {
  LoopState& loop = *e.loop;
  std::optional<TrackedPlan> tracked = TrackedPlanOfRevision(answer);
  if (!tracked)
    return End(e, ExecutionState::kFailed, "the planner's revision cannot be tracked (" + answer.plan_id + ")", true);
  if (bridging) tracked->mode = TrackingMode::kPose;
  const std::uint32_t number = e.current.number + 1;
  const bool probe = IsProbe(answer);
  TrackedRevision revision{number,
                           answer.plan_id,
                           answer.plan,
                           *tracked,
                           answer.summary,
                           probe,
                           probe ? kProbeLambda1PerS : e.settings.lambda1_per_s};
  revision.bridging = bridging;
  // The features to see again before the bridge ends: the image plan's.
  if (bridging && !e.current.bridging) loop.bridged_features = e.current.plan.scene.correspondence_index;
  const dds::TrackingPlanMessage message{e.id,         e.settings.robot_id, revision.plan_id,
                                         dds::NowNs(), revision.plan,       number};
  if (dds::DdsStatus status = endpoints_->plans.Write(message); !status.ok())
    return End(e, ExecutionState::kAborted, "DDS: " + status.error().message, true);
  e.published_revisions.push_back(number);
  const json belief = answer.summary.value("revision", json::object()).value("belief", json(nullptr));
  if (!belief.is_null()) loop.belief = belief;
  loop.revisions.push_back(RecordOf(static_cast<int>(number), kind, reason, answer, Seconds(now - e.created)));
  loop.revisions.back().tracking = revision.by_kinematics() ? "kinematics" : "image";
  const Clock::time_point delivered = now + std::chrono::microseconds(static_cast<long long>(kPlanDeliveryS * 1e6));
  loop.pending = PendingSwitch{std::move(revision), std::max(switch_at, delivered)};
}

void ExecutionManager::SwitchIfDue(Execution& e, Clock::time_point now) {
  LoopState& loop = *e.loop;
  if (!loop.pending || now < loop.pending->switch_at) return;
  e.current = std::move(loop.pending->revision);
  loop.pending.reset();
  e.revision_since = now;
  loop.last_replan = now;
  loop.unseen_periods = 0;
  loop.seen_periods = 0;
  loop.phase = e.current.probe ? ExecutionPhase::kProbing : ExecutionPhase::kTracking;
  loop.revisions.back().switched_at_s = Seconds(now - e.created);
}

}  // namespace vsplan::service
