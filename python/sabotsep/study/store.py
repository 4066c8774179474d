"""A study on disk: its definition, and one Parquet file per completed chunk,
written as each completes (atomically: a chunk file exists only whole), so
`--resume` after an interruption redoes only the chunks not on disk. Or a
study in memory (`MemoryStore`, the Python functions' default)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd

from sabotsep.files import COMMAND_LINE, FolderOptions, replacing, write_text
from sabotsep.study.paths import StudyError

MANIFEST = "study.json"
CHUNKS = "chunks"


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
        # the chunks written by this process, kept so the table need not be read back
        self._written: dict[int, pd.DataFrame] = {}

    def _path(self, cid: int) -> Path:
        return self.chunks / f"chunk-{cid:06d}.parquet"

    def done(self) -> set[int]:
        return {int(p.stem.split("-")[1]) for p in self.chunks.glob("chunk-*.parquet")}

    def write(self, cid: int, frame: pd.DataFrame) -> None:
        with replacing(self._path(cid)) as tmp:
            frame.to_parquet(tmp, index=False)
        self._written[cid] = frame

    def _chunk(self, cid: int) -> pd.DataFrame:
        written = self._written.get(cid)
        return written if written is not None else pd.read_parquet(self._path(cid))

    def assemble(self) -> pd.DataFrame:
        parts = [self._chunk(c) for c in sorted(self.done())]
        frame = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
        return frame.sort_values("run").reset_index(drop=True) if "run" in frame else frame


class MemoryStore:
    """The chunks of a study kept in memory, as ChunkStore keeps them on disk."""

    def __init__(self) -> None:
        self.frames: dict[int, pd.DataFrame] = {}

    def done(self) -> set[int]:
        return set(self.frames)

    def write(self, cid: int, frame: pd.DataFrame) -> None:
        self.frames[cid] = frame

    def assemble(self) -> pd.DataFrame:
        parts = [self.frames[c] for c in sorted(self.frames)]
        frame = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
        return frame.sort_values("run").reset_index(drop=True) if "run" in frame else frame
