"""Running a study: the design's rows → problem JSON in chunks → an executor
→ the chunk store (a folder or memory), with a progress bar; then the assembled table."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from sabotsep.study.defaults import DEFAULT_CHUNK, DEFAULT_STATIONS_M
from sabotsep.study.executors import Columns, ThreadExecutor
from sabotsep.study.paths import CasePatcher, StudyError
from sabotsep.study.store import TEXT_COLUMNS, ChunkStore, MemoryStore

# The error kind of a row the case layer refused (the core's kinds are the
# others: invalid_field, flow_model, run, ...).
ROW_REFUSED = "case_refused"
# The core's counts, stored as integers.
COUNT_COLUMNS = ("n_steps", "n_rejected", "n_cut", "n_fevals", "n_branch_evals")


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

    def table(self, cid: int, columns: Columns) -> pa.Table:
        """One chunk's rows: the run number, the drawn inputs and the core's
        columns, as the Arrow table that is written and kept (pandas once,
        for the whole study: store.assemble). Each failure's kind
        (docs/study.md): the core's error kind, or ROW_REFUSED for a row the
        case layer refused before the core."""
        runs = list(self.chunk_rows(cid))
        data: dict[str, Any] = {"run": np.array(runs, dtype=np.int64)}
        for path in self.inputs:
            data[path] = np.array([self.rows[i][path] for i in runs], dtype=float)
        for name, values in columns.items():
            if name in TEXT_COLUMNS:
                text = list(values)
                for j, i in enumerate(runs):
                    if i in self.row_errors:
                        text[j] = self.row_errors[i] if name == "error" else ROW_REFUSED
                data[name] = pa.array(text, type=pa.string())
            elif name in COUNT_COLUMNS:
                data[name] = np.asarray(values, dtype=np.int64)
            else:
                data[name] = values
        return pa.table(data)


def run_study(
    study: Study,
    out: str | Path | None,
    executor: Any = None,
    resume: bool = False,
    stop_after_chunks: int | None = None,
    progress: bool = False,
    store: ChunkStore | MemoryStore | None = None,
) -> pd.DataFrame:
    """Run the study's missing chunks, store each as it completes, and return
    the whole table (one row per run, in run order). `out=None` keeps the
    chunks in memory; `store` is an opened store instead (its folder policy
    settled by the caller). `progress` shows a bar (sabotsep.progress).
    `stop_after_chunks` stops after that many new chunks (to test --resume)."""
    from sabotsep.progress import progress_bar

    study.patcher.validate(study.rows)
    if store is None:
        store = MemoryStore() if out is None else ChunkStore(out, study.definition(), resume)
    executor = executor if executor is not None else ThreadExecutor()
    done = store.done()
    todo = [c for c in range(study.n_chunks) if c not in done]
    initial = sum(len(study.chunk_rows(c)) for c in done)
    bar = progress_bar(len(study.rows), study.kind, progress, initial=initial)
    failed = 0
    written = 0

    def chunks() -> Iterator[tuple[int, list[str]]]:
        for cid in todo:
            yield cid, study.problems(cid)

    def on_done(cid: int, columns: Columns) -> None:
        nonlocal written, failed
        table = study.table(cid, columns)
        store.write(cid, table)
        written += 1
        failed += table.num_rows - table.column("error").null_count
        bar.set_postfix(failed=failed, refresh=False)
        bar.update(table.num_rows)
        if stop_after_chunks is not None and written >= stop_after_chunks:
            raise StudyInterrupted(f"stopped after {written} chunks")

    try:
        executor.run(chunks(), study.stations_m, on_done)
    finally:
        bar.close()
    return store.assemble()
