#ifndef SEXTANT_PLANNER_TIME_TEXT_H_
#define SEXTANT_PLANNER_TIME_TEXT_H_

// How times and durations are written for people, in every text Sextant produces (reasons,
// explanations, refusals, the CLI's tables): one way, so that an operator never meets raw
// ticks beside "11:30". A mission whose origin has a time of day prints clock times ("11:30",
// "11:30:15", "11:30:15.25"); one without prints the time since its origin ("+3:30:00"). When
// the world's unit of a PDDL time unit is unknown (offline planning), times are plain PDDL
// time units ("210", "12.5"), as in IPC plan files.

#include <cstdint>
#include <memory>
#include <string>

#include "stn/time.h"

namespace sextant::planner {

struct TimeText {
  stn::Time resolution = 1000;  // ticks per PDDL time unit
  int64_t unit_seconds = 0;     // seconds per PDDL time unit; 0: unknown (print PDDL units)
  int start_minutes = -1;       // the origin's time of day, minutes after midnight; -1: none
  // Added to a time before it is printed: a sub-plan planned from a cut (its times start there)
  // writes the mission's times. Durations are not shifted.
  stn::Time offset = 0;

  // A time since the origin: "11:30", "+3:30:00", "210"; "never" for +infinity.
  std::string Time(stn::Time ticks) const;
  // A length of time: "3h30m", "45s", "1.5s", "2h00m05s"; "210" (PDDL units) when unknown.
  std::string Duration(stn::Time ticks) const;
  // The same words for the STN's explanations (stn::Network::SetTimeFormat).
  std::shared_ptr<const stn::TimeFormat> Format() const;
  // Nanoseconds of the world per tick, as the fraction num / den (den = resolution).
  int64_t NanosPerUnit() const { return unit_seconds * 1'000'000'000; }
};

}  // namespace sextant::planner

#endif  // SEXTANT_PLANNER_TIME_TEXT_H_
