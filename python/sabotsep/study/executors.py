"""Where a study's chunks run: the core's thread pool, local processes, or a
Dask cluster. Each chunk is plain data (problem JSON strings and the
stations) and comes back as plain columns; a chunk is the unit of retry.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import (
    FIRST_COMPLETED,
    Future,
    ProcessPoolExecutor,
    ThreadPoolExecutor,
    wait,
)
from typing import Any

Chunk = tuple[int, list[str]]
Columns = dict[str, Any]  # name -> the core's array (or list, for "error"), one entry per run
OnDone = Callable[[int, Columns], None]

SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
# Core threads of a chunk run by a worker process or a Dask task, unless told:
# the workers, not the chunk, use the machine's cores.
THREADS_PER_TASK = 1


class SchedulerUnreachable(RuntimeError):
    """No Dask scheduler answered at the address given, within the timeout."""


def run_chunk(problems: list[str], stations_m: list[float], threads: int | None) -> Columns:
    """Run one chunk in the core's batch; module level so workers can import it."""
    from sabotsep import _core

    # A study reads each run's summary and its station values only, so its
    # runs output at the stations and their ends, not on the output grid
    # (model.md §12, station-only runs): the same steps, events and finals,
    # the stations read from the dense output. The least clearance, which
    # reads the grid, is not a study column (docs/study.md).
    # The core's arrays as they are: they pickle for the process and Dask
    # workers, and the chunk's table takes them without a conversion.
    return dict(_core.simulate_batch(problems, list(stations_m), threads, stations_only=True))


class ThreadExecutor:
    """The core's rayon pool in this process (the default; `threads=None` uses all cores)."""

    name = "threads"

    def __init__(self, threads: int | None = None) -> None:
        self.threads = threads

    def run(self, chunks: Iterable[Chunk], stations_m: list[float], on_done: OnDone) -> None:
        # A pipeline, so that the core's pool waits for no Python work (the
        # core releases the GIL): one thread builds the next chunk's
        # problems, one runs the core on a chunk and queues the next, and
        # this one stores the chunk before (its table and file, a tenth of a
        # symmetric run's cost).
        it = iter(chunks)
        ahead = ThreadPoolExecutor(max_workers=1)
        core = ThreadPoolExecutor(max_workers=1)  # one chunk at a time, in order
        try:
            upcoming = ahead.submit(next, it, None)
            running: tuple[int, Future] | None = None
            while True:
                chunk = upcoming.result()
                queued = None
                if chunk is not None:
                    upcoming = ahead.submit(next, it, None)
                    cid, problems = chunk
                    queued = (cid, core.submit(run_chunk, problems, stations_m, self.threads))
                if running is not None:
                    on_done(running[0], running[1].result())
                if queued is None:
                    return
                running = queued
        finally:  # stopped early (an error, Ctrl-C): the queued chunks are dropped
            ahead.shutdown(wait=True, cancel_futures=True)
            core.shutdown(wait=True, cancel_futures=True)

    def close(self) -> None:
        pass


def _bounded(
    submit: Callable[[Chunk], Any], chunks: Iterator[Chunk], in_flight: int
) -> Iterator[tuple[Any, int]]:
    """Submit at most `in_flight` chunks ahead; yield (future, chunk id) as
    each finishes (so the scheduler is never flooded)."""
    pending: dict[Any, int] = {}
    for chunk in chunks:
        pending[submit(chunk)] = chunk[0]
        if len(pending) >= in_flight:
            done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
            for f in done:
                yield f, pending.pop(f)
    while pending:
        done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
        for f in done:
            yield f, pending.pop(f)


