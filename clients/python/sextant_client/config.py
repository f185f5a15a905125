"""How sextant_client reaches sextantd: the same settings and environment variables as the
`sextant` CLI and `sextant-vehicle-sim` (clients/common/connection.h, docs/security.md).

    SEXTANT_SERVER           host:port of sextantd (default 127.0.0.1:50051)
    SEXTANT_TOKEN            the bearer token
    SEXTANT_TOKEN_FILE       a file whose first non-blank line is the token (safer)
    SEXTANT_CA_CERT          PEM file of the CA that signed the server's certificate: use TLS
    SEXTANT_TLS_SERVER_NAME  the name to verify in the certificate, when it is not the host of
                             the server address

Arguments given to connect() take precedence over the environment; a token given as an argument
(token= or token_file=) replaces both token variables. A token and a token file together are
refused, as in the CLI: which one was meant is not clear.
"""

from __future__ import annotations

import collections
import os
from dataclasses import dataclass, replace
from typing import Any, Mapping, Optional, Sequence, Tuple

import grpc

from .errors import ConfigurationError

__all__ = ["Settings", "DEFAULT_SERVER", "make_channel"]

DEFAULT_SERVER = "127.0.0.1:50051"


@dataclass(frozen=True)
class Settings:
    """Where and how to connect. Empty strings mean "not given"."""

    server: str = DEFAULT_SERVER
    token: str = ""
    token_file: str = ""
    ca_cert: str = ""
    tls_server_name: str = ""

    @classmethod
    def from_environment(cls, environ: Optional[Mapping[str, str]] = None) -> "Settings":
        """The defaults, overridden by the SEXTANT_* variables that are set and not empty."""
        env = os.environ if environ is None else environ
        return cls(server=env.get("SEXTANT_SERVER") or DEFAULT_SERVER,
                   token=env.get("SEXTANT_TOKEN") or "",
                   token_file=env.get("SEXTANT_TOKEN_FILE") or "",
                   ca_cert=env.get("SEXTANT_CA_CERT") or "",
                   tls_server_name=env.get("SEXTANT_TLS_SERVER_NAME") or "")

    @classmethod
    def resolve(cls, address: Optional[str] = None, *, token: Optional[str] = None,
                token_file: Optional[str] = None, ca_cert: Optional[str] = None,
                tls_server_name: Optional[str] = None,
                environ: Optional[Mapping[str, str]] = None) -> "Settings":
        """The environment's settings with the given arguments on top (None: not given)."""
        s = cls.from_environment(environ)
        if token is not None or token_file is not None:
            s = replace(s, token=token or "", token_file=token_file or "")
        return replace(s, server=address or s.server,
                       ca_cert=s.ca_cert if ca_cert is None else ca_cert,
                       tls_server_name=s.tls_server_name if tls_server_name is None else tls_server_name)

    @property
    def tls(self) -> bool:
        return bool(self.ca_cert)

    def resolve_token(self) -> str:
        """The token to send: `token`, else the first non-blank line of `token_file`, else "".
        Raises ConfigurationError naming the file (never the token)."""
        what = "token file (token_file / SEXTANT_TOKEN_FILE)"
        if self.token and self.token_file:
            raise ConfigurationError(
                "a token (token / SEXTANT_TOKEN) and a token file (token_file / "
                "SEXTANT_TOKEN_FILE) are both given; give one")
        if not self.token_file:
            return self.token
        text = _read(self.token_file, what)
        for line in text.decode("utf-8", errors="replace").splitlines():
            t = line.strip()
            if not t:
                continue
            if len(t.split()) > 1:
                # E.g. a line copied from the server's token file ("ROLE TOKEN"); never quoted.
                raise ConfigurationError(f"{what} '{self.token_file}': the first line holds more "
                                         "than one word; it must hold the token alone")
            return t
        raise ConfigurationError(f"{what} '{self.token_file}' is empty")

    def credentials(self) -> Optional[grpc.ChannelCredentials]:
        """TLS credentials trusting `ca_cert`, or None (plaintext)."""
        if not self.ca_cert:
            return None
        what = "CA certificate (ca_cert / SEXTANT_CA_CERT)"
        pem = _read(self.ca_cert, what)
        if b"-----BEGIN CERTIFICATE-----" not in pem:
            raise ConfigurationError(f"{what} '{self.ca_cert}' holds no PEM certificate")
        return grpc.ssl_channel_credentials(root_certificates=pem)


def _read(path: str, what: str) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise ConfigurationError(f"{what} '{path}': cannot read: {e.strerror}") from None


# Reconnect within about two seconds of a restarted server coming back. gRPC's defaults take
# 5-10 s here, more the longer the server was away: the reconnect backoff grows to two minutes,
# its minimum (min_reconnect_backoff) is 20 s, and the address is resolved again at most every
# 30 s.
_CHANNEL_OPTIONS = (("grpc.initial_reconnect_backoff_ms", 200),
                    ("grpc.min_reconnect_backoff_ms", 200),
                    ("grpc.max_reconnect_backoff_ms", 2000),
                    ("grpc.dns_min_time_between_resolutions_ms", 200))


# grpc has no type information here (Debian ships none): its classes are Any to mypy, which
# is told that this module subclasses them (pyproject.toml, disallow_subclassing_any).
class _CallDetails(collections.namedtuple(
        "_CallDetails", ("method", "timeout", "metadata", "credentials", "wait_for_ready",
                         "compression")), grpc.ClientCallDetails):
    pass


class _Bearer(grpc.UnaryUnaryClientInterceptor, grpc.UnaryStreamClientInterceptor):
    """Adds "authorization: Bearer TOKEN" to every call that has no authorization entry."""

    def __init__(self, token: str) -> None:
        self._entry = ("authorization", f"Bearer {token}")

    def _details(self, d: grpc.ClientCallDetails) -> grpc.ClientCallDetails:
        metadata = list(d.metadata or [])
        if not any(k == "authorization" for k, _ in metadata):
            metadata.append(self._entry)
        return _CallDetails(d.method, d.timeout, metadata, d.credentials,
                            getattr(d, "wait_for_ready", None), getattr(d, "compression", None))

    def intercept_unary_unary(self, continuation: Any, client_call_details: Any,
                              request: Any) -> Any:
        return continuation(self._details(client_call_details), request)

    def intercept_unary_stream(self, continuation: Any, client_call_details: Any,
                               request: Any) -> Any:
        return continuation(self._details(client_call_details), request)


def make_channel(settings: Settings,
                 options: Sequence[Tuple[str, object]] = ()) -> grpc.Channel:
    """A channel to settings.server: TLS when ca_cert is set, else plaintext; every call on it
    carries the bearer token when there is one (also calls made on the raw stub).
    Raises ConfigurationError."""
    token = settings.resolve_token()
    opts = list(_CHANNEL_OPTIONS) + list(options)
    creds = settings.credentials()
    if creds is not None:
        if settings.tls_server_name:
            opts.append(("grpc.ssl_target_name_override", settings.tls_server_name))
        channel = grpc.secure_channel(settings.server, creds, options=opts)
    else:
        channel = grpc.insecure_channel(settings.server, options=opts)
    return grpc.intercept_channel(channel, _Bearer(token)) if token else channel
