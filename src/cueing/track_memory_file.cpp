// The lap memory kept between drives (TrackPreview::save and load): a text file a user can read,
// not the real-time path (the tick never touches it). The format, line by line:
//   mpcue lap memory 1
//   reference NAME        what the remembered reference is (the pre-processing mode)
//   spacing S             m between points, as [mpc.track_preview] spacing recorded it
//   points N
//   x y speed f_x f_y f_z omega_x omega_y omega_z      N lines, in the lap's order
// The segment lengths and the lap's length follow from the positions (the last point's segment
// closes the lap to the first).
#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mpcue/cueing/track_preview.hpp"

namespace mpcue {
namespace {

constexpr std::string_view kHeader = "mpcue lap memory 1";
constexpr double kMaxCoordinate = 1e7;  // m: a world position beyond is not a track

// "KEY value" on its own line.
std::string keyed(std::istream& in, const std::string& source, int& line, std::string_view key) {
  std::string text;
  ++line;
  if (!std::getline(in, text))
    throw std::runtime_error(fmt::format("{}: ends before line {} ({})", source, line, key));
  std::istringstream fields(text);
  std::string name, value, extra;
  if (!(fields >> name >> value) || name != key || (fields >> extra))
    throw std::runtime_error(
        fmt::format("{}:{}: expected '{} VALUE', found '{}'", source, line, key, text));
  return value;
}

double number(const std::string& text, const std::string& source, int line, std::string_view key) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw std::runtime_error(
        fmt::format("{}:{}: {} is not a number: '{}'", source, line, key, text));
  return v;
}

}  // namespace

void TrackPreview::save(std::ostream& out, std::string_view reference) const {
  if (!closed_) throw std::runtime_error("lap memory: no lap is remembered yet");
  out << kHeader << "\n"
      << "reference " << reference << "\n"
      << fmt::format("spacing {}\n", settings_.spacing) << "points " << count_ << "\n";
  for (std::size_t i = 0; i < count_; ++i) {
    const Point& p = memory_[i];
    out << fmt::format("{} {} {}", p.position.x(), p.position.y(), p.speed);
    for (int c = 0; c < 6; ++c) out << fmt::format(" {}", p.reference(c));
    out << "\n";
  }
  if (!out) throw std::runtime_error("lap memory: the write failed");
}

void TrackPreview::load(std::istream& in, const std::string& source, std::string_view reference) {
  int line = 1;
  std::string text;
  if (!std::getline(in, text) || text != kHeader)
    throw std::runtime_error(
        fmt::format("{}:1: not a lap memory (the first line must be '{}')", source, kHeader));
  const std::string recorded = keyed(in, source, line, "reference");
  if (recorded != reference)
    throw std::runtime_error(
        fmt::format("{}:{}: the lap memory holds the '{}' reference, this run pre-processes '{}'",
                    source, line, recorded, reference));
  const std::string spacing_text = keyed(in, source, line, "spacing");
  const double spacing = number(spacing_text, source, line, "spacing");
  if (std::abs(spacing - settings_.spacing) > 1e-9 * settings_.spacing)
    throw std::runtime_error(
        fmt::format("{}:{}: recorded at a spacing of {} m, [mpc.track_preview] spacing is {} m",
                    source, line, spacing, settings_.spacing));
  const std::string points_text = keyed(in, source, line, "points");
  const double points = number(points_text, source, line, "points");
  if (points < 3 || points != std::floor(points))
    throw std::runtime_error(
        fmt::format("{}:{}: points must be a whole number of at least 3", source, line));
  if (points > static_cast<double>(memory_.size()))
    throw std::runtime_error(fmt::format(
        "{}:{}: {} points are longer than [mpc.track_preview] max_lap_length ({} points)", source,
        line, points, memory_.size()));
  const auto n = static_cast<std::size_t>(points);
  // Read into a copy: a bad line leaves the memory as it was.
  std::vector<Point> read(n);
  for (std::size_t i = 0; i < n; ++i) {
    ++line;
    if (!std::getline(in, text))
      throw std::runtime_error(
          fmt::format("{}: ends at line {}, {} of {} points read", source, line, i, n));
    std::istringstream fields(text);
    double v[9];
    int got = 0;
    for (; got < 9 && (fields >> v[got]); ++got) {
    }
    std::string extra;
    if (got != 9 || (fields >> extra))
      throw std::runtime_error(
          fmt::format("{}:{}: a point is 9 numbers (x y speed f_x f_y f_z omega_x omega_y omega_z)",
                      source, line));
    for (double x : v)
      if (!std::isfinite(x))
        throw std::runtime_error(fmt::format("{}:{}: a value is not finite", source, line));
    if (std::abs(v[0]) > kMaxCoordinate || std::abs(v[1]) > kMaxCoordinate || v[2] < 0.0)
      throw std::runtime_error(
          fmt::format("{}:{}: a position beyond 1e7 m or a negative speed", source, line));
    Point& p = read[i];
    p.position = {v[0], v[1]};
    p.speed = v[2];
    for (int c = 0; c < 6; ++c) p.reference(c) = v[3 + c];
  }
  double length = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    read[i].length = (read[(i + 1) % n].position - read[i].position).norm();
    length += read[i].length;
  }
  if (!(length > 0.0)) throw std::runtime_error(fmt::format("{}: the lap has no length", source));
  forget();
  std::copy(read.begin(), read.end(), memory_.begin());
  count_ = n;
  closed_ = true;
  lap_length_ = length;
  calibrate_profile();
  // Not yet on it: the whole-memory search runs once the vehicle drives.
  state_ = TrackPreviewState::kDeparted;
}

}  // namespace mpcue
