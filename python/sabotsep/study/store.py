"""A study on disk: its definition, and one Arrow IPC file per completed
chunk, written as each completes (atomically: a chunk file exists only
whole), so `--resume` after an interruption redoes only the chunks not on
disk. Or a study in memory (`MemoryStore`, the Python functions' default).

The chunk files are the store's own (the study's table is `samples.parquet`
and `.csv`): Arrow's file format, uncompressed, is written in a tenth of
the time a Parquet file takes, on the thread that feeds the core the next
chunk (docs/performance.md §1.0.9). A folder from before, whose chunks are
Parquet files, resumes from them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.feather as feather
import pyarrow.parquet as pq

from sabotsep.files import COMMAND_LINE, FolderOptions, record_files, replacing, write_text
from sabotsep.study.paths import StudyError

MANIFEST = "study.json"
CHUNKS = "chunks"
CHUNK_FILES = "chunk-*.arrow"  # DIR/chunks/chunk-000042.arrow: chunk 42
PARQUET_CHUNK_FILES = "chunk-*.parquet"  # a folder written before, resumed


def write_definition(directory: str | Path, definition: dict[str, Any]) -> Path:
    """DIR/study.json: what a resumed study must match (and `sabotsep plot` reads)."""
    return write_text(Path(directory) / MANIFEST, json.dumps(definition, indent=1))


class ChunkStore:
    def __init__(
        self,
        directory: str | Path,
        definition: dict[str, Any],
        resume: bool,
        options: FolderOptions = COMMAND_LINE,
    ) -> None:
        self.dir = Path(directory)
        self.chunks = self.dir / CHUNKS
        manifest = self.dir / MANIFEST
        canon = json.loads(json.dumps(definition))
        o = options
        if manifest.exists():
            old = json.loads(manifest.read_text(encoding="utf-8"))
            if not resume:
                raise StudyError(
                    f"{o.out} {self.dir}: holds a study already; pass {o.resume} to continue it, "
                    f"{o.force} to replace it, or choose another folder"
                )
            if old != canon:
                changed = sorted(k for k in set(old) | set(canon) if old.get(k) != canon.get(k))
                raise StudyError(
                    f"{o.out} {self.dir}: the study there differs in {', '.join(changed)}; "
                    f"continue it with the same case and options, pass {o.force} to replace "
                    "it, or choose another folder"
                )
        else:
            self.chunks.mkdir(parents=True, exist_ok=True)
            write_definition(self.dir, canon)
        self.chunks.mkdir(parents=True, exist_ok=True)
        record_files(self.chunks / CHUNK_FILES)
        # the chunks written by this process, kept so the table need not be read back
        self._written: dict[int, pa.Table] = {}

    def _path(self, cid: int, pattern: str = CHUNK_FILES) -> Path:
        return self.chunks / pattern.replace("*", f"{cid:06d}")

    def done(self) -> set[int]:
        files = (*self.chunks.glob(CHUNK_FILES), *self.chunks.glob(PARQUET_CHUNK_FILES))
        return {int(p.stem.split("-")[1]) for p in files}

    def write(self, cid: int, table: pa.Table) -> None:
        with replacing(self._path(cid)) as tmp:
            feather.write_feather(table, tmp, compression="uncompressed")
        self._written[cid] = table

    def _chunk(self, cid: int) -> pa.Table:
        written = self._written.get(cid)
        if written is not None:
            return written
        path = self._path(cid)
        if path.exists():
            return feather.read_table(path)
        return pq.read_table(self._path(cid, PARQUET_CHUNK_FILES))

    def assemble(self) -> pd.DataFrame:
        return assemble([self._chunk(c) for c in sorted(self.done())])


class MemoryStore:
    """The chunks of a study kept in memory, as ChunkStore keeps them on disk."""

    def __init__(self) -> None:
        self.tables: dict[int, pa.Table] = {}

    def done(self) -> set[int]:
        return set(self.tables)

    def write(self, cid: int, table: pa.Table) -> None:
        self.tables[cid] = table

    def assemble(self) -> pd.DataFrame:
        return assemble([self.tables[c] for c in sorted(self.tables)])


# The text columns: a failure's message and kind, None where the run succeeded.
TEXT_COLUMNS = ("error", "error_kind")


def assemble(chunks: list[pa.Table]) -> pd.DataFrame:
    """The study's table from its chunks' (Arrow tables, as written): one
    conversion to pandas for the whole study, rows in run order, the text
    columns as objects with None where a run succeeded (docs/study.md). A
    chunk whose text columns are all empty may have stored them untyped."""
    if not chunks:
        return pd.DataFrame()
    frame = pa.concat_tables(chunks, promote_options="default").to_pandas()
    for name in TEXT_COLUMNS:
        if name in frame:
            frame[name] = frame[name].astype(object).where(frame[name].notna(), None)
    return frame.sort_values("run").reset_index(drop=True) if "run" in frame else frame


def write_csv(frame: pd.DataFrame, path: str | Path) -> None:
    """The study's table as CSV (docs/study.md): a header, one row per run,
    each float in the fewest digits that read back to it, an empty cell for
    a NaN or a missing text (as pandas writes them), text quoted. Arrow's
    writer: the table of a 10,000-sample study is written in a tenth of the
    time pandas takes, and the command waits for it (docs/performance.md)."""
    import pyarrow.compute as pc
    import pyarrow.csv as pcsv

    table = pa.Table.from_pandas(frame, preserve_index=False)
    columns = [
        pc.if_else(pc.is_nan(c), None, c) if pa.types.is_floating(c.type) else c
        for c in table.columns
    ]
    pcsv.write_csv(
        pa.table(columns, names=table.column_names),
        path,
        pcsv.WriteOptions(quoting_style="needed"),
    )
