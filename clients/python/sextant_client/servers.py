"""Several sextantd addresses, of which one serves: the leader of an active/standby group that
shares one journal. The Python twin of clients/common/server_set.h; the same rules:

- "hostA:50051,hostB:50051" (or a list): one channel per address, each made as a single
  address's is (TLS with that host's name unless tls_server_name is given, the bearer token).
- The server to call is the first, in list order from the current one, whose health service
  (grpc.health.v1) answers SERVING for "sextant.v1.Sextant" (a standby, or a server still
  replaying its journal, answers NOT_SERVING).
- A call that fails because its server does not serve (UNAVAILABLE: no connection, a standby;
  CANCELLED: shutting down; DEADLINE_EXCEEDED: hung) moves on: first to the address a standby
  names in its `sextant-leader` trailing metadata (only when it is one of the given addresses:
  the token goes to every address, and a server must not send it elsewhere), else to the next
  that answers SERVING.
- One address: used as it is, no health probe, never moved.

Not gRPC's round_robin with client-side health checks: its target takes address literals only,
one channel checks every backend's certificate against one name, and it cannot follow the
leader hint.
"""

from __future__ import annotations

import threading
import time
from dataclasses import replace
from typing import List, Optional, Sequence, Tuple, Union

import grpc

from .config import Settings, make_channel
from .errors import ConfigurationError

__all__ = ["LEADER_KEY", "SERVICE_NAME", "parse_servers", "Servers"]

#: The trailing metadata key in which a standby names the leader ("HOST:PORT").
LEADER_KEY = "sextant-leader"
#: The service whose health says whether a sextantd serves.
SERVICE_NAME = "sextant.v1.Sextant"

# Failures that say the server does not serve (another address may).
NOT_SERVING_CODES = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED,
                     grpc.StatusCode.DEADLINE_EXCEEDED)

# HealthCheckRequest{service: "sextant.v1.Sextant"} encoded by hand (field 1, a string): the
# health proto is not part of this package's generated stubs.
_HEALTH_REQUEST = b"\x0a" + bytes([len(SERVICE_NAME)]) + SERVICE_NAME.encode()
_SERVING = b"\x08\x01"  # HealthCheckResponse{status: SERVING}


def parse_servers(servers: Union[str, Sequence[str]], what: str = "server") -> List[str]:
    """"a:1, b:2" or ["a:1", "b:2"] -> ["a:1", "b:2"]. ConfigurationError naming the entry
    (1-based) when one is empty, has no port, or repeats an earlier one."""
    parts = servers.split(",") if isinstance(servers, str) else list(servers)
    shown = servers if isinstance(servers, str) else ",".join(parts)
    out: List[str] = []
    for n, part in enumerate(parts, 1):
        address = part.strip()
        where = f"{what} '{shown}': address {n}"
        if not address:
            raise ConfigurationError(f"{where} is empty")
        if ":" not in address:
            raise ConfigurationError(f"{where} ('{address}') has no port: write HOST:PORT")
        if address in out:
            raise ConfigurationError(f"{where} ('{address}') is given twice")
        out.append(address)
    return out


def probe(channel: grpc.Channel, timeout: float) -> bool:
    """True when the server on `channel` answers health SERVING for sextant.v1.Sextant."""
    check = channel.unary_unary("/grpc.health.v1.Health/Check")
    try:
        return bool(check(_HEALTH_REQUEST, timeout=timeout) == _SERVING)
    except grpc.RpcError:
        return False


class Servers:
    """One channel per address; which one to call now (see the module's docstring).
    Thread-safe."""

    def __init__(self, addresses: Sequence[str], channels: Sequence[grpc.Channel],
                 probe_timeout: float = 1.5) -> None:
        self.addresses = list(addresses)
        self.channels = list(channels)
        self.probe_timeout = probe_timeout
        self._lock = threading.Lock()
        self._current = 0
        self._known_serving = len(self.addresses) == 1  # one: nothing to choose
        self._hint: Optional[int] = None

    @classmethod
    def from_settings(cls, settings: Settings,
                      options: Sequence[Tuple[str, object]] = ()) -> "Servers":
        addresses = parse_servers(settings.server)
        return cls(addresses, [make_channel(replace(settings, server=a), options)
                               for a in addresses])

    @classmethod
    def of_channel(cls, channel: grpc.Channel, address: str = "") -> "Servers":
        return cls([address or "the channel's server"], [channel])

    def __len__(self) -> int:
        return len(self.addresses)

    @property
    def current(self) -> int:
        return self._current

    @property
    def channel(self) -> grpc.Channel:
        return self.channels[self._current]

    @property
    def address(self) -> str:
        return self.addresses[self._current]

    def _first_serving(self, first: int, skip: Optional[int]) -> Optional[int]:
        n = len(self.addresses)
        for k in range(n):
            i = (first + k) % n
            if i != skip and probe(self.channels[i], self.probe_timeout):
                return i
        return None

    def choose(self) -> None:
        """Makes sure the current server is one known to serve (probing when not known); keeps
        the current one when none answers SERVING (its call fails and is retried)."""
        with self._lock:
            if self._known_serving:
                return
            first = self._hint if self._hint is not None else self._current
            self._hint = None
            serving = self._first_serving(first, None)
            if serving is not None:
                self._current, self._known_serving = serving, True

    def move_on(self, error: grpc.RpcError) -> bool:
        """Told a call on the current server failed with `error`: True when it moved to another
        server that serves (call again at once), False otherwise (wait, then choose())."""
        code = error.code() if hasattr(error, "code") else None
        if len(self.addresses) < 2 or code not in NOT_SERVING_CODES:
            return False
        with self._lock:
            hint = None
            trailing = error.trailing_metadata() if hasattr(error, "trailing_metadata") else None
            for key, value in trailing or ():
                if key == LEADER_KEY:
                    leader = value.decode() if isinstance(value, bytes) else str(value)
                    if leader.strip() in self.addresses:
                        i = self.addresses.index(leader.strip())
                        hint = i if i != self._current else None
            self._known_serving = False
            serving = self._first_serving(hint if hint is not None else self._current + 1,
                                          self._current)
            if serving is None:
                self._hint = hint
                return False
            self._current, self._known_serving = serving, True
            return True

    def wait(self, seconds: float) -> bool:
        """Sleeps up to `seconds`, cut short when another server than the current one (whose
        call just failed) answers SERVING: it becomes the current one (True). A retry's backoff
        so ends as soon as a standby has taken over. One address: a plain sleep."""
        deadline = time.monotonic() + seconds
        if len(self.addresses) < 2:
            time.sleep(seconds)
            return False
        while True:
            with self._lock:
                first = self._hint if self._hint is not None else self._current + 1
                serving = self._first_serving(first, self._current)
                if serving is not None:
                    self._current, self._known_serving, self._hint = serving, True, None
                    return True
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            time.sleep(min(0.1, left))

    def close(self) -> None:
        for c in self.channels:
            c.close()
