#pragma once
// Hand-built packets for the protocol tests: bytes placed at the offsets docs/protocol.md
// documents, written with memcpy on this little-endian host (independent of the library's
// byte-by-byte codec).

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace mpcue::test_packets {

static_assert(std::endian::native == std::endian::little, "the tests build packets natively");

struct Bytes {
  std::vector<std::uint8_t> data;
  explicit Bytes(std::size_t size) : data(size, 0) {}
  template <class T>
  Bytes& put(std::size_t offset, T value) {
    std::memcpy(data.data() + offset, &value, sizeof value);
    return *this;
  }
  Bytes& text(std::size_t offset, std::string_view s) {
    std::memcpy(data.data() + offset, s.data(), s.size());
    return *this;
  }
  template <class T>
  T get(std::size_t offset) const {
    T value;
    std::memcpy(&value, data.data() + offset, sizeof value);
    return value;
  }
};

}  // namespace mpcue::test_packets
