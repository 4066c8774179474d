"""A study on disk: its definition, and one Parquet file per completed chunk,
written as each completes (atomically: a chunk file exists only whole), so
`--resume` after an interruption redoes only the chunks not on disk."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd

from sabotsep.files import replacing, write_text
from sabotsep.study.paths import StudyError

MANIFEST = "study.json"
CHUNKS = "chunks"


class ChunkStore:
    def __init__(self, directory: str | Path, definition: dict[str, Any], resume: bool) -> None:
        self.dir = Path(directory)
        self.chunks = self.dir / CHUNKS
        manifest = self.dir / MANIFEST
        canon = json.loads(json.dumps(definition))
        if manifest.exists():
            old = json.loads(manifest.read_text(encoding="utf-8"))
            if not resume:
                raise StudyError(
                    f"--out {self.dir}: holds a study already; pass --resume to continue it "
                    "or choose another directory"
                )
            if old != canon:
                changed = sorted(k for k in set(old) | set(canon) if old.get(k) != canon.get(k))
                raise StudyError(
                    f"--resume {self.dir}: the study there differs in {', '.join(changed)}; "
                    "resume with the same case and options"
                )
        else:
            self.chunks.mkdir(parents=True, exist_ok=True)
            write_text(manifest, json.dumps(canon, indent=1))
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
