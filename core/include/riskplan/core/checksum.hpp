#pragma once
// Checksums of file payloads (cache files) and short content keys.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace riskplan {

/// 64-bit FNV-1a of the bytes of `data` (offset basis 14695981039346656037, prime 1099511628211).
/// Not cryptographic: it detects truncated or damaged files, not deliberate forgeries.
constexpr std::uint64_t fnv1a_64(std::string_view data) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : data) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

/// A 64-bit value as 16 lower-case hex digits.
inline std::string hex16(std::uint64_t value) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

}  // namespace riskplan
