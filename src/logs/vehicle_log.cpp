#include "mpcue/logs/vehicle_log.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "csv_text.hpp"
#include "mpcue/logs/file_io.hpp"
#include "mpcue/logs/input_error.hpp"
#include "mpcue/telemetry/torcs.hpp"

namespace mpcue {
namespace {

using detail::CsvLine;
using detail::CsvLineReader;
using detail::NumberStatus;

// The columns of mpcue's schema (docs/input-format.md), in the order the writer emits them.
enum Column : int {
  kT,
  kFx,
  kFy,
  kFz,
  kOmegaX,
  kOmegaY,
  kOmegaZ,
  kVx,
  kVy,
  kVz,
  kAlphaX,
  kAlphaY,
  kAlphaZ,
  kRoll,
  kPitch,
  kYaw,
  kPaused,
  kPosX,
  kPosY,
  kPosZ,
  kLapDistance,
  kDistanceTravelled,
  kColumnCount
};
constexpr std::array<std::string_view, kColumnCount> kColumnNames{"t",
                                                                  "f_x",
                                                                  "f_y",
                                                                  "f_z",
                                                                  "omega_x",
                                                                  "omega_y",
                                                                  "omega_z",
                                                                  "v_x",
                                                                  "v_y",
                                                                  "v_z",
                                                                  "alpha_x",
                                                                  "alpha_y",
                                                                  "alpha_z",
                                                                  "roll",
                                                                  "pitch",
                                                                  "yaw",
                                                                  "paused",
                                                                  "pos_x",
                                                                  "pos_y",
                                                                  "pos_z",
                                                                  "lap_distance",
                                                                  "distance_travelled"};
constexpr std::array<Column, 9> kRequired{kT, kFx, kFy, kFz, kOmegaX, kOmegaY, kOmegaZ, kVx, kVy};
// Columns that only mean something together.
constexpr std::array<std::array<Column, 3>, 3> kGroups{
    {{kAlphaX, kAlphaY, kAlphaZ}, {kRoll, kPitch, kYaw}, {kPosX, kPosY, kPosZ}}};

// Reads the numbers of one data line, with errors that name file, line and column.
class FieldParser {
 public:
  FieldParser(std::string_view name, const CsvLine& line, VehicleLog& log)
      : name_(name), line_(line), log_(log) {}

  double number(std::string_view field, std::string_view column, std::size_t& non_finite) const {
    if (field.empty()) fail(fmt::format("empty value in column {}", column));
    double value = 0.0;
    switch (detail::parse_number(field, value)) {
      case NumberStatus::kOk:
        break;
      case NumberStatus::kNotANumber:
        fail(fmt::format("{} is not a number in column {}", detail::quote_for_message(field),
                         column));
      case NumberStatus::kOutOfRange:
        fail(fmt::format("{} is out of the range of a double in column {}",
                         detail::quote_for_message(field), column));
    }
    if (!std::isfinite(value)) {
      ++log_.non_finite_values;
      ++non_finite;
    }
    return value;
  }

  [[noreturn]] void fail(std::string_view what) const {
    throw InputError(fmt::format("{}:{}: {}", name_, line_.number, what));
  }

