#include "pourplan/common/hash.h"

#include <cstdio>

namespace pourplan {

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string ToHex(std::uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

void AppendCanonical(std::string& out, double value) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g;", value);
  out += buf;
}

}  // namespace pourplan
