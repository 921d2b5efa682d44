"""A per-address lockout for researcher logins, so that the token cannot be guessed at speed.

Each failed attempt (a wrong token in the login form or in an ``Authorization: Bearer`` header) is
counted against the client address. After ``max_failures`` failures within ``window_seconds``, the
address is locked out for ``window_seconds``: every token from it, the right one too, is refused
with 429 until the lockout ends, and then the count starts again from zero.

The address is ``request.client.host``. Behind Caddy, uvicorn's ``--proxy-headers
--forwarded-allow-ips=<caddy>`` sets it from ``X-Forwarded-For`` for requests from the trusted proxy
only; the app never reads ``X-Forwarded-For`` itself, so a client cannot name another address to
lock it out, nor rotate forged addresses to escape its own lockout.

The counts live in the process. Each uvicorn worker counts on its own, so with W workers an address
gets at most W x ``max_failures`` guesses per window (a hard bound still), and a restart forgets
the counts.
"""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["LoginThrottle"]

# Past this many remembered addresses, the entries that no longer matter are dropped; what remains
# is bounded by the addresses that failed within the last window.
_PRUNE_ABOVE = 10_000


@dataclass
class _Address:
    failures: deque[float] = field(default_factory=deque)
    locked_until: float = 0.0


class LoginThrottle:
    """Failed researcher logins per client address, and the lockout that follows too many.

    Parameters
    ----------
    max_failures : int
        Failures within the window that lock the address out.
    window_seconds : float
        The window over which failures are counted, and the length of a lockout.
    clock : callable, optional
        Seconds on a monotonic clock (``time.monotonic``); tests pass a fake one.

    Notes
    -----
    Thread-safe (the researcher routes run in FastAPI's thread pool). Each call is O(max_failures).
    """

    def __init__(self, max_failures: int, window_seconds: float,
                 clock: Callable[[], float] = time.monotonic) -> None:
        if max_failures < 1 or window_seconds <= 0:
            raise ValueError("max_failures must be at least 1 and window_seconds positive")
        self.max_failures = max_failures
        self.window_seconds = window_seconds
        self._clock = clock
        self._lock = threading.Lock()
        self._addresses: dict[str, _Address] = {}

    def retry_after(self, address: str) -> int | None:
        """Whole seconds until ``address`` may try a token again, or None if it may now."""
        with self._lock:
            entry = self._addresses.get(address)
            if entry is None:
                return None
            remaining = entry.locked_until - self._clock()
            return math.ceil(remaining) if remaining > 0 else None

    def failed(self, address: str) -> None:
        """Count a wrong token from ``address``; the failure that reaches the limit locks it out."""
        with self._lock:
            now = self._clock()
            if len(self._addresses) > _PRUNE_ABOVE:
                self._prune(now)
            entry = self._addresses.setdefault(address, _Address())
            if entry.locked_until > now:
                return  # a locked address is refused before its token is looked at
            while entry.failures and entry.failures[0] <= now - self.window_seconds:
                entry.failures.popleft()
            entry.failures.append(now)
            if len(entry.failures) >= self.max_failures:
                entry.locked_until = now + self.window_seconds
                entry.failures.clear()

    def succeeded(self, address: str) -> None:
        """Forget the failures of ``address``: it has shown the right token."""
        with self._lock:
            self._addresses.pop(address, None)

    def _prune(self, now: float) -> None:
        horizon = now - self.window_seconds
        for address in [a for a, e in self._addresses.items()
                        if e.locked_until <= now and (not e.failures or e.failures[-1] <= horizon)]:
            del self._addresses[address]
