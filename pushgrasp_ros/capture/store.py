"""Capture regions in memory, on disk, and being computed in the background.

One worker thread computes the regions that are missing, one at a time, in
order of priority (a waiting request before a catalog warm-up); the compiled
kernel it runs releases the GIL and uses every core, at a lower OS priority
(nice) where no request waits for the region yet, so that plans keep their
core. A caller waits for the regions it needs until its own deadline and no
longer: what is not ready by then is named in :class:`RegionsNotReady`, and
its computation goes on, so the next request finds it in memory (and every
later process on disk).
"""

from __future__ import annotations

import heapq
import itertools
import logging
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

from pushgrasp_ros.capture.cache import default_cache_dir, get_capture_region, region_key, region_path
from pushgrasp_ros.capture.compute import likely_empty
from pushgrasp_ros.capture.region import CaptureRegion, GridOptions, ParameterBounds
from pushgrasp_ros.deadline import Deadline
from pushgrasp_ros.hand import metres
from pushgrasp_ros.hand.barrett import BarrettHandGeometry
from pushgrasp_ros.objects import ObjectSpec

log = logging.getLogger(__name__)

#: Priorities: smaller runs first.  ``AHEAD``: the apertures a progressive request may need later,
#: computed while its search runs on the first ones.
REQUEST, AHEAD, WARM = 0, 1, 2
#: How much nicer (Linux nice value) the threads are that compute a region nobody waits for yet
#: (``AHEAD``, ``WARM``): they take every core a plan leaves idle, and yield to the plan.
BACKGROUND_NICENESS = 10


class RegionsNotReady(RuntimeError):
    """Some regions were not ready by the deadline: ``missing`` lists ``(spec, aperture)``."""

    def __init__(self, missing: list[tuple[ObjectSpec, float]], ready: int, message: str | None = None):
        self.missing = missing
        self.ready = ready
        names = sorted({o.spec_string() for o, _ in missing})
        aps = ", ".join(metres(a) for _, a in missing)
        super().__init__(
            message
            or f"capture regions of {', '.join(names)} not ready within the time budget: "
            f"{len(missing)} of {len(missing) + ready} apertures missing ({aps} m); "
            "they are being computed in the background and cached for the next request"
        )


@dataclass
class _Job:
    key: tuple[ObjectSpec, float]
    done: threading.Event = field(default_factory=threading.Event)
    region: CaptureRegion | None = None
    error: BaseException | None = None
    priority: int = WARM
    seconds: float = 0.0
    loaded: bool = False
    started: bool = False  # a worker has taken it (a job queued again at a higher priority runs once)


