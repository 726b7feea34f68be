#include "mpcue/server/controller_frame.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace mpcue {
namespace {

struct EncodingInfo {
  std::string_view name;
  FieldEncoding encoding;
  int bytes;  // 0: decimal
  bool is_signed;
  bool big_endian;
};

constexpr std::array<EncodingInfo, 11> kEncodings{{
    {"dec", FieldEncoding::kDecimal, 0, true, false},
    {"u8", FieldEncoding::kU8, 1, false, false},
    {"i8", FieldEncoding::kI8, 1, true, false},
    {"u16le", FieldEncoding::kU16Le, 2, false, false},
    {"u16be", FieldEncoding::kU16Be, 2, false, true},
    {"i16le", FieldEncoding::kI16Le, 2, true, false},
    {"i16be", FieldEncoding::kI16Be, 2, true, true},
    {"u32le", FieldEncoding::kU32Le, 4, false, false},
    {"u32be", FieldEncoding::kU32Be, 4, false, true},
    {"i32le", FieldEncoding::kI32Le, 4, true, false},
    {"i32be", FieldEncoding::kI32Be, 4, true, true},
}};

const EncodingInfo& info(FieldEncoding e) noexcept {
  return kEncodings[static_cast<std::size_t>(e)];
}

// The integers an encoding holds; a decimal field is bounded like an i32 (what any controller's
// parser reads).
std::int64_t encoding_min(FieldEncoding e) {
  const EncodingInfo& i = info(e);
  if (!i.is_signed) return 0;
  const int bits = i.bytes == 0 ? 32 : 8 * i.bytes;
  return -(std::int64_t{1} << (bits - 1));
}
std::int64_t encoding_max(FieldEncoding e) {
  const EncodingInfo& i = info(e);
  const int bits = i.bytes == 0 ? 32 : 8 * i.bytes;
  return i.is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
}

std::size_t decimal_digits(std::int64_t v) {
  std::size_t n = v < 0 ? 2 : 1;  // a sign, and one digit
  for (std::uint64_t a = v < 0 ? static_cast<std::uint64_t>(-(v + 1)) + 1u : v; a >= 10; a /= 10)
    ++n;
  return n;
}

// The template text as it may go into a one-line message.
std::string printable(std::string_view s) {
  std::string out;
  for (const char c : s) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  return out;
}

[[noreturn]] void refuse(std::string_view problem, std::size_t position,
                         std::string_view field = {}) {
  throw std::invalid_argument(
      field.empty() ? fmt::format("controller template: {} at position {}", problem, position + 1)
                    : fmt::format("controller template: {} at position {} (field '{{{}}}')",
                                  problem, position + 1, printable(field)));
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// One escape at text[i] == '\\': the byte, and i moved past it.
std::uint8_t escape(std::string_view text, std::size_t& i) {
  const std::size_t at = i;
  if (i + 1 >= text.size()) refuse("a '\\' ends the template", at);
  const char c = text[i + 1];
  i += 2;
  switch (c) {
    case 'n':
      return '\n';
    case 'r':
      return '\r';
    case 't':
      return '\t';
    case '0':
      return 0;
    case '\\':
      return '\\';
    case '{':
      return '{';
    case '}':
      return '}';
    case 'x': {
      const int h = i < text.size() ? hex_digit(text[i]) : -1;
      const int l = i + 1 < text.size() ? hex_digit(text[i + 1]) : -1;
      if (h < 0 || l < 0) refuse("'\\x' needs two hexadecimal digits", at);
      i += 2;
      return static_cast<std::uint8_t>(16 * h + l);
    }
    default:
      refuse(fmt::format("unknown escape '\\{}' (\\n \\r \\t \\0 \\\\ \\{{ \\}} \\xHH)",
                         printable(std::string_view(&c, 1))),
             at);
  }
}

struct Source {
  FieldSource source;
  int index;
};

std::optional<Source> source_named(std::string_view name) {
  for (int i = 0; i < kLegs; ++i)
    if (name == fmt::format("leg{}", i + 1)) return Source{FieldSource::kLegLength, i};
  for (int a = 0; a < kAxes; ++a) {
    if (name == kAxisNames[a]) return Source{FieldSource::kAxisPosition, a};
    if (name == fmt::format("v{}", kAxisNames[a])) return Source{FieldSource::kAxisVelocity, a};
  }
  if (name == "seq") return Source{FieldSource::kSequence, 0};
  if (name == "state") return Source{FieldSource::kState, 0};
  if (name == "t") return Source{FieldSource::kTime, 0};
  return std::nullopt;
}

std::optional<std::int64_t> integer(std::string_view s) {
  std::int64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || s.empty()) return std::nullopt;
  return v;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t at = s.find(sep, start);
    parts.push_back(
        s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

// One field's text between the braces, at `position` (of the '{').
FrameStep compile_field(std::string_view body, std::size_t position,
                        const PlatformDescription& platform) {
  const std::vector<std::string_view> parts = split(body, ':');
  std::string_view name = parts[0];
  FrameStep step;
  std::optional<double> scale;
  if (const std::size_t star = name.find('*'); star != std::string_view::npos) {
    const std::string number(name.substr(star + 1));
    char* end = nullptr;
    const double k = number.empty() ? 0.0 : std::strtod(number.c_str(), &end);
    if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(k) || k == 0.0)
      refuse("the scale after '*' must be a finite non-zero number", position, body);
    scale = k;
    name = name.substr(0, star);
  }
  const std::optional<Source> source = source_named(name);
  if (!source)
    refuse(fmt::format("unknown field '{}' (leg1..leg6, x y z roll pitch yaw, vx vy vz vroll "
                       "vpitch vyaw, seq, state, t)",
                       printable(name)),
           position, body);
  step.source = source->source;
  step.index = source->index;

  // NAME[*K][:LO:HI][:ENC]
  std::optional<std::int64_t> lo, hi;
  std::string_view encoding_name = "dec";
  if (parts.size() == 2) {
    encoding_name = parts[1];
  } else if (parts.size() == 3 || parts.size() == 4) {
    lo = integer(parts[1]);
    hi = integer(parts[2]);
    if (!lo || !hi) refuse("LO and HI must be integers", position, body);
    if (*lo == *hi) refuse("LO and HI must differ", position, body);
    if (parts.size() == 4) encoding_name = parts[3];
  } else if (parts.size() > 4) {
    refuse("too many ':' parts (NAME:LO:HI:ENCODING at most)", position, body);
  }
  const auto e = std::find_if(kEncodings.begin(), kEncodings.end(),
                              [&](const EncodingInfo& i) { return i.name == encoding_name; });
  if (e == kEncodings.end())
    refuse(fmt::format("unknown encoding '{}' (dec, u8, i8, u16le, u16be, i16le, i16be, u32le, "
                       "u32be, i32le, i32be)",
                       printable(encoding_name)),
           position, body);
  step.encoding = e->encoding;
  const std::int64_t emin = encoding_min(step.encoding), emax = encoding_max(step.encoding);

  const bool count = step.source == FieldSource::kSequence || step.source == FieldSource::kState;
  if (count) {
    if (scale || lo) refuse("seq and state take no range and no scale", position, body);
    if (step.encoding != FieldEncoding::kDecimal && e->is_signed)
      refuse("seq and state need an unsigned encoding", position, body);
    step.min = 0;
    step.max =
        step.encoding == FieldEncoding::kDecimal ? std::numeric_limits<std::uint32_t>::max() : emax;
    return step;
  }
  if (scale && lo)
    refuse("give a range (NAME:LO:HI) or a scale (NAME*K), not both", position, body);
  if (!scale && !lo) refuse("needs a range (NAME:LO:HI) or a scale (NAME*K)", position, body);
  if (step.source == FieldSource::kTime && lo)
    refuse("t takes a scale (t*K), not a range", position, body);
  if (step.source == FieldSource::kLegLength && !platform.hexapod)
    refuse(fmt::format("'{}' needs a hexapod platform ('{}' is Cartesian)", name,
                       printable(platform.limits.name)),
           position, body);
  if (scale) {
    step.scaled = true;
    step.scale = *scale;
    step.min = emin;
    step.max = emax;
    return step;
  }
  if (*lo < emin || *lo > emax || *hi < emin || *hi > emax)
    refuse(fmt::format("LO..HI must fit the encoding {} ({}..{})", e->name, emin, emax), position,
           body);
  step.lo = *lo;
  step.hi = *hi;
  step.min = std::min(*lo, *hi);
  step.max = std::max(*lo, *hi);
  switch (step.source) {
    case FieldSource::kLegLength: {
      const ActuatorLimits& l = platform.hexapod->actuators[static_cast<std::size_t>(step.index)];
      step.from_min = l.min_length;
      step.from_max = l.max_length;
      break;
    }
    case FieldSource::kAxisPosition: {
      const AxisLimits& l = platform.limits.axes[static_cast<std::size_t>(step.index)];
      step.from_min = l.min_position;
      step.from_max = l.max_position;
      break;
    }
    default: {
      const AxisLimits& l = platform.limits.axes[static_cast<std::size_t>(step.index)];
      step.from_min = -l.max_velocity;
      step.from_max = l.max_velocity;
      break;
    }
  }
  if (!(std::isfinite(step.from_min) && std::isfinite(step.from_max) &&
        step.from_max > step.from_min))
    refuse(fmt::format("the platform gives '{}' no range", name), position, body);
  return step;
}

std::size_t field_bytes(const FrameStep& s) {
  const int bytes = info(s.encoding).bytes;
  if (bytes > 0) return static_cast<std::size_t>(bytes);
  return std::max(decimal_digits(s.min), decimal_digits(s.max));
}

double field_value(const FrameStep& s, const native::OutputPacket& p) noexcept {
  const std::size_t i = static_cast<std::size_t>(s.index);
  switch (s.source) {
    case FieldSource::kLegLength:
      return p.leg_lengths[i];
    case FieldSource::kAxisPosition:
      return p.pose.axes[i].position;
    case FieldSource::kAxisVelocity:
      return p.pose.axes[i].velocity;
    case FieldSource::kTime:
      return p.t;
    default:
      return 0.0;
  }
}

// The field's integer, inside [s.min, s.max] for any value.
std::int64_t field_integer(const FrameStep& s, const native::OutputPacket& p,
                           std::uint32_t sequence) noexcept {
  if (s.source == FieldSource::kSequence)
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(sequence) &
                                     static_cast<std::uint64_t>(s.max));
  if (s.source == FieldSource::kState)
    return std::min<std::int64_t>(static_cast<std::int64_t>(native::to_wire(p.state)), s.max);
  const double v = field_value(s, p);
  double d = 0.0;
  if (s.scaled) {
    d = v * s.scale;
    if (std::isnan(d)) d = 0.0;
  } else {
    const double u = (v - s.from_min) / (s.from_max - s.from_min);
    d = static_cast<double>(s.lo) + u * static_cast<double>(s.hi - s.lo);
    if (std::isnan(d)) d = 0.5 * (static_cast<double>(s.lo) + static_cast<double>(s.hi));
  }
  d = std::clamp(d, static_cast<double>(s.min), static_cast<double>(s.max));
  return std::clamp(static_cast<std::int64_t>(std::llround(d)), s.min, s.max);
}

}  // namespace

