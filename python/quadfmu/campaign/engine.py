"""Running a campaign on Dask distributed.

- By default an embedded ``LocalCluster`` sized to the machine (one single-threaded worker
  process per available core) is started and closed with the run; ``scheduler=ADDRESS``
  connects to an existing cluster instead (``dask scheduler``, ``dask worker``, or
  dask-jobqueue: docs/robustness.md). ``workers=0`` runs the batches in this process,
  without Dask (the sequential loop the benchmark compares with).
- Cases are batched into tasks (:func:`auto_batch_size`: at least 8 tasks per worker, at
  most 25 cases a task), so that the scheduler's cost per case stays small; a worker runs a
  batch with :func:`quadfmu.campaign.runners.run_batch`.
- Rows are written as each batch finishes (:class:`quadfmu.campaign.store.Store`), by this
  process only, so that workers need no shared file system. A rerun skips the cases already
  stored. A worker that dies mid-batch loses that batch, which Dask runs again elsewhere; a
  batch that keeps killing workers is split into single cases, and a case that kills its
  workers on its own (:data:`SINGLE_TRIES` times) is stored with outcome ``error``. Every
  case ends up exactly once.
- Ctrl-C (or SIGTERM in the command) cancels what is left and closes the cluster, keeping
  every finished batch; the same command resumes. On Dask the signal is read between
  batches (:func:`_stop_requests`); a second one interrupts at once.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, TextIO, Tuple

from . import runners
from .spec import Case, Spec, expand
from .store import Store, StoreError, row_of

#: Most cases in one task, and the fewest tasks per worker the automatic size aims at.
MAX_BATCH = 25
TASKS_PER_WORKER = 8
#: Times a single case whose worker died is run again before it is stored as an error.
SINGLE_TRIES = 3
#: Seconds between two looks for finished batches (and at a stop request).
POLL = 0.02
#: Dask settings of the embedded cluster (and of this process with --scheduler): the cases
#: are CPU-bound and each worker has one core, so Dask's own periodic work (the worker's
#: statistical profiler every 10 ms, the event-loop tick watchdog every 20 ms, the memory
#: monitor every 100 ms, the system monitor every 500 ms) is slowed down or off: on two
#: cores it took ~15 % of a core from the cases. External workers can be given the same with
#: DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False (docs/robustness.md).
QUIET = {"distributed.worker.profile.enabled": False,
         "distributed.admin.tick.interval": "500ms",
         "distributed.admin.system-monitor.interval": "2s",
         "distributed.worker.memory.monitor-interval": "1s",
         # the nanny's MALLOC_TRIM_THRESHOLD_=65536 (memory back to the kernel soon, for
         # workers holding large data) is not set: a case holds a few MB, and a process
         # started with it ran the fmu runner's case 3 % slower (docs/benchmarks.md)
         "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}


def available_cores() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def auto_batch_size(pending: int, workers: int) -> int:
    return max(1, min(MAX_BATCH, math.ceil(pending / (TASKS_PER_WORKER * max(1, workers)))))


@dataclass
class RunResult:
    out: Path
    total: int  #: cases of the campaign
    skipped: int  #: already stored before this run
    ran: int = 0  #: stored by this run
    interrupted: bool = False
    wall: float = 0.0  #: s, from the first task to the last row (cluster start excluded)
    startup: float = 0.0  #: s, starting or connecting to the cluster
    workers: int = 0
    batch_size: int = 0
    batches: int = 0
    resplit: int = 0  #: batches split into single cases after killing workers
    counts: Dict[str, int] = field(default_factory=dict)  #: outcome -> cases run here

    @property
    def missing(self) -> int:
        return self.total - self.skipped - self.ran


class Progress:
    """A progress bar on a terminal (one line, redrawn), or a line per 10 % elsewhere."""

    def __init__(self, total: int, done: int, stream: Optional[TextIO] = None,
                 enabled: bool = True):
        self.total, self.start_done, self.done = total, done, done
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = enabled and getattr(self.stream, "isatty", lambda: False)()
        self.t0 = time.perf_counter()
        self.lost = self.errors = 0
        self._decile = -1
        self._last = 0.0

    def update(self, n: int, lost: int = 0, errors: int = 0) -> None:
        self.done += n
        self.lost += lost
        self.errors += errors
        if not self.enabled:
            return
        now = time.perf_counter()
        decile = int(10 * self.done / max(1, self.total))
        if self.tty:
            if now - self._last < 0.2 and self.done < self.total:
                return
            self._last = now
            self.stream.write("\r" + self.line(now) + "\033[K")
            self.stream.flush()
        elif decile != self._decile:
            self._decile = decile
            self.stream.write(self.line(now) + "\n")
            self.stream.flush()

    def line(self, now: float) -> str:
        frac = self.done / max(1, self.total)
        width = 30
        fill = int(width * frac)
        bar = "=" * fill + (">" if fill < width else "") + " " * max(0, width - fill - 1)
        ran = self.done - self.start_done
        dt = now - self.t0
        rate = ran / dt if dt > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        eta_s = "--" if math.isinf(eta) else _duration(eta)
        return (f"[{bar}] {self.done}/{self.total} cases ({100 * frac:3.0f} %)  "
                f"{rate:5.1f} cases/s  ETA {eta_s}  lost control: {self.lost}"
                + (f"  errors: {self.errors}" if self.errors else ""))

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _duration(s: float) -> str:
    s = int(round(s))
    return f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s}s"


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


class _Stop:
    """Whether a stop was requested (a plain flag: a signal handler must not take a lock that
    the thread it interrupts may hold, as ``threading.Event.set`` would)."""

    requested = False


@contextlib.contextmanager
def _stop_requests() -> Iterator[_Stop]:
    """While the Dask phase runs, Ctrl-C (SIGINT, or the command's SIGTERM) sets the flag
    instead of raising KeyboardInterrupt wherever this thread is. A KeyboardInterrupt raised
    inside distributed's ``sync()`` races that function's own cancel callback: a NameError
    traceback from the client's loop (distributed 2026.11; test_resume_after_ctrl_c met it
    in CI), or an orphaned gather's "Task exception was never retrieved". The engine reads
    the flag between batches and stops there, storing what has finished. A second signal
    raises as before, for a user who does not want to wait for the batch in hand."""
    stop = _Stop()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def request(signum: int, frame: Any) -> None:
        if stop.requested:
            raise KeyboardInterrupt
        stop.requested = True

    old = {sig: signal.signal(sig, request) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _batches(cases: Sequence[Case], size: int) -> List[List[Case]]:
    return [list(cases[i:i + size]) for i in range(0, len(cases), size)]


def run(spec: Spec, out: Path, *, scheduler: Optional[str] = None,
        workers: Optional[int] = None, batch_size: Optional[int] = None,
        runner: Optional[str] = None, progress: bool = True,
        log: Callable[[str], None] = lambda m: print(m, file=sys.stderr, flush=True),
        cases: Optional[Sequence[Case]] = None) -> RunResult:
    """Run the campaign ``spec`` into the folder ``out``; the cases already there are
    skipped. ``cases``: the expansion of ``spec`` if already made (validated)."""
    if cases is None:
        cases = expand(spec)  # every check, before anything runs or is written
    runner = runner or spec.runner
    if runner not in ("native", "fmu"):
        raise ValueError(f"unknown runner {runner!r}")
    store = Store(Path(out), spec, cases)
    pending = [c for c in cases if c.case_id not in store.done]
    result = RunResult(out=Path(out), total=len(cases), skipped=len(cases) - len(pending))
    if not pending:
        log(f"{spec.name}: all {len(cases)} cases are stored in {out}; nothing to run")
        return result
    by_id = {c.case_id: c for c in pending}

    def store_rows(pairs: Sequence[Tuple[str, Dict[str, Any]]]) -> None:
        rows = [row_of(spec, by_id[cid], runner, m) for cid, m in pairs]
        n = store.write(rows)
        result.ran += n
        lost = errors = 0
        for r in rows:
            result.counts[r["outcome"]] = result.counts.get(r["outcome"], 0) + 1
            lost += r["outcome"] in ("loss_of_control", "stopped", "non_finite")
            errors += r["outcome"] == "error"
        bar.update(n, lost, errors)

    bar = Progress(len(cases), result.skipped, enabled=progress)
    t_start = time.perf_counter()
    if workers == 0:
        runners.warm(runner, spec.controllers)
        store.claim(runners.build_id(runner, spec.controllers))
        result.workers = 1
        result.batch_size = batch_size or spec.batch_size or auto_batch_size(len(pending), 1)
        batches = _batches(pending, result.batch_size)
        result.batches = len(batches)
        log(f"{spec.name}: {len(pending)} of {len(cases)} cases to run, in this process "
            f"({runner} runner, {len(batches)} batches of up to {result.batch_size})")
        t0 = bar.t0 = time.perf_counter()
        try:
            for batch in batches:
                done: List[Tuple[str, Dict[str, Any]]] = []
                try:
                    for c in batch:
                        done.append((c.case_id, runners.run_one(runner, c.spec)))
                finally:
                    store_rows(done)
        except KeyboardInterrupt:
            result.interrupted = True
        result.wall = time.perf_counter() - t0
        bar.close()
        return result

    import dask
    import distributed  # noqa: F401  (its config defaults first: set() restores on exit)

    with dask.config.set(QUIET):
        return _run_dask(spec, runner, scheduler, workers, batch_size, bar, log, cases,
                         pending, result, store_rows, t_start, store)


def _run_dask(spec: Spec, runner: str, scheduler: Optional[str], workers: Optional[int],
              batch_size: Optional[int], bar: Progress, log: Callable[[str], None],
              cases: Sequence[Case], pending: Sequence[Case], result: RunResult,
              store_rows: Callable[[Sequence[Tuple[str, Dict[str, Any]]]], None],
              t_start: float, store: Store) -> RunResult:
    from dask.distributed import Client, LocalCluster

    with _stop_requests() as stop:
        cluster = None
        if scheduler is None:
            n = workers or available_cores()
            # The worker processes inherit an ignored SIGINT: Ctrl-C reaches the terminal's
            # whole process group, and only this process should act on it (it then closes
            # the cluster), not each worker with a traceback of its own.
            with _sigint_ignored():
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)
            client = Client(cluster)
            where = f"an embedded LocalCluster of {n} worker processes"
        else:
            client = Client(scheduler, timeout="30s")
            client.wait_for_workers(1, timeout=120)
            where = f"the cluster at {scheduler}"
        try:
            # every worker imports the runner and loads the library (or extracts and
            # instantiates the FMUs in its pool) now: the cluster's start, paid once, not
            # the first batch's
            client.run(runners.warm, runner, spec.controllers)
            # the folder records the build the workers run (all the same one: with
            # --scheduler they may be other machines', and this process needs none)
            store.claim(_common_build(client.run(runners.build_id, runner, spec.controllers)))
            result.startup = time.perf_counter() - t_start
            result.workers = len(client.nthreads())
            result.batch_size = batch_size or spec.batch_size or auto_batch_size(
                len(pending), workers or result.workers)
            batches = _batches(pending, result.batch_size)
            result.batches = len(batches)
            log(f"{spec.name}: {len(pending)} of {len(cases)} cases to run on {where} "
                f"({result.workers} workers, {runner} runner, {len(batches)} batches of up "
                f"to {result.batch_size})")
            t0 = bar.t0 = time.perf_counter()
            try:
                result.interrupted = _run_on(client, runner, batches, store_rows, result, stop)
            except KeyboardInterrupt:  # the second signal
                result.interrupted = True
            result.wall = time.perf_counter() - t0
            bar.close()
        finally:
            if cluster is not None:
                with contextlib.suppress(Exception):  # a broken cluster is closed all the same
                    client.run(_quiet_teardown, on_error="ignore")
            try:
                client.close(timeout=10)
            finally:
                if cluster is not None:
                    cluster.close(timeout=10)
    return result


def _common_build(builds: Dict[str, str]) -> str:
    """The one build every worker runs (worker address -> ``runners.build_id``)."""
    if len(set(builds.values())) != 1:
        raise StoreError("the workers run different builds, whose rows would be mixed: "
                         + "; ".join(f"{w}: {b}" for w, b in sorted(builds.items()))
                         + ". Give every worker the same library and FMUs")
    return next(iter(builds.values()))


def _quiet_teardown() -> None:
    """Run on every embedded worker before the cluster closes, when the run has ended (done,
    stopped or failed): a worker whose heartbeat is in flight as the scheduler goes away logs
    "Failed to communicate with scheduler during heartbeat" with a traceback (about once in
    20 closes of the benchmark), which is not an error of the run."""
    logging.getLogger("distributed").setLevel(logging.CRITICAL)


def _run_on(client: Any, runner: str, batches: Sequence[Sequence[Case]],
            store_rows: Callable[[Sequence[Tuple[str, Dict[str, Any]]]], None],
            result: RunResult, stop: _Stop) -> bool:
    """Runs the batches until every one is stored, or until a stop is requested: then what
    has finished is stored, the rest cancelled, and the return is whether anything was."""
    from concurrent.futures import CancelledError

    from dask.distributed import as_completed
    from distributed.scheduler import KilledWorker

    owner: Dict[str, List[Case]] = {}
    tries: Dict[str, int] = {}
    serial = [0]

    def submit(batch: Sequence[Case], tag: str) -> Any:
        items = [(c.case_id, dict(c.spec)) for c in batch]
        serial[0] += 1
        fut = client.submit(runners.run_batch, runner, items, pure=False, retries=1,
                            key=f"quadfmu-{tag}-{serial[0]}-{batch[0].case_id}-{len(batch)}")
        owner[fut.key] = list(batch)
        return fut

    def failed(batch: Sequence[Case], message: str) -> None:
        store_rows([(c.case_id, {**runners.error_metrics(message), "wall_time": None})
                    for c in batch])

    if stop.requested:  # during the cluster's start: nothing submitted
        return True
    queue = as_completed([submit(b, "batch") for b in batches])
    try:
        while not queue.is_empty():
            ready = queue.next_batch(block=False)
            for fut in ready:
                batch = owner.pop(fut.key)
                try:
                    # a batch whose worker died after it finished is "lost": result() waits
                    # for Dask to compute it again
                    pairs = fut.result()
                except CancelledError:
                    queue.add(submit(batch, "again"))
                except KilledWorker as exc:
                    # Dask blames every task a dying worker held, the queued ones too: a
                    # batch is split into single cases, to find the culprit; a single case
                    # is tried SINGLE_TRIES times before it is stored as the one that kills
                    # its workers
                    if len(batch) > 1:
                        result.resplit += 1
                        for c in batch:
                            queue.add(submit([c], "single"))
                    else:
                        tries[batch[0].case_id] = tries.get(batch[0].case_id, 0) + 1
                        if tries[batch[0].case_id] < SINGLE_TRIES:
                            queue.add(submit(batch, "single"))
                        else:
                            failed(batch, f"the case killed its workers {SINGLE_TRIES} "
                                   f"times: {exc}")
                except Exception as exc:  # run_batch does not raise for a case: Dask's
                    failed(batch, f"{type(exc).__name__}: {exc}")
                else:
                    store_rows(pairs)
                finally:
                    fut.release()
            if stop.requested:  # after storing what had finished
                break
            if not ready:
                time.sleep(POLL)
    finally:
        unstored = queue.count()  # computing, or finished and not yet stored
        left = list(getattr(queue, "futures", ()))
        if left:
            client.cancel(left, force=True)
    return unstored > 0
