#include "mpcue/config/controller_output_file.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mpcue/config/configuration.hpp"

namespace mpcue {
namespace {

constexpr std::array<std::string_view, 10> kKeys{"preset", "frame", "start",   "stop",  "transport",
                                                 "device", "baud",  "address", "every", "on_error"};

std::string text(const toml::table& doc, std::string_view key, std::string_view source) {
  const toml::node* node = doc.get(key);
  if (!node) return {};
  const auto v = node->value<std::string>();
  if (!v) throw ConfigError(fmt::format("{}: '{}' must be a string", source, key));
  return *v;
}

template <class E>
E choice(const toml::table& doc, std::string_view key, std::string_view source,
         std::initializer_list<std::pair<std::string_view, E>> options, E fallback) {
  if (!doc.contains(key)) return fallback;
  const std::string v = text(doc, key, source);
  std::string names;
  for (const auto& [name, value] : options) {
    if (v == name) return value;
    names += names.empty() ? std::string(name) : fmt::format(" | {}", name);
  }
  throw ConfigError(fmt::format("{}: '{}' must be {}, got '{}'", source, key, names, v));
}

}  // namespace

ControllerOutputSettings parse_controller_output(std::string_view toml_text,
                                                 std::string_view source) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  for (const auto& [key, node] : doc)
    if (std::find(kKeys.begin(), kKeys.end(), key.str()) == kKeys.end())
      throw ConfigError(fmt::format("{}: unknown key '{}' (expected {})", source, key.str(),
                                    fmt::join(kKeys, ", ")));
  using S = ControllerOutputSettings;
  S s;
  s.preset = text(doc, "preset", source);
  s.frame = text(doc, "frame", source);
  s.has_start = doc.contains("start");
  s.has_stop = doc.contains("stop");
  s.start = text(doc, "start", source);
  s.stop = text(doc, "stop", source);
  if (s.preset.empty() && s.frame.empty())
    throw ConfigError(fmt::format("{}: give 'preset' or 'frame' (a frame template)", source));
  s.transport = choice<S::Transport>(
      doc, "transport", source, {{"serial", S::Transport::kSerial}, {"udp", S::Transport::kUdp}},
      S::Transport::kSerial);
  s.device = text(doc, "device", source);
  s.address = text(doc, "address", source);
  if (const toml::node* b = doc.get("baud")) {
    const auto v = b->value<std::int64_t>();
    if (!v || *v <= 0 || *v > 4000000)
      throw ConfigError(fmt::format("{}: 'baud' must be an integer in [1, 4000000]", source));
    s.baud = static_cast<int>(*v);
  }
  if (s.transport == S::Transport::kSerial && s.device.empty())
    throw ConfigError(
        fmt::format("{}: transport 'serial' needs 'device' (e.g. /dev/ttyUSB0)", source));
  if (s.transport == S::Transport::kUdp && s.address.empty())
    throw ConfigError(fmt::format("{}: transport 'udp' needs 'address' (HOST:PORT)", source));
  if (s.transport == S::Transport::kUdp && (!s.device.empty() || s.baud != 0))
    throw ConfigError(fmt::format("{}: 'device' and 'baud' are for transport 'serial'", source));
  if (s.transport == S::Transport::kSerial && !s.address.empty())
    throw ConfigError(fmt::format("{}: 'address' is for transport 'udp'", source));
  s.every = choice<S::Every>(
      doc, "every", source, {{"tick", S::Every::kTick}, {"output-packet", S::Every::kOutputPacket}},
      S::Every::kTick);
  s.on_error = choice<S::OnError>(
      doc, "on_error", source,
      {{"park", S::OnError::kPark}, {"stop-output", S::OnError::kStopOutput}}, S::OnError::kPark);
  return s;
}

ControllerOutputSettings load_controller_output(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw ConfigError(fmt::format("{}: cannot open the controller output file", path.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_controller_output(buffer.str(), path.string());
}

}  // namespace mpcue
