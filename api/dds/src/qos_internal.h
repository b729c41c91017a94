#pragma once
// A QosProfile as Cyclone's dds_qos_t (owned; dds_delete_qos on destruction).

#include <dds/dds.h>

#include <memory>

#include "vsplan/dds/qos.h"

namespace vsplan::dds::internal {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosHandle = std::unique_ptr<dds_qos_t, QosDeleter>;

QosHandle MakeQos(const QosProfile& profile);

}  // namespace vsplan::dds::internal