 private:
  std::string_view name_;
  const CsvLine& line_;
  VehicleLog& log_;
};

void check_field_count(std::string_view name, const CsvLine& line, std::size_t expected,
                       std::size_t got) {
  if (got != expected) {
    throw InputError(
        fmt::format("{}:{}: expected {} fields, got {}", name, line.number, expected, got));
  }
}

bool is_torcs_header(const std::vector<std::string_view>& header) {
  return std::equal(header.begin(), header.end(), kTorcsColumns.begin(), kTorcsColumns.end());
}

// A header that shares most names with TORCS's but is not it deserves a pointed message.
bool looks_like_torcs(const std::vector<std::string_view>& header) {
  const auto known = std::count_if(header.begin(), header.end(), [](std::string_view h) {
    return std::find(kTorcsColumns.begin(), kTorcsColumns.end(), h) != kTorcsColumns.end();
  });
  return known >= 10;
}

// The TORCS columns the conversion needs for the required signals (f, omega, v): all but the
// position, the heading and the angular accelerations.
bool is_required_torcs_column(std::string_view column) {
  constexpr std::array<std::string_view, 7> kOptional{"x", "y", "z", "yaw", "pdot", "qdot", "rdot"};
  return std::find(kOptional.begin(), kOptional.end(), column) == kOptional.end();
}

void parse_torcs_rows(std::string_view name, CsvLineReader& reader, VehicleLog& log) {
  CsvLine line;
  std::vector<std::string_view> fields;
  std::array<double, kTorcsColumns.size()> values{};
  std::array<std::size_t, kTorcsColumns.size()> non_finite{};
  while (reader.next(line)) {
    detail::split_fields(line.content, fields);
    check_field_count(name, line, kTorcsColumns.size(), fields.size());
    const FieldParser parser(name, line, log);
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = parser.number(fields[i], kTorcsColumns[i], non_finite[i]);
    }
    log.samples.push_back(to_vehicle_sample(TorcsRecord::from_columns(values)));
    log.line_numbers.push_back(line.number);
  }
  for (std::size_t i = 0; i < non_finite.size(); ++i) {
    if (non_finite[i] == 0) continue;
    log.non_finite_columns.push_back(
        {std::string(kTorcsColumns[i]), non_finite[i], is_required_torcs_column(kTorcsColumns[i])});
  }
}

// Where each schema column sits in the file (nullopt: absent).
using ColumnIndex = std::array<std::optional<std::size_t>, kColumnCount>;

ColumnIndex map_mpcue_header(std::string_view name, const CsvLine& header_line,
                             const std::vector<std::string_view>& header, VehicleLog& log) {
  ColumnIndex index;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string_view h = header[i];
    if (h.empty()) {
      throw InputError(
          fmt::format("{}:{}: empty column name (column {})", name, header_line.number, i + 1));
    }
    const auto known = std::find(kColumnNames.begin(), kColumnNames.end(), h);
    if (known == kColumnNames.end()) {
      if (std::find(log.ignored_columns.begin(), log.ignored_columns.end(), h) !=
          log.ignored_columns.end()) {
        throw InputError(fmt::format("{}:{}: duplicate column {}", name, header_line.number,
                                     detail::quote_for_message(h)));
      }
      log.ignored_columns.emplace_back(h);
      continue;
    }
    auto& slot = index[static_cast<std::size_t>(known - kColumnNames.begin())];
    if (slot) {
      throw InputError(fmt::format("{}:{}: duplicate column '{}'", name, header_line.number, h));
    }
    slot = i;
  }
  for (const Column c : kRequired) {
    if (!index[c]) {
      // A spreadsheet's "CSV" in a locale with decimal commas, or a tab-separated export.
      if (header.size() == 1) {
        const std::string_view content = header_line.content;
        const char* separator = content.find(';') != std::string_view::npos    ? "';'"
                                : content.find('\t') != std::string_view::npos ? "tabs"
                                                                               : nullptr;
        if (separator) {
          throw InputError(fmt::format(
              "{}:{}: the header is separated by {}; mpcue reads ',' separated logs with '.' "
              "decimals (docs/input-format.md)",
              name, header_line.number, separator));
        }
      }
      if (looks_like_torcs(header)) {
        throw InputError(
            fmt::format("{}:{}: header looks like TORCS telemetry but is not exactly '{}'", name,
                        header_line.number, fmt::join(kTorcsColumns, ",")));
      }
      throw InputError(fmt::format("{}: missing required column '{}'", name, kColumnNames[c]));
    }
  }
  for (const auto& group : kGroups) {
    const auto present =
        std::count_if(group.begin(), group.end(), [&](Column c) { return index[c].has_value(); });
    if (present != 0 && present != 3) {
      const Column given =
          *std::find_if(group.begin(), group.end(), [&](Column c) { return index[c].has_value(); });
      const Column missing = *std::find_if(group.begin(), group.end(),
                                           [&](Column c) { return !index[c].has_value(); });
      throw InputError(fmt::format("{}: column '{}' given without '{}'", name, kColumnNames[given],
                                   kColumnNames[missing]));
    }
  }
  return index;
}

