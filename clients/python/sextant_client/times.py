"""Mission times as `datetime.timedelta`.

Every time in the API is a `google.protobuf.Duration` since the mission origin, every duration a
Duration, and "unbounded" (no deadline, no upper bound) is the field absent. In Python these are
a `timedelta` (from the origin) and `None`:

    >>> to_duration(timedelta(hours=3, minutes=30))
    seconds: 12600
    >>> from_duration(_)
    datetime.timedelta(seconds=12600)

timedelta holds microseconds; a Duration's nanoseconds below that are rounded to the nearest
microsecond (mission resolutions are far coarser: 1/1000 of a PDDL time unit by default).

Clock times ("11:30") are a label for people: `parse_time("11:30", "08:00")` is 3 h 30 min, and
`format_time(timedelta(hours=3, minutes=30), "08:00")` is "11:30" ("+3:30:00" for a mission
without a start clock time), as the CLI prints them.
"""

from __future__ import annotations

import re
from datetime import datetime, timedelta, timezone
from typing import Optional, Union

from google.protobuf import duration_pb2, timestamp_pb2
from google.protobuf.message import Message

__all__ = ["to_duration", "from_duration", "get_duration", "set_duration", "from_timestamp",
           "parse_time", "format_time", "format_duration", "TimeLike"]

_MICRO = timedelta(microseconds=1)

#: What the layer accepts wherever a time goes into a request: a timedelta since the mission
#: origin, a clock time "11:30" or an offset "+3:30:00" / "3h30m" (see parse_time), or None.
TimeLike = Union[timedelta, str, None]


def to_duration(value: timedelta) -> duration_pb2.Duration:
    """A Duration of exactly `value` (negative values too: the server refuses them, naming the
    field)."""
    if not isinstance(value, timedelta):
        raise TypeError(f"a time or duration is a datetime.timedelta, not {type(value).__name__}")
    micros = value // _MICRO
    sign = -1 if micros < 0 else 1
    seconds, rest = divmod(abs(micros), 1_000_000)
    return duration_pb2.Duration(seconds=sign * seconds, nanos=sign * rest * 1000)


def from_duration(d: duration_pb2.Duration) -> timedelta:
    """The timedelta of a Duration (nanoseconds rounded to the nearest microsecond)."""
    micros, rest = divmod(d.seconds * 1_000_000_000 + d.nanos, 1000)
    return timedelta(microseconds=micros + (1 if rest >= 500 else 0))


def get_duration(message: Message, field: str) -> Optional[timedelta]:
    """A Duration field of `message` as a timedelta, None when absent (unbounded / not set)."""
    return from_duration(getattr(message, field)) if message.HasField(field) else None


def set_duration(message: Message, field: str, value: Optional[timedelta]) -> None:
    """Sets a Duration field from a timedelta; None clears it (absent: unbounded / not set)."""
    if value is None:
        message.ClearField(field)
    else:
        getattr(message, field).CopyFrom(to_duration(value))


def from_timestamp(t: timestamp_pb2.Timestamp) -> datetime:
    """A Timestamp as an aware datetime in UTC."""
    return datetime.fromtimestamp(t.seconds, tz=timezone.utc) + timedelta(microseconds=t.nanos // 1000)


_CLOCK = re.compile(r"^(\d{1,2}):(\d{2})(?::(\d{2}(?:\.\d+)?))?$")
_OFFSET = re.compile(r"^\+(\d+):(\d{2}):(\d{2}(?:\.\d+)?)$")
_UNITS = re.compile(r"(\d+(?:\.\d+)?)([dhms])")
_UNIT_SECONDS = {"d": 86400, "h": 3600, "m": 60, "s": 1}


def _minutes_of(clock: str) -> int:
    m = _CLOCK.match(clock)
    if not m or m.group(3):
        raise ValueError(f"'{clock}' is not a start clock time HH:MM")
    return int(m.group(1)) * 60 + int(m.group(2))


def parse_time(text: str, start_clock_time: str = "") -> timedelta:
    """A time since the mission origin from text, as the CLI reads it:

    - "11:30" or "11:30:15": a clock time, for a mission whose origin is `start_clock_time`
      ("08:00" gives 3:30:00; hours up to 47 for missions past midnight);
    - "+3:30:00": an offset from the origin, as the server and CLI print it without a clock;
    - "3h30m", "90s", "1d2h": an offset from the origin.
    Raises ValueError.
    """
    t = text.strip()
    m = _OFFSET.match(t)
    if m:
        return timedelta(hours=int(m.group(1)), minutes=int(m.group(2)), seconds=float(m.group(3)))
    m = _CLOCK.match(t)
    if m:
        h, mi, s = int(m.group(1)), int(m.group(2)), float(m.group(3) or 0)
        if h > 47 or mi > 59 or s >= 60:
            raise ValueError(f"'{text}' is not a clock time HH:MM[:SS]")
        if not start_clock_time:
            raise ValueError(f"'{text}': the mission has no start clock time; give a time from "
                             "its origin, e.g. 3h30m or +3:30:00")
        offset = timedelta(hours=h, minutes=mi, seconds=s) - timedelta(minutes=_minutes_of(start_clock_time))
        if offset < timedelta(0):
            raise ValueError(f"'{text}' is before the mission start ({start_clock_time})")
        return offset
    if t and _UNITS.sub("", t) == "":
        return timedelta(seconds=sum(float(v) * _UNIT_SECONDS[u] for v, u in _UNITS.findall(t)))
    raise ValueError(f"'{text}' is not a time (a clock time 11:30, +3:30:00 or 3h30m)")


def format_time(value: Optional[timedelta], start_clock_time: str = "") -> str:
    """"11:30" (or "11:30:15") for a mission whose origin is `start_clock_time`, else the offset
    "+3:30:00"; "never" for None (an unbounded time: no deadline, no upper bound)."""
    if value is None:
        return "never"
    if start_clock_time:
        total = int((value + timedelta(minutes=_minutes_of(start_clock_time))).total_seconds() + 1e-9)
        h, rest = divmod(total, 3600)
        mi, s = divmod(rest, 60)
        return f"{h:02d}:{mi:02d}" if s == 0 else f"{h:02d}:{mi:02d}:{s:02d}"
    sign = "-" if value < timedelta(0) else "+"
    total = int(abs(value).total_seconds() + 1e-9)
    h, rest = divmod(total, 3600)
    mi, s = divmod(rest, 60)
    frac = abs(value).microseconds
    return f"{sign}{h}:{mi:02d}:{s:02d}" + (f".{frac:06d}".rstrip("0") if frac else "")


def format_duration(value: Optional[timedelta]) -> str:
    """"1h05m", "11m", "30s"; "inf" for None."""
    if value is None:
        return "inf"
    whole = round(value.total_seconds())
    h, rest = divmod(whole, 3600)
    mi, s = divmod(rest, 60)
    out = f"{h}h" if h else ""
    if mi or (h and s):
        out += f"{mi:02d}m" if h else f"{mi}m"
    if s or not out:
        out += f"{s}s"
    return out