FrameProgram compile_frame_template(std::string_view text, const PlatformDescription& platform) {
  FrameProgram program;
  std::size_t fields = 0;
  const auto add_literal = [&program](std::uint8_t byte) {
    if (program.steps_.empty() || !program.steps_.back().literal) {
      FrameStep s;
      s.literal = true;
      s.offset = static_cast<std::uint16_t>(std::min<std::size_t>(
          program.literals_.size(), std::numeric_limits<std::uint16_t>::max()));
      program.steps_.push_back(s);
    }
    program.literals_.push_back(byte);
    ++program.steps_.back().length;
    ++program.max_length_;
  };
  for (std::size_t i = 0; i < text.size();) {
    if (program.max_length_ > kMaxControllerFrame)
      refuse(fmt::format("the frame can exceed {} bytes", kMaxControllerFrame), i);
    const char c = text[i];
    if (c == '\\') {
      add_literal(escape(text, i));
    } else if (c == '{') {
      const std::size_t close = text.find('}', i);
      const std::size_t open = text.find('{', i + 1);
      if (close == std::string_view::npos || (open != std::string_view::npos && open < close))
        refuse("'{' without its '}'", i);
      const FrameStep step = compile_field(text.substr(i + 1, close - i - 1), i, platform);
      program.max_length_ += field_bytes(step);
      program.steps_.push_back(step);
      ++fields;
      i = close + 1;
    } else if (c == '}') {
      refuse("'}' without its '{' (a literal brace is \\})", i);
    } else {
      add_literal(static_cast<std::uint8_t>(c));
      ++i;
    }
  }
  if (fields == 0)
    refuse("no field: the frame would say the same forever (e.g. {leg1:0:4095})", text.size());
  if (program.max_length_ > kMaxControllerFrame)
    refuse(
        fmt::format("the frame can exceed {} bytes ({})", kMaxControllerFrame, program.max_length_),
        text.size());
  return program;
}