def _ignore_interrupt() -> None:
    """In a worker: Ctrl-C is for the parent, which stops the pool (and says
    how to resume); a worker's own traceback would only bury that line."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class ProcessExecutor:
    """`--workers N` local processes, each running its chunk on `threads`
    core threads (default 1)."""

    name = "processes"

    def __init__(self, workers: int, threads: int | None = None) -> None:
        if workers < 1:
            raise ValueError(f"--workers {workers}: expected at least 1")
        self.workers = workers
        self.threads = THREADS_PER_TASK if threads is None else threads
        self.pool = ProcessPoolExecutor(max_workers=workers, initializer=_ignore_interrupt)

    def run(self, chunks: Iterable[Chunk], stations_m: list[float], on_done: OnDone) -> None:
        def submit(chunk: Chunk) -> Future:
            return self.pool.submit(run_chunk, chunk[1], stations_m, self.threads)

        for future, cid in _bounded(submit, iter(chunks), 2 * self.workers):
            on_done(cid, future.result())

    def close(self) -> None:
        self.pool.shutdown(cancel_futures=True)


class DaskExecutor:
    """A dask.distributed cluster (`--scheduler tcp://HOST:PORT`), each task
    a chunk on `threads_per_task` core threads (default 1). A chunk lost
    with its worker is recomputed by the scheduler; `retries` more times if
    the chunk itself failed."""

    name = "dask"

    def __init__(
        self,
        address: Any,
        retries: int = 3,
        threads_per_task: int | None = None,
        connect_timeout: float = 10.0,
        scheduler_file: str | None = None,
    ) -> None:
        from sabotsep.extras import require

        Client = require("distributed").Client
        if isinstance(address, Client):
            self.client = address
        else:
            where = f"--scheduler-file {scheduler_file}" if scheduler_file else address
            try:
                self.client = Client(
                    address, scheduler_file=scheduler_file, timeout=connect_timeout
                )
            except (OSError, TimeoutError, ValueError) as err:
                raise SchedulerUnreachable(
                    f"cannot reach the Dask scheduler at {where} within {connect_timeout:g} s "
                    f"({type(err).__name__}); is it running? (--connect-timeout sets the wait)"
                ) from None
        self.owns_client = not isinstance(address, Client)
        self.retries = retries
        self.threads_per_task = THREADS_PER_TASK if threads_per_task is None else threads_per_task

    def _slots(self) -> int:
        info = self.client.scheduler_info()
        return max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))

    def run(self, chunks: Iterable[Chunk], stations_m: list[float], on_done: OnDone) -> None:
        from distributed import wait as dask_wait

        stations = list(stations_m)

        def submit(chunk: Chunk) -> Any:
            return self.client.submit(
                run_chunk,
                chunk[1],
                stations,
                self.threads_per_task,
                key=f"sabotsep-chunk-{chunk[0]}-{os.getpid()}-{id(self)}",
                retries=self.retries,
                pure=False,
            )

        pending: dict[Any, int] = {}
        in_flight = 2 * self._slots()
        it = iter(chunks)
        exhausted = False
        while pending or not exhausted:
            while not exhausted and len(pending) < in_flight:
                chunk = next(it, None)
                if chunk is None:
                    exhausted = True
                    break
                pending[submit(chunk)] = chunk[0]
            if not pending:
                break
            done = dask_wait(list(pending), return_when="FIRST_COMPLETED").done
            for future in done:
                cid = pending.pop(future)
                on_done(cid, future.result())
                future.release()

    def close(self) -> None:
        if self.owns_client:
            self.client.close()


# Where a study runs: a given executor, else a Dask cluster (a client, an
# address or a scheduler file), else local worker processes, else this
# process's threads. `threads` combines with each (core threads per chunk);
# any other pair would leave one choice unused, so it is refused.
PLACES = ("executor", "client", "scheduler", "scheduler_file", "workers")


def unused_choice(chosen: Iterable[str]) -> tuple[str, str] | None:
    """(the choice that would go unused, the one that overrides it) among
    the names of PLACES and "threads" given together; None if they combine.
    A given executor is whole: it takes no threads either."""
    named = set(chosen)
    given = [name for name in (*PLACES, "threads") if name in named]
    places = [name for name in given if name in PLACES]
    if len(places) > 1:
        return places[1], places[0]
    if places == ["executor"] and "threads" in given:
        return "threads", "executor"
    return None


def cluster_address(scheduler: str | None, workers: int | None) -> str | None:
    """The Dask scheduler a command-line study reaches by address: --scheduler,
    else DASK_SCHEDULER_ADDRESS unless --workers says to run locally."""
    return scheduler or (os.environ.get(SCHEDULER_ENV) if workers is None else None)


def make_executor(
    workers: int | None = None,
    scheduler: str | None = None,
    threads: int | None = None,
    scheduler_file: str | None = None,
    connect_timeout: float | None = None,
) -> ThreadExecutor | ProcessExecutor | DaskExecutor:
    """The command line's executor: --scheduler or --scheduler-file, else
    --workers, else DASK_SCHEDULER_ADDRESS, else the thread pool; `threads`
    core threads per chunk in each (the caller has refused the pairs
    `unused_choice` names)."""
    wait = 10.0 if connect_timeout is None else connect_timeout
    if scheduler_file:
        return DaskExecutor(
            None, scheduler_file=scheduler_file, connect_timeout=wait, threads_per_task=threads
        )
    address = cluster_address(scheduler, workers)
    if address:
        return DaskExecutor(address, connect_timeout=wait, threads_per_task=threads)
    if workers is not None:
        return ProcessExecutor(workers, threads)
    return ThreadExecutor(threads)
