#pragma once
// What the simulation emits, in time order: IMU measurements as PX4 would report them, laser
// samples as the laser measures them (with their truth), and ground truth of the flight.
// Times are int64 ns on the simulation's host clock (SimConfig::start_ns is t = 0).
#include <Eigen/Core>

#include <cstdint>

namespace flydar::sim {

// HIGHRES_IMU.fields_updated bits (MAVLink common.xml HIGHRES_IMU_UPDATED_FLAGS).
constexpr std::uint16_t kUpdatedAccel = 0x0007;        // bits 0-2
constexpr std::uint16_t kUpdatedGyro = 0x0038;         // bits 3-5
constexpr std::uint16_t kUpdatedMag = 0x01C0;          // bits 6-8: a new magnetometer sample
constexpr std::uint16_t kUpdatedAbsPressure = 0x0200;  // bit 9
constexpr std::uint16_t kUpdatedPressureAlt = 0x0800;  // bit 11
constexpr std::uint16_t kUpdatedTemperature = 0x1000;  // bit 12

// One IMU sample as PX4 streams it (HIGHRES_IMU), body FRD.
struct ImuMeasurement {
  std::int64_t t_ns = 0;             // instant PX4 stamps: end of the gyro/accel averaging window
  std::uint64_t time_usec = 0;       // autopilot clock (time since boot, us), with its drift
  std::uint32_t seq = 0;             // 0, 1, 2, ... per measurement
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();   // averaged over the IMU period, range-limited per raw sample
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();   // specific force (reads -g on z when level at rest)
  Eigen::Vector3d mag_gauss = Eigen::Vector3d::Zero();    // the newest magnetometer sample available (latest-value delivery)
  float abs_pressure_hpa = 0.0f;
  float pressure_alt_m = 0.0f;
  float temperature_c = 0.0f;
  std::uint16_t fields_updated = 0;  // kUpdated* bits; kUpdatedMag only when the magnetometer value is new
  std::uint8_t gyro_clipping = 0;    // bit per axis (1 x, 2 y, 4 z): a raw sample reached full scale
  double gyro_range_rad_s = 0.0;     // full-scale range
  // Truth (not in the device stream):
  std::int64_t mag_sample_ns = 0;    // instant the delivered magnetometer value was measured (0 = none yet)
  std::uint32_t mag_samples_lost = 0;  // magnetometer samples overwritten since the previous message
};

// One laser sample with its truth.
struct LaserSample {
  std::uint64_t index = 0;           // sample index since the laser started (0, 1, 2, ...)
  std::int64_t t_ns = 0;             // measurement instant
  float range_m = 0.0f;              // measured range from the laser origin; 0 = no return
  std::uint8_t quality = 0;          // 0 = no return, 1..255 signal quality
  // Truth:
  float true_range_m = 0.0f;         // noise-free range along the beam; 0 if no surface within range_max_m
  double beam_angle_rad = 0.0;       // beam direction in the magnetic ENU scan frame, CCW from magnetic east
  double beam_heading_rad = 0.0;     // the same direction as a compass heading from magnetic north, [0, 2 pi)
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // beam origin in the world frame (ENU), m
  bool hit_floor_or_ceiling = false; // the tilted beam ended on the floor or ceiling rather than a wall
};

// Ground truth of the airframe.
struct TruthState {
  std::int64_t t_ns = 0;
  double rate_rad_s = 0.0;           // spin rate = d(heading)/dt, rad/s (positive clockwise from above, FRD z)
  double rate_hz = 0.0;
  double heading_rad = 0.0;          // spin angle: compass heading of body +x from magnetic north, [0, 2 pi)
                                     // (exact for a level body; within tilt^2 / 2 otherwise)
  double rate_command_hz = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();   // spin-axis point at hub height, world ENU
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero(); // world ENU
  double roll_rad = 0.0;             // ZYX Euler angles of body FRD relative to geographic NED (PX4 convention)
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;              // heading of body +x as an ENU angle: CCW from world +x (east)
  double throttle = 0.0;             // 0..1 (drives the magnetometer interference)
  bool airborne = false;
};

// Receives the simulation's output. Events are delivered in time order; at equal times truth
// comes first, then the IMU, then the laser.
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void on_truth(const TruthState&) {}
  virtual void on_imu(const ImuMeasurement&) {}
  virtual void on_laser(const LaserSample&) {}
};

}  // namespace flydar::sim