void parse_mpcue_rows(std::string_view name, CsvLineReader& reader, const ColumnIndex& index,
                      std::size_t field_count, VehicleLog& log) {
  CsvLine line;
  std::vector<std::string_view> fields;
  std::array<std::size_t, kColumnCount> non_finite{};
  while (reader.next(line)) {
    detail::split_fields(line.content, fields);
    check_field_count(name, line, field_count, fields.size());
    const FieldParser parser(name, line, log);
    const auto value = [&](Column c) {
      return parser.number(fields[*index[c]], kColumnNames[c], non_finite[c]);
    };
    const auto vector = [&](Column x) {
      return Eigen::Vector3d(value(x), value(Column(x + 1)), value(Column(x + 2)));
    };

    VehicleSample s;
    s.t = value(kT);
    s.specific_force = vector(kFx);
    s.angular_velocity = vector(kOmegaX);
    s.velocity = {value(kVx), value(kVy), index[kVz] ? value(kVz) : 0.0};
    s.has_angular_acceleration = index[kAlphaX].has_value();
    if (s.has_angular_acceleration) s.angular_acceleration = vector(kAlphaX);
    s.has_attitude = index[kRoll].has_value();
    if (s.has_attitude) s.attitude = vector(kRoll);
    // Not cueing channels: a row with a NaN there has no position (the NaN is still counted).
    if (index[kPosX]) {
      s.position = vector(kPosX);
      s.has_position = s.position.allFinite();
      if (!s.has_position) s.position.setZero();
    }
    if (index[kLapDistance]) {
      s.lap_distance = value(kLapDistance);
      s.has_lap_distance = std::isfinite(s.lap_distance);
      if (!s.has_lap_distance) s.lap_distance = 0.0;
    }
    if (index[kDistanceTravelled]) {
      s.distance_travelled = value(kDistanceTravelled);
      s.has_distance_travelled = std::isfinite(s.distance_travelled);
      if (!s.has_distance_travelled) s.distance_travelled = 0.0;
    }
    if (index[kPaused]) {
      const std::string_view field = fields[*index[kPaused]];
      if (field != "0" && field != "1") {
        parser.fail(
            fmt::format("{} is not 0 or 1 in column paused", detail::quote_for_message(field)));
      }
      s.paused = field == "1";
    }
    log.samples.push_back(s);
    log.line_numbers.push_back(line.number);
  }
  // In header order, as the user sees the file.
  std::vector<std::pair<std::size_t, Column>> by_position;
  for (int c = 0; c < kColumnCount; ++c) {
    if (non_finite[c] != 0) by_position.emplace_back(*index[c], Column(c));
  }
  std::sort(by_position.begin(), by_position.end());
  for (const auto& [position, c] : by_position) {
    const bool required = std::find(kRequired.begin(), kRequired.end(), c) != kRequired.end();
    log.non_finite_columns.push_back({std::string(kColumnNames[c]), non_finite[c], required});
  }
}

