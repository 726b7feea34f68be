#include "mpcue/perception/vestibular.hpp"
#include "mpcue/signals/units.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mpcue {
namespace {

constexpr double kDegToRad = deg_to_rad(1.0);

void check_axis(int axis, const char* what) {
  if (axis < 0 || axis > 2)
    throw std::invalid_argument(std::string(what) + ": axis must be 0, 1 or 2, got " +
                                std::to_string(axis));
}

bool positive(double v) { return v > 0.0 && std::isfinite(v); }

// (tau s + 1) as a polynomial in descending powers of s.
TransferFunction first_order_lag_den(double tau) { return {{1.0}, {tau, 1.0}}; }

}  // namespace

PerceptionThresholds PerceptionThresholds::benson() {
  PerceptionThresholds t;
  // Benson, Spencer, Stott 1986: direction detection, 3 s cosine-bell, p = 0.67 (docs/literature.md
  // §3b).
  t.specific_force = {0.063, 0.057, 0.154};
  // Benson, Hutt, Brown 1989: direction detection, 3.3 s, p = 0.75 (docs/literature.md §3b).
  t.angular_velocity = Eigen::Vector3d(2.04, 2.07, 1.5) * kDegToRad;
  // Groen & Bles 2004: tilt-rate threshold for tilt coordination (docs/literature.md §3b).
  t.tilt_rate = 3.0 * kDegToRad;
  return t;
}

VestibularParameters VestibularParameters::telban_cardullo() {
  VestibularParameters p;
  p.name = "telban-cardullo";
  // MATMPC examples/DiM.m, [C] in docs/literature.md §3a item 1; matches Telban & Cardullo 2005
  // [U].
  p.canals.fill({.tau_l = 5.73, .tau_a = 80.0, .tau_s = 0.0});
  p.otoliths.fill({.gain = 0.4, .tau_a = 10.0, .tau_l = 5.0, .tau_s = 0.016});
  return p;
}

VestibularParameters VestibularParameters::reid_nahon() {
  VestibularParameters p;
  p.name = "reid-nahon";
  // Reid & Nahon 1985 (UTIAS 296/307), [U] in docs/literature.md §3a item 3.
  p.canals = {SemicircularCanalParameters{.tau_l = 6.1, .tau_a = 30.0, .tau_s = 0.1},
              SemicircularCanalParameters{.tau_l = 5.3, .tau_a = 30.0, .tau_s = 0.1},
              SemicircularCanalParameters{.tau_l = 10.2, .tau_a = 30.0, .tau_s = 0.1}};
  p.otoliths.fill({.gain = 0.4, .tau_a = 13.2, .tau_l = 5.33, .tau_s = 0.66});
  return p;
}

VestibularParameters VestibularParameters::for_set(VestibularModelSet set) {
  switch (set) {
    case VestibularModelSet::kTelbanCardullo:
      return telban_cardullo();
    case VestibularModelSet::kReidNahon:
      return reid_nahon();
  }
  throw std::invalid_argument("unknown vestibular model set");
}

VestibularParameters VestibularParameters::from_name(std::string_view name) {
  if (name == "telban-cardullo") return telban_cardullo();
  if (name == "reid-nahon") return reid_nahon();
  throw std::invalid_argument("unknown vestibular model set '" + std::string(name) +
                              "' (valid: telban-cardullo, reid-nahon)");
}

void VestibularParameters::validate() const {
  const std::string where = "vestibular parameters '" + name + "': ";
  for (int i = 0; i < 3; ++i) {
    const SemicircularCanalParameters& c = canals[static_cast<std::size_t>(i)];
    if (!positive(c.tau_l) || !positive(c.tau_a) || !(c.tau_s >= 0.0) || !std::isfinite(c.tau_s))
      throw std::invalid_argument(where + "canal " + std::to_string(i) +
                                  ": tau_l and tau_a must be positive, tau_s >= 0");
    const OtolithParameters& o = otoliths[static_cast<std::size_t>(i)];
    if (!positive(o.gain) || !positive(o.tau_a) || !positive(o.tau_l) || !positive(o.tau_s))
      throw std::invalid_argument(where + "otolith " + std::to_string(i) +
                                  ": gain and time constants must be positive");
    if (!positive(thresholds.specific_force(i)) || !positive(thresholds.angular_velocity(i)))
      throw std::invalid_argument(where + "thresholds must be positive");
  }
  if (!positive(thresholds.tilt_rate))
    throw std::invalid_argument(where + "tilt rate must be positive");
}

TransferFunction semicircular_canal(const VestibularParameters& p, int rotational_axis) {
  check_axis(rotational_axis, "semicircular_canal");
  p.validate();
  const SemicircularCanalParameters& c = p.canals[static_cast<std::size_t>(rotational_axis)];
  // tau_l tau_a s^2 / ((tau_l s + 1)(tau_a s + 1) [(tau_s s + 1)]).
  TransferFunction h = TransferFunction{{c.tau_l * c.tau_a, 0.0, 0.0}, {1.0}} *
                       first_order_lag_den(c.tau_l) * first_order_lag_den(c.tau_a);
  if (c.tau_s > 0.0) h = h * first_order_lag_den(c.tau_s);
  return h;
}

TransferFunction otolith(const VestibularParameters& p, int translational_axis) {
  check_axis(translational_axis, "otolith");
  p.validate();
  const OtolithParameters& o = p.otoliths[static_cast<std::size_t>(translational_axis)];
  // K (tau_a s + 1) / ((tau_l s + 1)(tau_s s + 1)).
  return TransferFunction{{o.gain * o.tau_a, o.gain}, {1.0}} * first_order_lag_den(o.tau_l) *
         first_order_lag_den(o.tau_s);
}

ContinuousStateSpace semicircular_canal_state_space(const VestibularParameters& p,
                                                    int rotational_axis) {
  return ContinuousStateSpace::from_transfer_function(semicircular_canal(p, rotational_axis));
}

ContinuousStateSpace otolith_state_space(const VestibularParameters& p, int translational_axis) {
  return ContinuousStateSpace::from_transfer_function(otolith(p, translational_axis));
}

VestibularSystem::VestibularSystem(const VestibularParameters& parameters, double sample_time)
    : parameters_(parameters), sample_time_(sample_time) {
  parameters_.validate();
  if (!positive(sample_time))
    throw std::invalid_argument("VestibularSystem: sample time must be positive and finite");
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    otoliths_[k] = DiscreteLti(otolith_state_space(parameters_, i), sample_time);
    canals_[k] = DiscreteLti(semicircular_canal_state_space(parameters_, i), sample_time);
  }
}

PerceivedMotion VestibularSystem::step(const Eigen::Vector3d& specific_force,
                                       const Eigen::Vector3d& angular_velocity) {
  PerceivedMotion out;
  if (sample_time_ == 0.0) return out;  // default-constructed: nothing to run, report no motion
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.specific_force(i) = otoliths_[k].step(specific_force(i));
    out.angular_velocity(i) = canals_[k].step(angular_velocity(i));
  }
  return out;
}

void VestibularSystem::reset() {
  for (DiscreteLti& o : otoliths_) o.reset();
  for (DiscreteLti& c : canals_) c.reset();
}

void VestibularSystem::reset_to_steady_state(const Eigen::Vector3d& specific_force,
                                             const Eigen::Vector3d& angular_velocity) {
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    otoliths_[k].reset_to_steady_state(specific_force(i));
    canals_[k].reset_to_steady_state(angular_velocity(i));
  }
}

}  // namespace mpcue
