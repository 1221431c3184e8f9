#pragma once
// DDS output (node side): ImuSample on flydar/imu, RangeBatch on flydar/laser, and truth on
// flydar/truth/rate, flydar/truth/pose, flydar/truth/laser, for tests that skip the gateways; truth
// only when the device streams go through the gateways (they publish flydar/imu and flydar/laser).
#include <memory>

#include "app_config.hpp"
#include "convert.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/writer.hpp"
#include "output.hpp"

namespace flydar::sim::app {

class DdsOutput : public Output {
 public:
  DdsOutput(dds::Node& node, const AppConfig& config);
  void on_truth(const TruthState& s) override;
  void on_imu(const ImuMeasurement& m) override;
  void on_laser(const LaserSample& l) override;
  void finish(std::int64_t now_ns) override;
  std::string summary() const override;

 private:
  void publish_batch();
  dds::Node& node_;
  std::unique_ptr<dds::Writer<msg::ImuSample>> imu_;    // null when truth only
  std::unique_ptr<dds::Writer<msg::RangeBatch>> laser_;
  dds::Writer<msg::TruthRate> truth_rate_;
  dds::Writer<msg::TruthPose> truth_pose_;
  dds::Writer<msg::TruthLaser> truth_laser_;
  LaserBatcher batcher_;
};

}  // namespace flydar::sim::app