std::vector<std::uint8_t> literal_frame(std::string_view text) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '\\') {
      bytes.push_back(escape(text, i));
    } else if (text[i] == '{' || text[i] == '}') {
      refuse("a start or stop frame takes no field", i);
    } else {
      bytes.push_back(static_cast<std::uint8_t>(text[i++]));
    }
  }
  if (bytes.size() > kMaxControllerFrame)
    refuse(fmt::format("the frame exceeds {} bytes", kMaxControllerFrame), text.size());
  return bytes;
}

std::size_t FrameProgram::format(const native::OutputPacket& packet, std::uint32_t sequence,
                                 std::span<std::uint8_t, kMaxControllerFrame> out) const noexcept {
  std::size_t n = 0;
  for (const FrameStep& s : steps_) {
    if (s.literal) {
      std::memcpy(out.data() + n, literals_.data() + s.offset, s.length);
      n += s.length;
      continue;
    }
    const std::int64_t v = field_integer(s, packet, sequence);
    const EncodingInfo& e = info(s.encoding);
    if (e.bytes == 0) {
      char* first = reinterpret_cast<char*>(out.data() + n);
      const auto r = std::to_chars(first, reinterpret_cast<char*>(out.data() + out.size()), v);
      n += static_cast<std::size_t>(r.ptr - first);
      continue;
    }
    const auto bits = static_cast<std::uint64_t>(v);  // two's complement for a signed field
    for (int b = 0; b < e.bytes; ++b) {
      const int shift = 8 * (e.big_endian ? e.bytes - 1 - b : b);
      out[n++] = static_cast<std::uint8_t>((bits >> shift) & 0xffu);
    }
  }
  return n;
}

