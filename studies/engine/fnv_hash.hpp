// FNV-1a, 64 bits, of a text: the study file's hash in cases.sqlite. Not cryptographic; it
// only tells a reader whether two runs read the same file. Hand-written (five lines) rather
// than a dependency on a crypto library for SHA-256.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace clutchopt::engine {

/// FNV-1a 64-bit hash of `text` as 16 lower-case hex digits.
inline std::string Fnv1a64Hex(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx", static_cast<unsigned long long>(hash));
  return digits;
}

}  // namespace clutchopt::engine
