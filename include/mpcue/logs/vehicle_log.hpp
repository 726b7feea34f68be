#pragma once
// Reading and writing logs of vehicle motion (set-up code: allocates, throws InputError).
// Two formats, told apart by the header row (docs/input-format.md):
//  - mpcue's own CSV schema (named columns in any order, SI, ISO 8855 body axes, specific force);
//  - the TORCS telemetry CSV written by tools/torcs (converted at the edge, torcs.hpp).

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mpcue/types.hpp"

namespace mpcue {

/// A column with non-finite values (NaN, inf), for the caller to report.
struct NonFiniteColumn {
  std::string name;
  std::size_t count = 0;  ///< non-finite values in the column
  bool required = false;  ///< the chain needs the column (check_channel_coverage)
};

struct VehicleLog {
  enum class Format { kMpcue, kTorcs };

  std::vector<VehicleSample> samples;
  Format format = Format::kMpcue;
  /// Header columns the reader does not know (mpcue schema only), in file order.
  std::vector<std::string> ignored_columns;
  /// NaN or infinite values read. They are kept, not rejected: the chain's input validation
  /// decides what to do with them, and this count lets the caller report them.
  std::size_t non_finite_values = 0;
  /// The columns with at least one non-finite value, in header order, with their counts.
  std::vector<NonFiniteColumn> non_finite_columns;
  /// The file line (1-based, comments and blank lines counted) of each sample.
  std::vector<std::size_t> line_numbers;
};

/// Reads a log file. Throws InputError if the file cannot be read or is malformed.
[[nodiscard]] VehicleLog read_vehicle_log(const std::filesystem::path& path);

/// Parses log text. `name_for_errors` is the file name used in error messages.
[[nodiscard]] VehicleLog parse_vehicle_log(std::string_view text, std::string_view name_for_errors);

/// Refuses a log in which a required channel is mostly missing: throws InputError naming the
/// column and its count when more than half of a required column's values are non-finite
/// (which includes a column that is entirely NaN). Fewer are left to the chain's input
/// validation, which replaces each by the channel's last finite value.
void check_channel_coverage(const VehicleLog& log, std::string_view name_for_errors);

/// Formats samples in mpcue's schema. The optional column groups (alpha_*, roll/pitch/yaw,
/// pos_*, lap_distance, distance_travelled) are
/// written when the samples have them; they must then all have them (else
/// std::invalid_argument), so that reading the text back gives the same samples, bit for bit.
[[nodiscard]] std::string format_vehicle_log(std::span<const VehicleSample> samples);

/// Writes format_vehicle_log(samples) to a file. Throws InputError if the file cannot be written.
void write_vehicle_log(const std::filesystem::path& path, std::span<const VehicleSample> samples);

}  // namespace mpcue
