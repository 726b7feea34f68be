#include "mpcue/server/controller_output.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace mpcue {
namespace {

speed_t baud_constant(int baud) {
  static constexpr std::array<std::pair<int, speed_t>, 20> kSpeeds{{
      {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
      {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
      {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
      {921600, B921600},   {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
      {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {4000000, B4000000},
  }};
  for (const auto& [b, s] : kSpeeds)
    if (b == baud) return s;
  throw std::invalid_argument(fmt::format(
      "controller output: baud {} is not a standard serial speed (1200 ... 115200, 230400, "
      "460800, 500000, 921600, 1000000 ... 4000000)",
      baud));
}

// Raw 8N1, no flow control, non-blocking: what every hobby controller's UART expects, and a
// write that can never wait.
int open_serial(const std::string& device, int baud) {
  const speed_t speed = baud_constant(baud);
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(
        fmt::format("controller output: cannot open {}: {}", device, std::strerror(errno)));
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(
        fmt::format("controller output: {} is not a serial port: {}", device, std::strerror(err)));
  }
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | CSTOPB | PARENB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
      ::tcsetattr(fd, TCSANOW, &t) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(fmt::format("controller output: cannot set {} to {} baud 8N1: {}",
                                         device, baud, std::strerror(err)));
  }
  return fd;
}

bool would_block(int err) noexcept {
  return err == EAGAIN || err == EWOULDBLOCK || err == EINTR || err == ENOBUFS;
}

}  // namespace

ControllerOutput::ControllerOutput(const ControllerOutputSettings& settings,
                                   const PlatformDescription& platform)
    : settings_(settings) {
  const ControllerPreset* preset = nullptr;
  if (!settings_.preset.empty()) {
    preset = find_controller_preset(settings_.preset);
    if (!preset) {
      std::string names;
      for (const ControllerPreset& p : controller_presets())
        names += names.empty() ? std::string(p.name) : fmt::format(", {}", p.name);
      throw std::invalid_argument(
          fmt::format("controller output: unknown preset '{}' ({})", settings_.preset, names));
    }
    if (settings_.frame.empty()) settings_.frame = preset->frame;
    if (!settings_.has_start) settings_.start = preset->start;
    if (!settings_.has_stop) settings_.stop = preset->stop;
    if (settings_.baud == 0) settings_.baud = preset->baud;
  }
  if (settings_.baud == 0) settings_.baud = 115200;
  program_ = compile_frame_template(settings_.frame, platform);
  try {
    start_ = literal_frame(settings_.start);
    stop_ = literal_frame(settings_.stop);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("start or stop frame: {}", e.what()));
  }
  const std::string what = preset ? fmt::format(", preset {}", preset->name) : "";
  if (settings_.transport == ControllerOutputSettings::Transport::kSerial) {
    fd_ = open_serial(settings_.device, settings_.baud);
    description_ = fmt::format("serial {} at {} baud{}", settings_.device, settings_.baud, what);
  } else {
    destination_ = parse_udp_endpoint(settings_.address);
    description_ = fmt::format("udp {}{}", to_string(destination_), what);
  }
  counters_.enabled = true;
  if (!start_.empty()) (void)write_bytes(start_.data(), start_.size());
}

ControllerOutput::~ControllerOutput() {
  if (!counters_.stopped) {
    // The tail of the last frame first, so that the stop frame arrives whole.
    if (fd_ >= 0 && pending_end_ > pending_begin_)
      (void)::write(fd_, pending_.data() + pending_begin_, pending_end_ - pending_begin_);
    if (!stop_.empty()) (void)write_bytes(stop_.data(), stop_.size());
  }
  if (fd_ >= 0) ::close(fd_);
}

void ControllerOutput::stop_output(int error) noexcept {
  counters_.stopped = true;
  counters_.stop_error = error;
  counters_.last_error = error;
  pending_begin_ = pending_end_ = 0;
}

// False if the output stopped on this write.
bool ControllerOutput::write_bytes(const std::uint8_t* bytes, std::size_t n) noexcept {
  if (fd_ < 0) {
    if (const int err = socket_.send({bytes, n}, destination_); err != 0) {
      if (would_block(err)) {
        ++counters_.frames_dropped;
      } else {
        ++counters_.send_errors;  // connectionless: the next datagram may well arrive
      }
      counters_.last_error = err;
    } else {
      ++counters_.frames_sent;
    }
    return true;
  }
  const ssize_t r = ::write(fd_, bytes, n);
  if (r < 0) {
    const int err = errno;
    if (would_block(err)) {
      ++counters_.frames_dropped;
      counters_.last_error = err;
      return true;
    }
    stop_output(err);
    return false;
  }
  ++counters_.frames_sent;
  const auto written = static_cast<std::size_t>(r);
  if (written < n) {  // the port took part of it: the rest goes first next time
    std::memcpy(pending_.data(), bytes + written, n - written);
    pending_begin_ = 0;
    pending_end_ = n - written;
  }
  return true;
}

bool ControllerOutput::write(const native::OutputPacket& packet) noexcept {
  if (counters_.stopped) return false;
  const std::uint32_t sequence = sequence_++;
  if (fd_ >= 0 && pending_end_ > pending_begin_) {
    const ssize_t r = ::write(fd_, pending_.data() + pending_begin_, pending_end_ - pending_begin_);
    if (r < 0 && !would_block(errno)) {
      stop_output(errno);
      return true;
    }
    if (r > 0) pending_begin_ += static_cast<std::size_t>(r);
    if (pending_end_ > pending_begin_) {  // still not through: this frame waits for none
      ++counters_.frames_dropped;
      return false;
    }
    pending_begin_ = pending_end_ = 0;
  }
  const std::size_t n = program_.format(packet, sequence, frame_);
  return !write_bytes(frame_.data(), n);
}

std::string controller_status(const ControllerCounters& c) {
  if (!c.enabled) return {};
  if (c.stopped)
    return fmt::format("  controller STOPPED ({}) after {} frames", std::strerror(c.stop_error),
                       c.frames_sent);
  return fmt::format("  controller {} frames {} dropped{}", c.frames_sent, c.frames_dropped,
                     c.send_errors > 0 ? fmt::format(" {} errors", c.send_errors) : "");
}

}  // namespace mpcue
