#pragma once
// `serve --controller-output FILE`: the TOML file that configures the output to a motion
// controller that does not read mpcue's output packet (docs/controller-output.md). This stage
// reads and checks the keys; the server stage (server/controller_output.hpp) resolves the preset,
// compiles the frame template and opens the transport.

#include <filesystem>
#include <string>
#include <string_view>

namespace mpcue {

struct ControllerOutputSettings {
  enum class Transport { kUdp, kSerial };
  enum class Every { kTick, kOutputPacket };
  enum class OnError { kPark, kStopOutput };

  std::string preset;       ///< a controller preset's name, "" none (then `frame` is required)
  std::string frame;        ///< the frame template ("" the preset's)
  std::string start, stop;  ///< literal frames sent once at open and close
  bool has_start = false, has_stop = false;  ///< given in the file (else the preset's)
  Transport transport = Transport::kSerial;
  std::string device;                 ///< serial: the device, e.g. /dev/ttyUSB0
  int baud = 0;                       ///< serial: bits per second (0: the preset's, else 115200)
  std::string address;                ///< udp: HOST:PORT
  Every every = Every::kTick;         ///< a frame each control tick, or with every output packet
  OnError on_error = OnError::kPark;  ///< after a serial error the output stops; park too?
};

/// Keys: preset, frame, start, stop, transport ("serial" | "udp"), device, baud, address,
/// every ("tick" | "output-packet"), on_error ("park" | "stop-output"). Unknown keys, wrong
/// types and missing required keys throw ConfigError naming the source and the key.
[[nodiscard]] ControllerOutputSettings parse_controller_output(std::string_view toml_text,
                                                               std::string_view source_name);
[[nodiscard]] ControllerOutputSettings load_controller_output(const std::filesystem::path& path);

}  // namespace mpcue
