"""A request's deadline: a point on the ``time.perf_counter()`` clock, and an optional cancel flag.

Every stage of a plan asks ``left()`` or ``passed()`` at its check points, so
a request stops at its time budget, or at once (at the next check point) when
whoever owns it sets the cancel event, e.g. a node that is shutting down.
"""

from __future__ import annotations

import math
import threading
import time


class Deadline:
    def __init__(self, at: float = math.inf, cancel: threading.Event | None = None):
        self.at = float(at)
        self.cancel = cancel

    @classmethod
    def of(cls, value) -> Deadline:
        """``value`` as a Deadline (a float is a ``perf_counter`` time)."""
        return value if isinstance(value, Deadline) else cls(value)

    @property
    def cancelled(self) -> bool:
        return self.cancel is not None and self.cancel.is_set()

    def left(self) -> float:
        """Seconds left (0 once passed or cancelled)."""
        if self.cancelled:
            return 0.0
        return max(0.0, self.at - time.perf_counter())

    def passed(self) -> bool:
        return self.cancelled or time.perf_counter() > self.at

    def why(self, budget: float) -> str:
        return "planning stopped: the node is shutting down" if self.cancelled else f"time budget {budget} s spent"
