"""A request's deadline: a point on the ``time.perf_counter()`` clock, and an optional cancel flag.

The one deadline type of the code base.  Every stage of a plan asks
``check()``, ``left()`` or ``passed()`` at its check points, so a request
stops at its time budget, or at once (at the next check point) when whoever
owns it sets the cancel event, e.g. a node that is shutting down.
"""

from __future__ import annotations

import math
import threading
import time


class DeadlinePassed(RuntimeError):
    """A :class:`Deadline` passed (or was cancelled) at a check point; the message says where."""


class Deadline:
    def __init__(self, at: float = math.inf, cancel: threading.Event | None = None, budget: float | None = None):
        """``at``: a ``time.perf_counter()`` time; ``budget``: the seconds it stands for (for messages)."""
        self.at = float(at)
        self.cancel = cancel
        self.budget = budget

    @classmethod
    def after(cls, seconds: float, cancel: threading.Event | None = None, start: float | None = None) -> Deadline:
        """``seconds`` after ``start`` (``time.perf_counter()``; default now)."""
        t0 = time.perf_counter() if start is None else start
        return cls(t0 + seconds, cancel, budget=seconds)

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

    def why(self) -> str:
        if self.cancelled:
            return "planning stopped: the node is shutting down"
        return f"time budget {self.budget:g} s spent" if self.budget is not None else "deadline passed"

    def check(self, where: str) -> None:
        """Raise :class:`DeadlinePassed` ("<why> <where>") once the deadline has passed."""
        if self.passed():
            raise DeadlinePassed(f"{self.why()} {where}")
