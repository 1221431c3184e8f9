#pragma once
// Maps each contract type to its fastddsgen-generated PubSubType.
#include "Common.h"
#include "CommonPubSubTypes.h"
#include "Health.h"
#include "HealthPubSubTypes.h"
#include "Imu.h"
#include "ImuPubSubTypes.h"
#include "ImuBatch.h"
#include "ImuBatchPubSubTypes.h"
#include "Laser.h"
#include "LaserPubSubTypes.h"
#include "Rate.h"
#include "RatePubSubTypes.h"
#include "Scan.h"
#include "ScanPubSubTypes.h"
#include "Slam.h"
#include "SlamPubSubTypes.h"
#include "Truth.h"
#include "TruthPubSubTypes.h"

namespace flydar::dds {

template <typename T>
struct PubSubTypeOf;  // specialised below; a missing one is a compile error naming T

#define FLYDAR_DDS_TYPE(T)                   \
  template <>                                \
  struct PubSubTypeOf<::flydar::msg::T> {    \
    using type = ::flydar::msg::T##PubSubType; \
  };
FLYDAR_DDS_TYPE(ImuSample)
FLYDAR_DDS_TYPE(ImuBatch)
FLYDAR_DDS_TYPE(RateEstimate)
FLYDAR_DDS_TYPE(RangeBatch)
FLYDAR_DDS_TYPE(PlanarScan)
FLYDAR_DDS_TYPE(Pose2DStamped)
FLYDAR_DDS_TYPE(OccupancyGrid)
FLYDAR_DDS_TYPE(Health)
FLYDAR_DDS_TYPE(TruthRate)
FLYDAR_DDS_TYPE(TruthPose)
FLYDAR_DDS_TYPE(TruthLaser)
#undef FLYDAR_DDS_TYPE

}  // namespace flydar::dds
