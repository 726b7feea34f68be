#include "mpcue/telemetry/torcs.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace mpcue {

TorcsRecord TorcsRecord::from_columns(const std::array<double, 19>& v) noexcept {
  TorcsRecord r;
  r.t = v[0];
  r.position = {v[1], v[2], v[3]};
  r.attitude = {v[4], v[5], v[6]};
  r.velocity = {v[7], v[8], v[9]};
  r.euler_rates = {v[10], v[11], v[12]};
  r.acceleration = {v[13], v[14], v[15]};
  r.euler_accelerations = {v[16], v[17], v[18]};
  return r;
}

VehicleSample to_vehicle_sample(const TorcsRecord& record) noexcept {
  const double roll = record.attitude.x();
  const double pitch = record.attitude.y();
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double sp = std::sin(pitch), cp = std::cos(pitch);

  // Body -> heading frame: the attitude without its yaw, R = Rz(yaw) * tilt.
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();

  // Euler rates -> body angular velocity for Z-Y-X angles: omega = E * (roll', pitch', yaw').
  Eigen::Matrix3d e;
  e << 1.0, 0.0, -sp,    //
      0.0, cr, sr * cp,  //
      0.0, -sr, cr * cp;
  const Eigen::Vector3d& rates = record.euler_rates;
  const double roll_rate = rates.x(), pitch_rate = rates.y();
  // dE/dt, for the angular acceleration omega' = E * rates' + E' * rates.
  Eigen::Matrix3d e_dot;
  e_dot << 0.0, 0.0, -cp * pitch_rate,                                   //
      0.0, -sr * roll_rate, cr * cp * roll_rate - sr * sp * pitch_rate,  //
      0.0, -cr * roll_rate, -sr * cp * roll_rate - cr * sp * pitch_rate;

  VehicleSample s;
  s.t = record.t;
  // f = a - g with g = (0, 0, -kGravity) in the heading frame (its z is world vertical).
  s.specific_force = tilt.transpose() * (record.acceleration + Eigen::Vector3d(0, 0, kGravity));
  s.velocity = tilt.transpose() * record.velocity;
  s.angular_velocity = e * rates;
  s.angular_acceleration = e * record.euler_accelerations + e_dot * rates;
  s.attitude = record.attitude;
  s.has_angular_acceleration = true;
  s.has_attitude = true;
  s.paused = false;
  return s;
}

}  // namespace mpcue
