#include "stn/time.h"

#include <string>

namespace sextant::stn {

std::string TimeToString(Time t) {
  if (t >= kInfinity) return "inf";
  if (t <= -kInfinity) return "-inf";
  return std::to_string(t);
}

}  // namespace sextant::stn
