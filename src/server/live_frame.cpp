#include "mpcue/server/live_frame.hpp"

#include "mpcue/run/run_evaluation.hpp"

namespace mpcue {
namespace {

LiveCues cues(const PerceivedMotion& m) noexcept {
  return {m.specific_force.x(), m.specific_force.y(), m.angular_velocity.z()};
}

}  // namespace

LiveFeed::LiveFeed(const RunConfiguration& config) : perception_(evaluation_perception(config)) {}

void LiveFeed::publish(const MotionServer& server, const native::OutputPacket& packet,
                       const OutputCounters& output, const LiveTickTiming& timing) noexcept {
  LiveFrame& f = frame_;
  const ServerCounters& c = server.counters();
  f.tick = c.ticks;
  f.t = packet.t;
  f.sequence = packet.sequence;
  f.status = packet.status;
  f.state = packet.state;
  f.input_stale = server.input_stale();
  for (int i = 0; i < kAxes; ++i) f.pose[i] = packet.pose.axes[i].position;
  f.legs = packet.leg_lengths;
  // The same three signals the offline evaluation judges a run on. While the chain does not run
  // (a hexapod starting, parked or stopped) the vehicle is still felt and the reference is rest.
  const ChainTick* cued = server.last_chain_tick();
  f.chain_ran = cued != nullptr;
  const PerceivedTick p =
      cued ? perception_.step(cued->vehicle, cued->reference, packet.pose)
           : perception_.step(server.last_sample(), CueingReference{}, packet.pose);
  f.vehicle = cues(p.perceived_vehicle);
  f.reference = cues(p.perceived_reference);
  f.platform = cues(p.perceived_platform);
  f.packets = c.decode.by_status;
  f.stale_sequence = c.stale_sequence;
  f.watchdog_trips = c.watchdog_trips;
  f.deadline_misses = c.deadline_misses;
  f.packets_sent = output.packets_sent;
  f.send_errors = output.send_errors;
  f.period = timing.period > 0.0 ? timing.period : 0.0;
  f.compute = timing.compute;
  f.window = timing.window;
  channel_.publish(f);
}

}  // namespace mpcue
