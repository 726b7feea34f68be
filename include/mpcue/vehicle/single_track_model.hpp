#pragma once
// Nonlinear single-track (bicycle) model on a flat road: body velocities v_x, v_y, yaw rate r,
// world pose, and two load-transfer states. Each axle's lateral force is the sum of its two
// wheels (loads Fz/2 -+ dFz) so that lateral load transfer costs grip through the tyres' load
// sensitivity. Rear-wheel drive, brakes on both axles.

#include "mpcue/types.hpp"
#include "mpcue/vehicle/gt_car_parameters.hpp"
#include "mpcue/vehicle/magic_formula_tyre.hpp"

namespace mpcue {

struct ControlInputs {
  double road_wheel_angle = 0.0;  ///< rad, front wheels, left positive
  double throttle = 0.0;          ///< 0..1, rear drive force
  double brake = 0.0;             ///< 0..1, brake pedal
};

/// The state, and (as the result of derivative()) its time derivative.
struct VehicleState {
  double x = 0.0;         ///< m, world
  double y = 0.0;         ///< m, world
  double yaw = 0.0;       ///< rad, world
  double vx = 0.0;        ///< m/s, body
  double vy = 0.0;        ///< m/s, body
  double yaw_rate = 0.0;  ///< rad/s
  double ax_load = 0.0;   ///< m/s^2, longitudinal acceleration as felt by the suspension (lagged)
  double ay_load = 0.0;   ///< m/s^2, lateral acceleration as felt by the suspension (lagged)

  VehicleState& operator+=(const VehicleState& o);
  VehicleState operator*(double k) const;
  VehicleState operator+(const VehicleState& o) const;
};

/// Everything the model computes at one state: the derivative and what explains it.
struct ModelEvaluation {
  VehicleState derivative;
  double ax = 0.0;                        ///< m/s^2, body-axis acceleration of the CG: v_x' - v_y r
  double ay = 0.0;                        ///< m/s^2, v_y' + v_x r (paper eq. 12)
  double front_slip_angle = 0.0;          ///< rad
  double rear_slip_angle = 0.0;           ///< rad
  double front_lateral_force = 0.0;       ///< N, both wheels, wheel axes
  double rear_lateral_force = 0.0;        ///< N
  double front_longitudinal_force = 0.0;  ///< N, wheel axes
  double rear_longitudinal_force = 0.0;   ///< N
  double wheel_load[4] = {0, 0, 0, 0};    ///< N: front-left, front-right, rear-left, rear-right
};

class SingleTrackModel {
 public:
  explicit SingleTrackModel(const GtCarParameters& p = gt_car());

  [[nodiscard]] ModelEvaluation evaluate(const VehicleState& s, const ControlInputs& u) const;
  /// One classical Runge-Kutta step of length h (inputs held over the step).
  [[nodiscard]] VehicleState step(const VehicleState& s, const ControlInputs& u, double h) const;
  /// One Runge-Kutta step with the inputs moving linearly from `u_start` to `u_end` over the
  /// step (first-order hold): the state derivative then has no jumps at step boundaries.
  [[nodiscard]] VehicleState step(const VehicleState& s, const ControlInputs& u_start,
                                  const ControlInputs& u_end, double h) const;

  /// Axle cornering stiffnesses at the static loads (both wheels), N/rad.
  [[nodiscard]] double front_cornering_stiffness() const;
  [[nodiscard]] double rear_cornering_stiffness() const;
  /// Linear understeer gradient K = m/L (b/C_f - a/C_r), rad/(m/s^2): delta = L/R + K a_y.
  [[nodiscard]] double understeer_gradient() const;
  /// Rear drive force available at speed v, N (torque- then power-limited).
  [[nodiscard]] double available_drive_force(double v) const;
  /// Aerodynamic drag plus rolling resistance at speed v, N (positive opposes forward motion).
  [[nodiscard]] double resistance_force(double v) const;

  [[nodiscard]] const GtCarParameters& parameters() const { return p_; }

 private:
  GtCarParameters p_;
  MagicFormulaTyre front_;
  MagicFormulaTyre rear_;
};

}  // namespace mpcue