class RegionStore:
    """Thread-safe capture-region provider with background workers.

    One worker computes the queued regions one at a time, most urgent first.  A request's own
    region (``REQUEST``) never waits behind a region nobody waits for (``AHEAD``, ``WARM``) that
    the worker has already begun: a second worker takes ``REQUEST`` jobs alone, beside it, and the
    background one, at its nicer OS priority, yields the cores; no background job starts while a
    request's is computed.  (Before, a never-seen box asked for right after another waited for the
    other's spare apertures: up to 0.8 s of a 1.8 s answer.)
    """

    def __init__(
        self,
        bounds: ParameterBounds | None = None,
        grid: GridOptions | None = None,
        hand: BarrettHandGeometry | None = None,
        cache_dir: Path | str | None = None,
        workers: int | None = None,
        on_done=None,
        progress_factory=None,
    ):
        """``on_done(job_summary: dict)``: called by the worker after each region (e.g. to log progress);
        ``progress_factory(total)``: a progress bar for regions computed in the caller's thread."""
        self.progress_factory = progress_factory
        #: Regions kept in memory (each about 0.1-0.2 MB); older ones are reloaded from disk when needed.
        self.max_regions = 200
        self.bounds = bounds or ParameterBounds()
        self.grid = grid or GridOptions()
        self.hand = hand or BarrettHandGeometry()
        self.cache_dir = cache_dir
        self.workers = workers
        self.on_done = on_done
        self._jobs: OrderedDict[tuple[ObjectSpec, float], _Job] = OrderedDict()  # least recently used first
        self._queue: list[tuple[int, int, tuple[ObjectSpec, float]]] = []
        self._seq = itertools.count()
        self._cv = threading.Condition()
        self._threads: list[threading.Thread] = []
        self._requests_running = 0  # regions a request waits for, being computed now
        self._closed = False

    # ------------------------------------------------------------------
    def _get_now(self, key) -> CaptureRegion:
        region, _ = get_capture_region(
            key[0], key[1], bounds=self.bounds, grid=self.grid, hand=self.hand, cache_dir=self.cache_dir, workers=self.workers,
            progress_factory=self.progress_factory,
        )  # fmt: skip
        return region

    def _takes_top(self, urgent: bool) -> bool:
        """Whether a worker takes the queue's first job now: a request's job, either worker; a background
        one, the general worker, and only while no request's region is being computed (its threads
        would take a tenth of the cores even at their nicer priority)."""
        if not self._queue:
            return False
        if self._queue[0][0] <= REQUEST:
            return True
        return not urgent and self._requests_running == 0

    def _run(self, urgent: bool = False) -> None:
        """The worker's loop; ``urgent``: take ``REQUEST`` jobs only (the second worker)."""
        while True:
            with self._cv:
                while not self._closed and not self._takes_top(urgent):
                    self._cv.wait()
                if self._closed:
                    return
                _, _, key = heapq.heappop(self._queue)
                job = self._jobs.get(key)
                if job is None or job.done.is_set() or job.started:
                    continue  # queued twice (priority raised): taken already, maybe done and forgotten since
                job.started = True
                request = job.priority <= REQUEST
                self._requests_running += request
            t = time.perf_counter()
            niceness = 0 if request else BACKGROUND_NICENESS
            try:
                job.region, job.loaded = get_capture_region(
                    key[0], key[1], bounds=self.bounds, grid=self.grid, hand=self.hand, cache_dir=self.cache_dir, workers=self.workers, niceness=niceness
                )
            except BaseException as exc:  # noqa: BLE001 - handed to whoever waits for it
                job.error = exc
            job.seconds = time.perf_counter() - t
            job.done.set()
            if request:
                with self._cv:
                    self._requests_running -= 1
                    self._cv.notify_all()  # the background work may go on
            if self.on_done is not None:
                try:
                    self.on_done(self.summary(job))
                except Exception:  # noqa: BLE001 - progress reporting must not stop the worker
                    log.exception("region progress callback failed")

    def summary(self, job: _Job | None = None) -> dict:
        with self._cv:
            done = sum(j.done.is_set() for j in self._jobs.values())
            total = len(self._jobs)
        out = {"done": done, "total": total}
        if job is not None:
            out.update(object=job.key[0].spec_string(), aperture=job.key[1], seconds=job.seconds, loaded=job.loaded, error=None if job.error is None else str(job.error))
        return out

    def submit(self, obj: ObjectSpec, apertures, priority: int = REQUEST) -> list[_Job]:
        """Queue the regions that are neither ready nor queued at this priority; returns their jobs."""
        jobs = []
        with self._cv:
            if self._closed:
                raise RuntimeError("region store is shut down")
            if not self._threads:
                for urgent, name in ((False, "pushgrasp_regions"), (True, "pushgrasp_regions_urgent")):
                    self._threads.append(threading.Thread(target=self._run, args=(urgent,), name=name, daemon=True))
                    self._threads[-1].start()
            queued = False
            for a in apertures:
                key = (obj, float(a))
                job = self._jobs.get(key)
                if job is None or (job.done.is_set() and job.error is not None):  # new, or failed before: (re)try
                    job = self._jobs[key] = _Job(key, priority=priority)
                    heapq.heappush(self._queue, (priority, next(self._seq), key))
                    queued = True
                    self._evict()
                elif not job.done.is_set() and priority < job.priority:
                    job.priority = priority
                    heapq.heappush(self._queue, (priority, next(self._seq), key))
                    queued = True
                self._jobs.move_to_end(key)
                jobs.append(job)
            if queued:  # a request whose regions are all in memory wakes no worker (a GIL hand-over a plan)
                self._cv.notify_all()  # both: the urgent worker takes a request's job when the other is busy
        return jobs

    def regions(self, obj: ObjectSpec, apertures, deadline: Deadline | None = None) -> dict[float, CaptureRegion]:
        """The regions of ``obj`` at ``apertures``, waiting until ``deadline``.

        ``deadline=None`` computes in the calling thread what is missing (the
        command line, with no budget).  Raises :class:`RegionsNotReady`, or the
        computation's own error (e.g. ``ValueError`` for a bad aperture).
        """
        if deadline is None:
            out = {}
            for a in apertures:
                key = (obj, float(a))
                with self._cv:
                    job = self._jobs.get(key)
                if job is not None and job.done.is_set() and job.region is not None:
                    out[float(a)] = job.region
                    continue
                if job is not None and not job.done.is_set():
                    job.done.wait()
                    if job.error is not None:
                        raise job.error
                    out[float(a)] = job.region
                    continue
                region = self._get_now(key)
                with self._cv:
                    j = self._jobs.setdefault(key, _Job(key))
                    j.region, j.loaded = region, True
                    j.done.set()
                    self._jobs.move_to_end(key)
                    self._evict()
                out[float(a)] = region
            return out
        dl = deadline
        jobs = self.submit(obj, apertures, REQUEST)
        for job in jobs:
            # Wait in short slices, so that a cancelled request stops waiting at once.
            while not job.done.is_set() and dl.left() > 0:
                job.done.wait(min(dl.left(), 0.05))
            if not job.done.is_set():
                break
        missing = [j.key for j in jobs if not j.done.is_set()]
        if missing:
            raise RegionsNotReady(missing, len(jobs) - len(missing))
        for j in jobs:
            if j.error is not None:
                raise j.error
        return {j.key[1]: j.region for j in jobs}

    def _evict(self) -> None:
        """Forget the least recently used finished regions beyond ``max_regions`` (the disk cache keeps them)."""
        extra = len(self._jobs) - self.max_regions
        if extra <= 0:
            return
        for key in [k for k, j in self._jobs.items() if j.done.is_set()][:extra]:
            del self._jobs[key]

    def likely_empty(self, obj: ObjectSpec, aperture: float, probe: bool = True) -> bool:
        """Whether the region at ``aperture`` probably captures nothing (:func:`~pushgrasp_ros.capture.compute.likely_empty`;
        a region at hand answers for itself)."""
        with self._cv:
            job = self._jobs.get((obj, float(aperture)))
        if job is not None and job.done.is_set() and job.error is None and job.region is not None:
            return not job.region.valid.any()
        return likely_empty(obj, float(aperture), bounds=self.bounds, grid=self.grid, hand=self.hand, workers=self.workers, probe=probe)

    def at_hand(self, obj: ObjectSpec, aperture: float) -> bool:
        """Whether the region is in memory or in the disk cache (a load, not a computation)."""
        with self._cv:
            job = self._jobs.get((obj, float(aperture)))
            if job is not None and job.done.is_set() and job.error is None:
                return True
        key, _ = region_key(obj, float(aperture), self.bounds, self.grid, self.hand)
        return region_path(Path(self.cache_dir) if self.cache_dir else default_cache_dir(), obj, float(aperture), key).exists()

    def known_specs(self) -> list[ObjectSpec]:
        """Objects whose regions this store has computed or loaded (for near-duplicate matching)."""
        with self._cv:
            return sorted({k[0] for k, j in self._jobs.items() if j.done.is_set() and j.error is None}, key=lambda s: s.spec_string())

    def idle(self) -> bool:
        with self._cv:
            return all(j.done.is_set() for j in self._jobs.values())

    def wait_idle(self, timeout: float | None = None) -> bool:
        t_end = None if timeout is None else time.perf_counter() + timeout
        with self._cv:
            jobs = list(self._jobs.values())
        for j in jobs:
            left = None if t_end is None else max(0.0, t_end - time.perf_counter())
            if not j.done.wait(left):
                return False
        return True

    def close(self) -> None:
        with self._cv:
            self._closed = True
            self._cv.notify_all()
