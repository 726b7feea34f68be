#pragma once
// Helpers of the logs and report stages (not for users of the library): whole-file reads and
// writes with InputError messages that say what went wrong ("out/run.csv: cannot write: directory
// 'out' does not exist").

#include <filesystem>
#include <string>
#include <string_view>

namespace mpcue::detail {

/// The file's bytes. Throws InputError naming the path if it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Replaces the file with `bytes`. Throws InputError naming the path (and, if that is the
/// problem, the missing directory) if it cannot be written completely.
void write_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace mpcue::detail