namespace {

// Each from its firmware's or its author's published source (docs/controller-output.md names
// them).
constexpr std::array<ControllerPreset, 3> kPresets{{
    {"smc3", "[A{leg1:0:1023:u16be}][B{leg2:0:1023:u16be}][C{leg3:0:1023:u16be}]", "", "", 500000,
     "SMC3 (Arduino, 3 motors): [A hi lo][B hi lo][C hi lo], legs 1-3 as 0..1023 big-endian"},
    {"flypt-hub",
     "\\xFF\\xFFF1{leg1:0:65535:u16be}2{leg2:0:65535:u16be}3{leg3:0:65535:u16be}"
     "4{leg4:0:65535:u16be}5{leg5:0:65535:u16be}6{leg6:0:65535:u16be}!",
     "\\xFF\\xFFS", "\\xFF\\xFFE", 115200,
     "FlyPT Mover binary hexapod frame (Gabe-H/Simulator-Controller): six legs as 0..65535"},
    {"vr-head-pose",
     "MPVR {seq} {t*1000} {x*1000000} {y*1000000} {z*1000000} {roll*1000000} {pitch*1000000} "
     "{yaw*1000000} {state}\\n",
     "", "", 115200,
     "the pose at the driver's head for VR motion compensation: um and urad, text, one line"},
}};

}  // namespace

std::span<const ControllerPreset> controller_presets() noexcept { return kPresets; }

const ControllerPreset* find_controller_preset(std::string_view name) noexcept {
  for (const ControllerPreset& p : kPresets)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace mpcue
