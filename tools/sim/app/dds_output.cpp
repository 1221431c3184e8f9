#include "dds_output.hpp"

#include "flydar/dds/topics.hpp"

namespace flydar::sim::app {

DdsOutput::DdsOutput(dds::Node& node, const AppConfig& c)
    : node_(node),
      imu_(c.output.dds_truth_only ? nullptr
                                   : std::make_unique<dds::Writer<msg::ImuSample>>(node.participant(), topics::kImu)),
      laser_(c.output.dds_truth_only ? nullptr
                                     : std::make_unique<dds::Writer<msg::RangeBatch>>(node.participant(), topics::kLaser)),
      truth_rate_(node.participant(), topics::kTruthRate),
      truth_pose_(node.participant(), topics::kTruthPose),
      truth_laser_(node.participant(), topics::kTruthLaser),
      batcher_(static_cast<std::size_t>(c.output.laser_batch),
               1.0 / (c.sim.laser.rate_hz * (1.0 + c.sim.laser.clock_drift_ppm * 1e-6)),
               static_cast<float>(c.sim.laser.range_min_m), static_cast<float>(c.sim.laser.range_max_m)) {}

void DdsOutput::on_truth(const TruthState& s) {
  truth_rate_.write(to_truth_rate(s));
  truth_pose_.write(to_truth_pose(s));
}

void DdsOutput::on_imu(const ImuMeasurement& m) {
  if (!imu_) return;
  node_.health().in();
  if (imu_->write(to_imu_sample(m))) {
    node_.health().out();
  } else {
    node_.health().drop("imu write refused");
  }
}

void DdsOutput::publish_batch() {
  if (!laser_) {
    // truth only
  } else if (laser_->write(batcher_.batch())) {
    node_.health().out();
  } else {
    node_.health().drop("laser write refused");
  }
  truth_laser_.write(batcher_.truth());
}

void DdsOutput::on_laser(const LaserSample& l) {
  if (batcher_.add(l)) publish_batch();
}

void DdsOutput::finish(std::int64_t) {
  if (batcher_.flush()) publish_batch();
}

std::string DdsOutput::summary() const {
  return "dds: " + std::to_string(imu_ ? imu_->written() : 0) + " ImuSample, " +
         std::to_string(laser_ ? laser_->written() : 0) + " RangeBatch, " +
         std::to_string(truth_rate_.written()) + " truth states";
}

}  // namespace flydar::sim::app
