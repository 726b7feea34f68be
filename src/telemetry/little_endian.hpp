#pragma once
// Little-endian field access at explicit byte offsets: every wire format here is read and written
// byte by byte (no struct punning, no alignment or padding assumptions, any host byte order).
// The caller has checked the packet size; these do not check bounds.

#include <bit>
#include <cstddef>
#include <cstdint>

namespace mpcue::detail {

inline std::uint16_t read_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t read_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::uint64_t read_u64(const std::uint8_t* p) noexcept {
  return static_cast<std::uint64_t>(read_u32(p)) |
         (static_cast<std::uint64_t>(read_u32(p + 4)) << 32);
}
inline std::int32_t read_i32(const std::uint8_t* p) noexcept {
  return std::bit_cast<std::int32_t>(read_u32(p));
}
inline float read_f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(read_u32(p)); }
inline double read_f64(const std::uint8_t* p) noexcept {
  return std::bit_cast<double>(read_u64(p));
}

inline void write_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void write_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void write_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void write_f64(std::uint8_t* p, double v) noexcept {
  write_u64(p, std::bit_cast<std::uint64_t>(v));
}

}  // namespace mpcue::detail
