// Byte-level helpers for tests that build or damage .rstrat files by hand (the loader tests
// and the .rstrat fuzzer): a CRC-32 written independently of the runtime's, little-endian
// integers, and the 24-byte header (magic, format version, CRC-32 and length of the payload).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rsc/strategy_table.hpp"

namespace rsc::test {

/// CRC-32 as zlib computes it (table-driven; the runtime's is bitwise).
inline std::uint32_t crc32_ref(std::string_view s) {
  static const std::vector<std::uint32_t> table = [] {
    std::vector<std::uint32_t> t(256);
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
  return ~c;
}

/// Appends the `bytes` low bytes of `v`, least significant first.
inline void put_le(std::string& s, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

/// The .rstrat magic.
inline constexpr std::string_view kRstratMagic{"\x89RSTRAT\n", 8};

/// A file of `payload` with a valid header, so that a loader gets past the checksum.
inline std::string with_header(std::string_view payload) {
  std::string bytes(kRstratMagic);
  put_le(bytes, rt::kFormatVersion, 4);
  put_le(bytes, crc32_ref(payload), 4);
  put_le(bytes, payload.size(), 8);
  bytes.append(payload);
  return bytes;
}

}  // namespace rsc::test
