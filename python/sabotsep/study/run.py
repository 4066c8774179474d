"""Running a study: the design's rows → problem JSON in chunks → an executor
→ the chunk store, with a progress line; then the assembled table."""

from __future__ import annotations

import hashlib
import json
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import pandas as pd

from sabotsep.study.executors import Columns, ThreadExecutor
from sabotsep.study.paths import CasePatcher, StudyError
from sabotsep.study.store import ChunkStore

DEFAULT_STATIONS_M = (1.0, 2.0, 4.0)
DEFAULT_CHUNK = 64
# The error kind of a row the case layer refused (the core's kinds are the
# others: invalid_field, flow_model, run, ...).
ROW_REFUSED = "case_refused"


class StudyInterrupted(RuntimeError):
    """The study stopped before all chunks were done (they are on disk)."""


@dataclass
class Study:
    """A study: one case, its rows of field values, what to report."""

    kind: str
    patcher: CasePatcher
    rows: list[dict[str, float]]
    stations_m: list[float] = field(default_factory=lambda: list(DEFAULT_STATIONS_M))
    chunk_size: int = DEFAULT_CHUNK
    extra: dict[str, Any] = field(default_factory=dict)
    row_errors: dict[int, str] = field(default_factory=dict)

    @property
    def inputs(self) -> list[str]:
        return list(self.rows[0]) if self.rows else []

    @property
    def n_chunks(self) -> int:
        return -(-len(self.rows) // self.chunk_size)

    def definition(self) -> dict[str, Any]:
        """What must match for --resume: the case, the rows, the outputs."""
        rows = json.dumps(self.rows, sort_keys=True).encode()
        return {
            "kind": self.kind,
            "case": self.patcher.case.to_dict(),
            "inputs": {p: self.patcher.unit_of(p) for p in self.inputs},
            "runs": len(self.rows),
            "rows_sha256": hashlib.sha256(rows).hexdigest(),
            "stations_m": list(self.stations_m),
            "chunk_size": self.chunk_size,
            **self.extra,
        }

    def chunk_rows(self, cid: int) -> range:
        return range(cid * self.chunk_size, min(len(self.rows), (cid + 1) * self.chunk_size))

    def problems(self, cid: int) -> list[str]:
        out = []
        for i in self.chunk_rows(cid):
            try:
                out.append(self.patcher.problem_json(self.rows[i]))
            except StudyError as err:  # a row the case layer refuses: that run fails
                self.row_errors[i] = str(err)
                out.append("{}")
        return out

    def frame(self, cid: int, columns: Columns) -> pd.DataFrame:
        runs = list(self.chunk_rows(cid))
        data: dict[str, Any] = {"run": np.array(runs, dtype=np.int64)}
        for path in self.inputs:
            data[path] = np.array([self.rows[i][path] for i in runs], dtype=float)
        for name, values in columns.items():
            data[name] = values
        frame = pd.DataFrame(data)
        for name in ("n_steps", "n_rejected", "n_fevals"):
            if name in frame:
                frame[name] = frame[name].astype(np.int64)
        for j, i in enumerate(runs):
            if i in self.row_errors:
                frame.loc[j, "error"] = self.row_errors[i]
                frame.loc[j, "error_kind"] = ROW_REFUSED
        # Each failure's kind (docs/study.md): the core's error kind, or
        # ROW_REFUSED for a row the case layer refused before the core.
        for name in ("error", "error_kind"):
            frame[name] = frame[name].astype(object).where(frame[name].notna(), None)
        return frame


class Progress:
    """One status line: done, failed, rate, time left."""

    def __init__(self, total: int, done: int, stream: TextIO | None = None) -> None:
        self.total, self.done, self.failed = total, done, 0
        self.start_done = done
        self.start = time.perf_counter()
        self.stream = stream if stream is not None else sys.stderr
        self.live = self.stream.isatty()

    def update(self, runs: int, failed: int) -> None:
        self.done += runs
        self.failed += failed
        if self.live:
            self.stream.write("\r" + self.line())
            self.stream.flush()

    def line(self) -> str:
        seconds = max(time.perf_counter() - self.start, 1e-9)
        rate = (self.done - self.start_done) / seconds
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        return (
            f"{self.done}/{self.total} runs, {self.failed} failed, "
            f"{rate:.1f} runs/s, {left:.0f} s left"
        )

    def close(self) -> None:
        self.stream.write(("\r" if self.live else "") + self.line() + "\n")


def run_study(
    study: Study,
    out: str | Path,
    executor: Any = None,
    resume: bool = False,
    stop_after_chunks: int | None = None,
    progress: TextIO | None = None,
) -> pd.DataFrame:
    """Run the study's missing chunks, store each as it completes, and return
    the whole table (one row per run, in run order). `stop_after_chunks`
    stops after that many new chunks (to test --resume)."""
    study.patcher.validate(study.rows)
    store = ChunkStore(out, study.definition(), resume)
    executor = executor if executor is not None else ThreadExecutor()
    done = store.done()
    todo = [c for c in range(study.n_chunks) if c not in done]
    bar = Progress(len(study.rows), sum(len(study.chunk_rows(c)) for c in done), progress)
    written = 0

    def chunks() -> Iterator[tuple[int, list[str]]]:
        for cid in todo:
            yield cid, study.problems(cid)

    def on_done(cid: int, columns: Columns) -> None:
        nonlocal written
        frame = study.frame(cid, columns)
        store.write(cid, frame)
        written += 1
        bar.update(len(frame), int(frame["error"].notna().sum()))
        if stop_after_chunks is not None and written >= stop_after_chunks:
            raise StudyInterrupted(f"stopped after {written} chunks")

    try:
        executor.run(chunks(), study.stations_m, on_done)
    finally:
        bar.close()
    return store.assemble()
