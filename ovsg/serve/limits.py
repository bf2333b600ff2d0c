"""The server's limits, apart from the app so that ``ovsg --help`` does not import FastAPI."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ServerLimits:
    #: Seconds a query may take, waiting included, before the client gets 504.
    query_seconds: float = 10.0
    #: Largest scene upload (bytes of JSON).
    upload_bytes: int = 5_000_000
