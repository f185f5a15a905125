"""Errors of sextant_client: one exception class per gRPC status code sextantd answers with.

    try:
        client.add_goal("auv-12h", "(sampled vent1)", window=(timedelta(minutes=-5), None))
    except sextant_client.InvalidArgument as e:
        e.code     # grpc.StatusCode.INVALID_ARGUMENT
        e.field    # "window.earliest"  (the request field the server names, else None)
        e.details  # "window.earliest: must not be negative"

Every class derives from SextantError; catch that for "anything the server refused". What the
codes mean is in the proto's header comment (docs/api.md).
"""

from __future__ import annotations

import re
from typing import Any, Optional

import grpc
from google.protobuf.descriptor import Descriptor, FieldDescriptor

__all__ = [
    "SextantError", "ConfigurationError", "InvalidArgument", "NotFound", "AlreadyExists",
    "AlreadyApplied", "FailedPrecondition", "OutOfRange", "ResourceExhausted", "Unavailable",
    "DeadlineExceeded", "Unauthenticated", "PermissionDenied", "Unimplemented", "Cancelled",
    "Internal", "error_from_rpc", "field_of",
]


class SextantError(Exception):
    """A call sextantd refused or that could not be made.

    Attributes:
        code: the grpc.StatusCode (None for ConfigurationError, raised before any call).
        details: the server's message, e.g. "observations[0].step: no step 7 in the plan".
        field: the field path the message starts with ("window.earliest",
            "observations[0].step", "mission_id"), None when it names none (a PDDL error names
            "domain.pddl:12:5" instead: that stays in details).
        request_id: the "sextant-request-id" the call carried (mutating calls), else None.
        attempts: how many times the call was made (retries on UNAVAILABLE included).
    """

    code: Optional[grpc.StatusCode] = None

    def __init__(self, details: str, *, code: Optional[grpc.StatusCode] = None,
                 field: Optional[str] = None, request_id: Optional[str] = None,
                 attempts: int = 1) -> None:
        super().__init__(details)
        if code is not None:
            self.code = code
        self.details = details
        self.field = field
        self.request_id = request_id
        self.attempts = attempts

    def __str__(self) -> str:
        return f"{self.code.name}: {self.details}" if self.code is not None else self.details


class ConfigurationError(SextantError, ValueError):
    """The connection settings are unusable (a token file or CA certificate that cannot be read,
    both a token and a token file): raised by connect(), before any call."""


class InvalidArgument(SextantError):
    """A malformed request: `field` names the field, or details the PDDL file:line:col."""
    code = grpc.StatusCode.INVALID_ARGUMENT


class NotFound(SextantError):
    """An unknown mission, goal or step id, or an unknown name in a goal literal."""
    code = grpc.StatusCode.NOT_FOUND


class AlreadyExists(SextantError):
    """The mission id is already taken."""
    code = grpc.StatusCode.ALREADY_EXISTS


class AlreadyApplied(AlreadyExists):
    """The server had already taken this request id: the input was NOT applied again. After a
    retry (`attempts` > 1) it means the earlier attempt, whose answer was lost, took it: the
    input is done, but its response is gone (read the outcome with list_goals / get_mission)."""


class FailedPrecondition(SextantError):
    """A refused goal (with its reason), a mission not in the right state (ended, completed, not
    on a simulated clock for advance_clock), or no plan for the problem."""
    code = grpc.StatusCode.FAILED_PRECONDITION


class OutOfRange(SextantError):
    """watch() from a sequence number the server no longer keeps (details name the oldest)."""
    code = grpc.StatusCode.OUT_OF_RANGE


class ResourceExhausted(SextantError):
    """A limit was reached (a watcher that fell behind is resumed by watch() itself)."""
    code = grpc.StatusCode.RESOURCE_EXHAUSTED


class Unavailable(SextantError):
    """The server cannot be reached or is shutting down, after every retry."""
    code = grpc.StatusCode.UNAVAILABLE


class DeadlineExceeded(SextantError):
    """No answer within the call's timeout, after every retry."""
    code = grpc.StatusCode.DEADLINE_EXCEEDED


class Unauthenticated(SextantError):
    """No bearer token, a malformed one, or one the server does not know."""
    code = grpc.StatusCode.UNAUTHENTICATED


class PermissionDenied(SextantError):
    """The token's role may not call this method (docs/security.md)."""
    code = grpc.StatusCode.PERMISSION_DENIED


class Unimplemented(SextantError):
    """A feature this server build does not provide."""
    code = grpc.StatusCode.UNIMPLEMENTED


class Cancelled(SextantError):
    code = grpc.StatusCode.CANCELLED


class Internal(SextantError):
    code = grpc.StatusCode.INTERNAL


_BY_CODE = {cls.code: cls for cls in [
    InvalidArgument, NotFound, AlreadyExists, FailedPrecondition, OutOfRange, ResourceExhausted,
    Unavailable, DeadlineExceeded, Unauthenticated, PermissionDenied, Unimplemented, Cancelled,
    Internal]}

# A leading field path: "window.earliest: ...", "observations[0].step: ...", optionally after
# "mission ID: " (how Watch prefixes its refusals) and with a position in the field's text
# ("literal:1:10: unknown object 'vent9'").
_FIELD = re.compile(r"^(?:mission \S+: )?"
                    r"([A-Za-z_]\w*(?:\[\d+\])?(?:\.[A-Za-z_]\w*(?:\[\d+\])?)*)(?::\d+){0,2}: ")
_PART = re.compile(r"^([A-Za-z_]\w*)(\[\d+\])?$")


def _is_path_of(path: str, descriptor: Descriptor) -> bool:
    d: Optional[Descriptor] = descriptor
    for part in path.split("."):
        m = _PART.match(part)
        if m is None or d is None:
            return False
        fd = d.fields_by_name.get(m.group(1))
        if fd is None or (m.group(2) and fd.label != FieldDescriptor.LABEL_REPEATED):
            return False
        d = fd.message_type
    return True


def field_of(details: str, request_descriptor: Optional[Descriptor] = None) -> Optional[str]:
    """The field path a server message starts with ("window.earliest: must not be negative"
    gives "window.earliest"). With the request's descriptor, only a path of that request counts
    (so that "refused: ..." is not taken for a field)."""
    m = _FIELD.match(details or "")
    if not m:
        return None
    path = m.group(1)
    if request_descriptor is not None and not _is_path_of(path, request_descriptor):
        return None
    return path


def _is_already_applied(details: str, request_id: Optional[str]) -> bool:
    return bool(request_id) and f"request id '{request_id}' was already applied" in details


def error_from_rpc(error: grpc.RpcError, request: Any = None, *, request_id: Optional[str] = None,
                   attempts: int = 1) -> SextantError:
    """The SextantError for a failed call (`error` as raised by a grpc stub; `request`, the
    request message, lets `field` be checked against its fields)."""
    code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
    details = (error.details() if hasattr(error, "details") else None) or str(error)
    descriptor = getattr(request, "DESCRIPTOR", None)
    cls = _BY_CODE.get(code, SextantError)
    if code == grpc.StatusCode.ALREADY_EXISTS and _is_already_applied(details, request_id):
        cls = AlreadyApplied
    return cls(details, code=code, field=field_of(details, descriptor), request_id=request_id,
               attempts=attempts)
