#pragma once
/// \file
/// Content hashes used to tell whether a saved artefact (a table file, a model file) still
/// matches the input it was made from. Not a cryptographic hash: it detects change, not attack.

#include <cstdint>
#include <string>
#include <string_view>

namespace pourplan {

/// 64-bit FNV-1a of `bytes`.
std::uint64_t Fnv1a64(std::string_view bytes);

/// 16 lower-case hex digits of `value`.
std::string ToHex(std::uint64_t value);

/// Appends `value` to `out` with 17 significant digits so that equal doubles give equal text.
void AppendCanonical(std::string& out, double value);

}  // namespace pourplan
