#include "app_config.hpp"

namespace flydar::sim::app {

int scan_mode_id(const std::string& name) {
  for (std::size_t i = 0; i < rplidar::kScanModes.size(); ++i) {
    std::string lower = rplidar::kScanModes[i].name;
    for (auto& ch : lower) ch = static_cast<char>(std::tolower(ch));
    if (lower == name) return static_cast<int>(i);
  }
  return -1;
}

AppConfig load_app_config(const std::string& path, const std::string& scenario_override) {
  AppConfig a;
  ConfigMap yaml = path.empty() ? ConfigMap() : ConfigMap::load_file(path);
  a.sim = scenario_preset(yaml, scenario_override);
  load_sim_config(yaml, a.sim);
  if (!scenario_override.empty()) parse_scenario(scenario_override, a.sim.scenario);
  ConfigMap mav = yaml.section("mavlink");
  mavlink::load_mavlink_config(mav, a.mavlink);
  ConfigMap dev = yaml.section("rplidar");
  rplidar::load_device_config(dev, a.rplidar);
  ConfigMap out = yaml.section("output");
  OutputConfig& o = a.output;
  out.get("mavlink", o.mavlink);
  out.get("mavlink_link", o.mavlink_link);
  out.get("mavlink_baud", o.mavlink_baud, 1200u, 20'000'000u);
  out.get("laser", o.laser);
  out.get("laser_link", o.laser_link);
  out.get("laser_mode", o.laser_mode);
  if (scan_mode_id(o.laser_mode) < 0) out.fail("laser_mode", "must be one of {standard, express, boost, sensitivity}");
  out.get("laser_unplug_at_s", o.laser_unplug_at_s);
  out.get("laser_unplug_for_s", o.laser_unplug_for_s, 0.0, 3600.0);
  out.get("imu_csv", o.imu_csv);
  out.get("truth_dir", o.truth_dir);
  out.get("picture", o.picture);
  out.get("dds", o.dds);
  out.get("dds_truth_only", o.dds_truth_only);
  out.get("laser_batch", o.laser_batch, 1, 100000);
  out.get("fast", o.fast);
  out.get("start", o.start);
  out.get("quiet", o.quiet);
  yaml.finish();
  a.rplidar.angle_field = a.sim.laser.angle_field;
  return a;
}

}  // namespace flydar::sim::app
