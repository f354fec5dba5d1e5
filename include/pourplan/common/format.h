#pragma once
/// \file
/// Numbers in messages: six significant digits, no trailing zeros ("0.08", "603.186", "-1").

#include <sstream>
#include <string>

namespace pourplan {

inline std::string FormatNumber(double value) {
  std::ostringstream ss;
  ss.precision(6);
  ss << value;
  return ss.str();
}

}  // namespace pourplan