void append_number(std::string& out, double value) {
  // Shortest text that reads back as the same double: the round trip is exact.
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace

VehicleLog parse_vehicle_log(std::string_view text, std::string_view name_for_errors) {
  const std::string_view name = name_for_errors;
  // A UTF-8 byte order mark, as spreadsheet programs write at the start of a "CSV UTF-8" file.
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (text.starts_with(kByteOrderMark)) text.remove_prefix(kByteOrderMark.size());
  CsvLineReader reader(text);
  CsvLine header_line;
  if (!reader.next(header_line)) {
    throw InputError(fmt::format("{}: empty file, expected a header row", name));
  }
  std::vector<std::string_view> header;
  detail::split_fields(header_line.content, header);

  VehicleLog log;
  if (is_torcs_header(header)) {
    log.format = VehicleLog::Format::kTorcs;
    parse_torcs_rows(name, reader, log);
  } else {
    log.format = VehicleLog::Format::kMpcue;
    const ColumnIndex index = map_mpcue_header(name, header_line, header, log);
    parse_mpcue_rows(name, reader, index, header.size(), log);
  }
  return log;
}

void check_channel_coverage(const VehicleLog& log, std::string_view name) {
  const std::size_t rows = log.samples.size();
  for (const NonFiniteColumn& c : log.non_finite_columns) {
    // More than half missing: what the cueing would follow is the replacement, not the drive.
    if (c.required && 2 * c.count > rows) {
      throw InputError(fmt::format(
          "{}: required column '{}' has {} non-finite values in {} rows (more than half); "
          "refusing the log",
          name, c.name, c.count, rows));
    }
  }
}

VehicleLog read_vehicle_log(const std::filesystem::path& path) {
  return parse_vehicle_log(detail::read_file(path), path.string());
}

std::string format_vehicle_log(std::span<const VehicleSample> samples) {
  const auto all_or_none = [&](bool VehicleSample::*flag, std::string_view what) {
    const auto n = std::count_if(samples.begin(), samples.end(),
                                 [&](const VehicleSample& s) { return s.*flag; });
    if (n != 0 && static_cast<std::size_t>(n) != samples.size()) {
      throw std::invalid_argument(
          fmt::format("format_vehicle_log: {} of {} samples have {}; a column is all or none", n,
                      samples.size(), what));
    }
    return n != 0;
  };
  const bool with_alpha =
      all_or_none(&VehicleSample::has_angular_acceleration, "an angular acceleration");
  const bool with_attitude = all_or_none(&VehicleSample::has_attitude, "an attitude");
  const bool with_position = all_or_none(&VehicleSample::has_position, "a position");
  const bool with_lap_distance = all_or_none(&VehicleSample::has_lap_distance, "a lap distance");
  const bool with_distance_travelled =
      all_or_none(&VehicleSample::has_distance_travelled, "a distance travelled");

  std::vector<Column> columns{kT, kFx, kFy, kFz, kOmegaX, kOmegaY, kOmegaZ, kVx, kVy, kVz};
  if (with_alpha) columns.insert(columns.end(), {kAlphaX, kAlphaY, kAlphaZ});
  if (with_attitude) columns.insert(columns.end(), {kRoll, kPitch, kYaw});
  columns.push_back(kPaused);
  if (with_position) columns.insert(columns.end(), {kPosX, kPosY, kPosZ});
  if (with_lap_distance) columns.push_back(kLapDistance);
  if (with_distance_travelled) columns.push_back(kDistanceTravelled);

  std::string out = "# mpcue vehicle log: SI units, ISO 8855 body axes (docs/input-format.md)\n";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) out += ',';
    out += kColumnNames[columns[i]];
  }
  out += '\n';
  for (const VehicleSample& s : samples) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) out += ',';
      switch (const Column c = columns[i]) {
        case kT:
          append_number(out, s.t);
          break;
        case kFx:
        case kFy:
        case kFz:
          append_number(out, s.specific_force[c - kFx]);
          break;
        case kOmegaX:
        case kOmegaY:
        case kOmegaZ:
          append_number(out, s.angular_velocity[c - kOmegaX]);
          break;
        case kVx:
        case kVy:
        case kVz:
          append_number(out, s.velocity[c - kVx]);
          break;
        case kAlphaX:
        case kAlphaY:
        case kAlphaZ:
          append_number(out, s.angular_acceleration[c - kAlphaX]);
          break;
        case kRoll:
        case kPitch:
        case kYaw:
          append_number(out, s.attitude[c - kRoll]);
          break;
        case kPaused:
          out += s.paused ? '1' : '0';
          break;
        case kPosX:
        case kPosY:
        case kPosZ:
          append_number(out, s.position[c - kPosX]);
          break;
        case kLapDistance:
          append_number(out, s.lap_distance);
          break;
        case kDistanceTravelled:
          append_number(out, s.distance_travelled);
          break;
        case kColumnCount:
          break;
      }
    }
    out += '\n';
  }
  return out;
}

void write_vehicle_log(const std::filesystem::path& path, std::span<const VehicleSample> samples) {
  detail::write_file(path, format_vehicle_log(samples));
}

}  // namespace mpcue
