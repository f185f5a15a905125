#include "stn/time.h"

#include <string>

namespace sextant::stn {

std::string TimeToString(Time t) {
  if (t >= kInfinity) return "inf";
  if (t <= -kInfinity) return "-inf";
  return std::to_string(t);
}

std::string TimeFormat::BoundText(const std::string& to_name, const std::string& from_name,
                                  bool to_origin, bool from_origin, bool is_max,
                                  Time value) const {
  if (from_origin && !to_origin) {
    return to_name + (is_max ? " <= " : " >= ") + TimeText(value);
  }
  if (to_origin && !from_origin) {  // origin - from <= max: from >= -max
    return from_name + (is_max ? " >= " : " <= ") + TimeText(NegateTime(value));
  }
  return to_name + " - " + from_name + (is_max ? " <= " : " >= ") + DurationText(value);
}

std::string TimeFormat::RangeText(const std::string& to_name, const std::string& from_name,
                                  bool to_origin, bool from_origin, Time min, Time max) const {
  if (from_origin && !to_origin) {
    return to_name + " in [" + TimeText(min) + ", " + TimeText(max) + "]";
  }
  return to_name + " - " + from_name + " in [" + DurationText(min) + ", " + DurationText(max) +
         "]";
}

}  // namespace sextant::stn
