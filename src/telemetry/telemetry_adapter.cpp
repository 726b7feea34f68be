#include "mpcue/telemetry/telemetry_adapter.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "mpcue/telemetry/beamng.hpp"
#include "mpcue/telemetry/forza.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/torcs.hpp"

namespace mpcue {

namespace {

// One table of the formats: a name and its decoder side by side (a new format is one row).
struct TelemetryFormat {
  std::string_view name;
  TelemetryDecoder decoder;
};
constexpr std::array<TelemetryFormat, 4> kFormats{{{"mpcue", &decode_native_telemetry},
                                                   {"torcs", &decode_torcs_telemetry},
                                                   {"forza", &decode_forza_telemetry},
                                                   {"beamng", &decode_beamng_telemetry}}};
// The names alone, for telemetry_format_names()'s span.
constexpr std::array<std::string_view, kFormats.size()> kNames = [] {
  std::array<std::string_view, kFormats.size()> names{};
  for (std::size_t i = 0; i < kFormats.size(); ++i) names[i] = kFormats[i].name;
  return names;
}();

// Every format is a stateless function: the adapter is its name and its decoder.
class FunctionAdapter final : public TelemetryAdapter {
 public:
  FunctionAdapter(std::string_view name, TelemetryDecoder decoder)
      : name_(name), decoder_(decoder) {}
  using TelemetryAdapter::decode;
  std::string_view name() const noexcept override { return name_; }
  DecodeStatus decode(std::span<const std::uint8_t> bytes,
                      TelemetrySample& out) const noexcept override {
    return decoder_(bytes, out);
  }

 private:
  std::string_view name_;
  TelemetryDecoder decoder_;
};

}  // namespace

std::span<const std::string_view> telemetry_format_names() noexcept { return kNames; }

std::unique_ptr<TelemetryAdapter> make_telemetry_adapter(std::string_view name) {
  for (const TelemetryFormat& format : kFormats) {
    if (name == format.name) return std::make_unique<FunctionAdapter>(format.name, format.decoder);
  }
  std::string known;
  for (std::string_view n : kNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown telemetry format '" + std::string(name) +
                              "' (known: " + known + ")");
}

}  // namespace mpcue
