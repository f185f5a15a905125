#include "executive/clock.h"

#include <thread>

namespace sextant::executive {

Tick SimulatedClock::Next() {
  Tick t{next_index_, start_ + next_index_ * period_};
  ++next_index_;
  return t;
}

RealTimeClock::RealTimeClock(Time period, std::chrono::steady_clock::duration wall_period,
                             Time start)
    : period_(period),
      wall_period_(wall_period),
      start_(start),
      epoch_(std::chrono::steady_clock::now()) {}

Tick RealTimeClock::Next() {
  const auto due = epoch_ + wall_period_ * next_index_;
  std::this_thread::sleep_until(due);
  Tick t{next_index_, start_ + next_index_ * period_};
  ++next_index_;
  return t;
}

}  // namespace sextant::executive
