#include "mpcue/server/motion_server.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "mpcue/run/offline_run.hpp"

namespace mpcue {

MotionServer::MotionServer(const RunConfiguration& config, const std::string& algorithm,
                           const PlatformDescription& platform, const ServerSettings& settings)
    : adapter_(make_telemetry_adapter(settings.format)),
      settings_(settings),
      chain_(config.input_limits, config.preprocessing,
             make_algorithm(algorithm, config, platform.limits,
                            platform.hexapod ? &*platform.hexapod : nullptr),
             platform.limits, config.sample_time),
      platform_(platform.limits, platform.hexapod, config.sample_time),
      pause_(settings.pause_after, config.sample_time) {
  if (!(std::isfinite(settings.input_timeout) && settings.input_timeout > 0.0))
    throw std::invalid_argument("serve: input timeout must be finite and > 0 s");
  if (!(std::isfinite(settings.park_after) && settings.park_after >= settings.input_timeout))
    throw std::invalid_argument("serve: park_after must be finite and >= the input timeout");
  // A pause is honoured no later than a loss of input would park.
  if (!(std::isfinite(settings.pause_after) && settings.pause_after >= 0.0 &&
        settings.pause_after <= settings.park_after))
    throw std::invalid_argument(
        fmt::format("serve: --pause-after must be in [0, {:g}] s (the park-after time), got {:g}",
                    settings.park_after, settings.pause_after));
  last_command_ = platform_.command();
}

void MotionServer::receive(std::span<const std::uint8_t> datagram) noexcept {
  TelemetrySample sample;
  const DecodeStatus status = adapter_->decode(datagram, sample);
  counters_.decode.record(status);
  if (status != DecodeStatus::kOk) return;
  if (sample.has_sequence) {
    // The newest wins: a duplicate or a late packet of an older sequence number is dropped,
    // unless the sender restarted.
    const SequenceFilter::Verdict verdict = sequence_filter_.admit(sample.sequence);
    if (verdict == SequenceFilter::Verdict::kStale) {
      ++counters_.stale_sequence;
      return;
    }
    if (verdict == SequenceFilter::Verdict::kResync) ++counters_.sequence_resyncs;
  }
  // Every accepted sample goes into the anti-alias filter; the tick takes its output (time and
  // flags are the newest sample's).
  intake_.add(sample.vehicle);
}

MotionState MotionServer::state() const noexcept {
  if (platform_.has_hexapod()) return platform_.state();
  if (stopped_) return MotionState::kStopped;
  return parked_by_operator_ ? MotionState::kParked : MotionState::kCueing;
}

const native::OutputPacket& MotionServer::tick(double t, bool deadline_missed) noexcept {
  const double T = chain_.sample_time();
  ++counters_.ticks;
  if (deadline_missed) ++counters_.deadline_misses;
  if (intake_.take(last_sample_)) {
    has_sample_ = true;
    input_age_ = 0.0;
  } else {
    ++counters_.ticks_without_input;
    input_age_ += T;
  }
  const bool fresh = has_sample_ && input_age_ <= settings_.input_timeout;
  if (!fresh && !stale_) {  // fresh -> stale (not at start-up)
    ++counters_.watchdog_trips;
    sequence_filter_.expect_restart();  // a sender that went quiet may come back from 0
  }
  stale_ = !fresh;
  const bool paused = pause_.update(fresh && last_sample_.paused);

  // What the chain sees: the newest sample, or, paused (for pause_after), stale or held by the
  // operator, that sample marked paused, which washes the cueing out to neutral. A flicker of
  // the flag is cued as the motion its packets carry.
  VehicleSample input = last_sample_;
  input.paused = paused || !fresh || parked_by_operator_ || stopped_;

  std::uint16_t status = 0;
  if (!fresh) status |= native::kInputStale;
  if (paused) status |= native::kInputPaused;
  if (deadline_missed) status |= native::kDeadlineMissed;

  // A Cartesian platform has no park pose: neutral is its rest, and an emergency stop washes
  // out to it and holds (the final limiter bounds every step). A hexapod starts and parks
  // through its supervisor.
  if (platform_.has_hexapod()) {
    const bool want_cueing = fresh && !paused && !parked_by_operator_ && !stopped_;
    if (platform_.state() == MotionState::kParked && want_cueing) platform_.request_start();
    const bool starting_or_cueing =
        platform_.state() == MotionState::kCueing || platform_.state() == MotionState::kStarting;
    if (starting_or_cueing && (paused || parked_by_operator_ || input_age_ > settings_.park_after))
      platform_.request_park();
  }
  // The chain runs only while the platform takes its command (a hexapod: from neutral at rest,
  // where the start ramp ends).
  const ChainTick* cued = nullptr;
  if (platform_.accepts_command()) {
    cued = &chain_.tick(input);
  } else {
    // Parked (a pause, the operator): the platform's state starts again from neutral, the lap
    // memory stays (the track has not changed).
    chain_.reset_keeping_lap_memory();
  }
  const ActuatorCommand& command =
      cued ? platform_.tick(&cued->command, cued->limited) : platform_.tick(nullptr);
  cued_ = cued;
  out_ = native::make_output(++sequence_, t, command, state(), status);
  remember(command, status);
  return out_;
}

void MotionServer::remember(const ActuatorCommand& command, std::uint16_t status) noexcept {
  last_command_ = command;
  last_state_ = state();
  last_status_ = static_cast<std::uint16_t>(status & ~native::kDeadlineMissed);
}

namespace {

// Position and velocity after tau at constant acceleration, stopping at rest rather than
// reversing when the acceleration brakes the motion (an axis or leg braking to a halt).
AxisState carry_forward(double p, double v, double a, double tau) noexcept {
  if (v * a < 0.0) tau = std::min(tau, -v / a);
  AxisState s;
  s.position = p + v * tau + 0.5 * a * tau * tau;
  s.velocity = v + a * tau;
  s.acceleration = a;
  return s;
}

}  // namespace

const native::OutputPacket& MotionServer::extrapolate(double t, double tau) noexcept {
  tau = std::isfinite(tau) ? std::clamp(tau, 0.0, chain_.sample_time()) : 0.0;
  ActuatorCommand c = last_command_;
  const bool in_box = !platform_.has_hexapod() || last_state_ == MotionState::kCueing;
  for (std::size_t i = 0; i < c.pose.axes.size(); ++i) {
    AxisState& s = c.pose.axes[i];
    s = carry_forward(s.position, s.velocity, s.acceleration, tau);
    if (in_box) {
      const AxisLimits& l = chain_.platform().axes[i];
      s.position = std::clamp(s.position, l.min_position, l.max_position);
      s.velocity = std::clamp(s.velocity, -l.max_velocity, l.max_velocity);
    }
  }
  if (const ActuatorEnvelope* envelope = platform_.envelope()) {
    for (std::size_t i = 0; i < c.legs.size(); ++i) {
      LegState& leg = c.legs[i];
      const AxisState n = carry_forward(leg.length, leg.velocity, leg.acceleration, tau);
      const ActuatorLimits& l = envelope->leg(static_cast<int>(i)).limits();
      leg.length = std::clamp(n.position, l.min_length, l.max_length);
      leg.velocity = std::clamp(n.velocity, -l.max_velocity, l.max_velocity);
    }
    // A hexapod's pose is the one its legs take (forward kinematics of the carried-forward legs),
    // not a separate extrapolation of the last pose; kept when it cannot be found.
    bool found = false;
    const PlatformCommand legs_pose =
        envelope->kinematics().command(c.legs, pose_of(c.pose), &found);
    if (found) c.pose = legs_pose;
  }
  out_ = native::make_output(++sequence_, t, c, last_state_,
                             static_cast<std::uint16_t>(last_status_ | native::kExtrapolated));
  return out_;
}

void MotionServer::request_park() noexcept {
  parked_by_operator_ = true;
  platform_.request_park();
}

void MotionServer::request_resume() noexcept {
  parked_by_operator_ = false;
  stopped_ = false;
  if (platform_.state() == MotionState::kStopped) platform_.request_park();
}

void MotionServer::emergency_stop() noexcept {
  stopped_ = true;
  platform_.emergency_stop();
}

}  // namespace mpcue
