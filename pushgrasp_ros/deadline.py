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


class Progress:
    """What a request has done so far, for an action's feedback: written by the planning thread at its
    check points, read by another (each field is one attribute write, whole when read).

    ``stage``: the stage running (a :data:`~pushgrasp_ros.planning.planner.STAGES` name);
    ``checked``: candidates taken up for their full checks (each as it starts; those a move screens
    out before their IK too), over every plan of the request;
    ``best``: the best success estimate of a whole plan found so far (0: none yet).
    """

    def __init__(self) -> None:
        self.stage, self.checked, self.best = "search", 0, 0.0


class Deadline:
    def __init__(self, at: float = math.inf, cancel: threading.Event | None = None, budget: float | None = None, progress: Progress | None = None):
        """``at``: a ``time.perf_counter()`` time; ``budget``: the seconds it stands for (for messages);
        ``cancel``: anything with ``is_set()`` (and an optional ``reason``, the message once set);
        ``progress``: where the request's stages report what they do (``None``: nowhere)."""
        self.at = float(at)
        self.cancel = cancel
        self.budget = budget
        self.progress = progress

    @classmethod
    def after(cls, seconds: float, cancel: threading.Event | None = None, start: float | None = None, progress: Progress | None = None) -> Deadline:
        """``seconds`` after ``start`` (``time.perf_counter()``; default now)."""
        t0 = time.perf_counter() if start is None else start
        return cls(t0 + seconds, cancel, budget=seconds, progress=progress)

    def at_stage(self, name: str) -> None:
        """Report that the request is in stage ``name`` now."""
        if self.progress is not None:
            self.progress.stage = name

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
            return getattr(self.cancel, "reason", None) or "planning stopped: the node is shutting down"
        return f"time budget {self.budget:g} s spent" if self.budget is not None else "deadline passed"

    def check(self, where: str) -> None:
        """Raise :class:`DeadlinePassed` ("<why> <where>") once the deadline has passed."""
        if self.passed():
            raise DeadlinePassed(f"{self.why()} {where}")
