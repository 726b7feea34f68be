#include "mpcue/run/lap_memory_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace mpcue {
namespace {

// Where a write goes first, to be renamed over the file once whole.
std::filesystem::path part_of(const std::filesystem::path& file) {
  std::filesystem::path part = file;
  part += ".part";
  return part;
}

}  // namespace

bool read_lap_memory(MotionCueingChain& chain, const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) {
    // Nothing to read yet: an algorithm without a lap memory is still refused, and a file that
    // could not be written, before the drive (not after it, losing the run).
    chain.require_lap_memory();
    const std::filesystem::path part = part_of(file);
    if (!std::ofstream(part, std::ios::binary))
      throw std::runtime_error(file.string() + ": cannot write the lap memory there");
    std::filesystem::remove(part);
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the lap memory");
  chain.load_lap_memory(in, file.string());
  return true;
}

bool write_lap_memory(const MotionCueingChain& chain, const std::filesystem::path& file) {
  std::ostringstream text;
  if (!chain.save_lap_memory(text)) return false;
  const std::filesystem::path part = part_of(file);
  {
    std::ofstream out(part, std::ios::binary);
    if (!(out << text.str()) || !out.flush())
      throw std::runtime_error(part.string() + ": cannot write the lap memory");
  }
  std::error_code error;
  std::filesystem::rename(part, file, error);
  if (error)
    throw std::runtime_error(file.string() + ": cannot write the lap memory: " + error.message());
  return true;
}

}  // namespace mpcue
