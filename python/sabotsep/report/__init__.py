"""Reports: the paper's numerical study rerun as one HTML page (docs/report.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from sabotsep.report.html import write_report
from sabotsep.report.paper import Study, paper_stages, paper_study

__all__ = ["Study", "build_paper_report", "paper_study", "write_report"]


def build_paper_report(out_dir: str | Path, data: Any = None, progress: bool = False) -> Path:
    """Rerun the paper's study and write DIR/index.html; returns its path. `data`:
    measurement files, each `FILE` or `CASE=FILE` (see `paper_study`);
    `progress`: a bar over the study's stages and the page."""
    from sabotsep.progress import advance, progress_bar

    stages = paper_stages()
    with progress_bar(len(stages) + 1, "report", progress, unit="stage") as bar:
        study = paper_study(data, done=lambda stage: advance(bar, stage))
        index = write_report(study, out_dir)
        advance(bar, "figures and page")
    return index
