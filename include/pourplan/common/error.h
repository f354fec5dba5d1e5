#pragma once
/// \file
/// The three error tiers (STYLE.md, after Drake's policy):
///  1. a broken invariant is a bug: POURPLAN_DEMAND(cond) aborts with file and line;
///  2. bad input at an API boundary throws InputError, whose message names where the input came
///     from (file, line, field), what was expected and what was found; only apps/ catches it;
///  3. a numerical outcome (no convergence, a stall) is a status in a summary, never a throw.

#include <stdexcept>
#include <string>

namespace pourplan {

/// Bad input at an API boundary. The message is one line, ready to print to a user.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Prints "pourplan: invariant failed: COND at FILE:LINE" to stderr and aborts.
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);

}  // namespace pourplan

/// Aborts with file and line when `condition` is false. For invariants only, never for input.
#define POURPLAN_DEMAND(condition) \
  ((condition) ? static_cast<void>(0) : ::pourplan::DemandFailed(#condition, __FILE__, __LINE__))
