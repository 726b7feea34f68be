#pragma once
// Frames for motion controllers that do not read mpcue's output packet (docs/controller-output.md):
// hobby and small commercial controllers take actuator positions or a pose as a text or binary
// frame, the "interface output" strings SimTools and FlyPT Mover let users define. A template
// says what one frame holds:
//
//   A{leg1:0:4095}B{leg2:0:4095}C{leg3:0:4095}\n        text: decimal numbers between literals
//   \xFF\xFF{leg1:0:65535:u16be}{leg2:0:65535:u16be}!    binary: fixed-width fields between markers
//
// A field is {NAME:LO:HI[:ENCODING]} (the quantity's physical range mapped linearly onto the
// integers LO..HI, clamped) or {NAME*SCALE[:ENCODING]} (SCALE times the SI value, rounded and
// clamped to the encoding's range); seq and state take no range, t (the server's time) a scale. The
// template is compiled once, at set-up, into a fixed program that a bad template never reaches (one
// line naming the problem and its position); formatting a frame is then real-time: no allocation,
// no exceptions, no I/O, into a fixed buffer, every field inside its integer range whatever the
// packet holds.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mpcue/platform/platform_description.hpp"
#include "mpcue/telemetry/native_protocol.hpp"

namespace mpcue {

/// The longest frame a template may produce, bytes.
inline constexpr std::size_t kMaxControllerFrame = 256;

/// How a field's integer goes on the wire.
enum class FieldEncoding : std::uint8_t {
  kDecimal,  ///< ASCII decimal digits, '-' if negative, no padding
  kU8,
  kI8,
  kU16Le,
  kU16Be,
  kI16Le,
  kI16Be,
  kU32Le,
  kU32Be,
  kI32Le,
  kI32Be,
};

/// What a field carries (docs/controller-output.md, "Fields").
enum class FieldSource : std::uint8_t {
  kLegLength,     ///< leg1..leg6: the commanded leg length, range its stroke
  kAxisPosition,  ///< x y z roll pitch yaw: the pose at the head point, range the axis limits
  kAxisVelocity,  ///< vx vy vz vroll vpitch vyaw: range +-the axis' velocity limit
  kSequence,      ///< seq: frames formatted since start, wrapping at the encoding's width
  kState,         ///< state: the motion state's wire number (native::WireMotionState)
  kTime,          ///< t: the packet's server time, s (a scale only, e.g. {t*1000} in ms)
};

/// One compiled step: literal bytes or one field.
struct FrameStep {
  bool literal = false;
  std::uint16_t offset = 0, length = 0;  ///< literal: bytes of FrameProgram's literal pool
  FieldSource source = FieldSource::kAxisPosition;
  int index = 0;  ///< leg or axis number (0-based)
  FieldEncoding encoding = FieldEncoding::kDecimal;
  bool scaled = false;            ///< NAME*SCALE (else NAME:LO:HI, or a count)
  double scale = 1.0;             ///< NAME*SCALE
  double from_min = 0.0;          ///< NAME:LO:HI: the physical range ...
  double from_max = 1.0;          ///<
  std::int64_t lo = 0, hi = 1;    ///< ... onto LO..HI (LO > HI reverses the direction)
  std::int64_t min = 0, max = 0;  ///< the integers the field can take (inclusive)
};

/// A compiled template. Built by compile_frame_template; format() is real-time.
class FrameProgram {
 public:
  /// Formats one frame into `out` and returns its length (<= kMaxControllerFrame). Every field
  /// is inside [step.min, step.max]; a non-finite value is sent as the middle of its range.
  /// Real-time: no allocation, no exceptions.
  std::size_t format(const native::OutputPacket& packet, std::uint32_t sequence,
                     std::span<std::uint8_t, kMaxControllerFrame> out) const noexcept;

  [[nodiscard]] const std::vector<FrameStep>& steps() const noexcept { return steps_; }
  /// The most bytes a frame of this template takes.
  [[nodiscard]] std::size_t max_length() const noexcept { return max_length_; }

 private:
  friend FrameProgram compile_frame_template(std::string_view, const PlatformDescription&);
  std::vector<FrameStep> steps_;
  std::vector<std::uint8_t> literals_;
  std::size_t max_length_ = 0;
};

/// Compiles a template for `platform` (the leg strokes and axis limits the ranges come from).
/// Throws std::invalid_argument with one line naming the problem and its position (1-based
/// character) and field: an unknown escape or field, a leg field on a Cartesian platform, a
/// range that does not fit the encoding, a template with no field (it would repeat one frame
/// forever), a frame that can exceed kMaxControllerFrame bytes.
[[nodiscard]] FrameProgram compile_frame_template(std::string_view text,
                                                  const PlatformDescription& platform);

/// A literal frame (a start or stop string): the template's escapes, no fields. Throws
/// std::invalid_argument like compile_frame_template.
[[nodiscard]] std::vector<std::uint8_t> literal_frame(std::string_view text);

/// A frame format of a published controller (docs/controller-output.md, "Presets").
struct ControllerPreset {
  std::string_view name;
  std::string_view frame;  ///< template
  std::string_view start;  ///< sent once when the output opens ("" none)
  std::string_view stop;   ///< sent once when it closes ("" none)
  int baud = 115200;       ///< the firmware's serial speed
  std::string_view what;   ///< one line, for --help and the docs
};
[[nodiscard]] std::span<const ControllerPreset> controller_presets() noexcept;
/// nullptr if there is no preset of that name.
[[nodiscard]] const ControllerPreset* find_controller_preset(std::string_view name) noexcept;

}  // namespace mpcue
