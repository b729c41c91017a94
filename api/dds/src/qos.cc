#include <cmath>

#include "qos_internal.h"
#include "vsplan/core/base/result.h"

namespace vsplan::dds {

namespace {

// How long a reliable write may block when the reader's history is full.
constexpr dds_duration_t kMaxBlockingTime = DDS_MSECS(100);

dds_duration_t Seconds(double seconds) { return static_cast<dds_duration_t>(std::llround(seconds * 1e9)); }

}  // namespace

QosProfile TrackingPlanQos() { return {true, true, 1, std::nullopt, kLivelinessLeaseS}; }

QosProfile ExecutionControlQos() { return {true, true, 1, std::nullopt, kLivelinessLeaseS}; }

QosProfile TrackingReferenceWriterQos(double rate_hz) {
  VSPLAN_CHECK(rate_hz > 0.0);
  return {false, false, 1, 1.0 / rate_hz, kLivelinessLeaseS};
}

QosProfile TrackingReferenceReaderQos(double watchdog_s) {
  VSPLAN_CHECK(watchdog_s > 0.0);
  return {false, false, 1, watchdog_s, kLivelinessLeaseS};
}

QosProfile RobotFeedbackWriterQos() { return {true, false, 1, std::nullopt, kLivelinessLeaseS}; }

QosProfile RobotFeedbackReaderQos() { return {true, false, 8, std::nullopt, kLivelinessLeaseS}; }

QosProfile Ros2TwistQos() { return {true, false, 1, std::nullopt, std::nullopt}; }

namespace internal {

QosHandle MakeQos(const QosProfile& profile) {
  QosHandle qos(dds_create_qos());
  dds_qset_reliability(qos.get(), profile.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       kMaxBlockingTime);
  dds_qset_durability(qos.get(), profile.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.history_depth);
  if (profile.deadline_s) dds_qset_deadline(qos.get(), Seconds(*profile.deadline_s));
  if (profile.liveliness_lease_s)
    dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, Seconds(*profile.liveliness_lease_s));
  return qos;
}

}  // namespace internal
}  // namespace vsplan::dds
