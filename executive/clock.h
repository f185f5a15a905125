#ifndef SEXTANT_EXECUTIVE_CLOCK_H_
#define SEXTANT_EXECUTIVE_CLOCK_H_

// Where ticks come from. Decisions are driven by ticks, never by reading wall time: a tick
// carries its index and its mission time (index * period, in STN time units), so the same
// ticks give the same decisions whether they come from a real clock or a simulated one.

#include <chrono>
#include <cstdint>

#include "stn/time.h"

namespace sextant::executive {

using stn::Time;

struct Tick {
  int64_t index = 0;
  Time now = 0;  // mission time of this tick, STN units from the origin
  // False: apply the queued observations and move now, decide nothing (a caller that must
  // apply a resource level reported with them before the next dispatch; it ticks again).
  bool decide = true;
};

class Clock {
 public:
  virtual ~Clock() = default;
  // Blocks (real clock) or not (simulated) until the next tick is due, and returns it.
  virtual Tick Next() = 0;
  virtual Time period() const = 0;
};

// Simulated time: every Next() is one period later, at once ("as fast as possible"). Stepping
// is the caller calling Next() when it wants the next tick.
class SimulatedClock : public Clock {
 public:
  // The first Next() returns tick 0 at `start`.
  explicit SimulatedClock(Time period = 1, Time start = 0) : period_(period), start_(start) {}
  Tick Next() override;
  Time period() const override { return period_; }

 private:
  Time period_;
  Time start_;
  int64_t next_index_ = 0;
};

// Real time: tick k is due at epoch + k * wall_period. Mission time still advances by exactly
// `period` per tick; a late wake-up delivers the overdue ticks one by one (none is skipped), so
// a slow host degrades latency, not decisions.
class RealTimeClock : public Clock {
 public:
  RealTimeClock(Time period, std::chrono::steady_clock::duration wall_period, Time start = 0);
  Tick Next() override;
  Time period() const override { return period_; }

 private:
  Time period_;
  std::chrono::steady_clock::duration wall_period_;
  Time start_;
  std::chrono::steady_clock::time_point epoch_;
  int64_t next_index_ = 0;
};

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_CLOCK_H_
