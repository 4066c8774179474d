"""How large a study may be: its rows and its table are held in memory, so a
count that cannot fit is refused up front, with the number, before anything
is computed or written."""

from __future__ import annotations

import os

from sabotsep.study.paths import StudyError

# Memory one run takes in a study, all copies counted: its row of inputs (a
# dict), its row of outputs in the chunk frames, the assembled table and the
# CSV/Parquet writers' buffers. A generous round figure, not a measurement:
# the bound is there to refuse what is far out of reach, not to pack memory.
BYTES_PER_RUN = 8192
# The share of the available memory a study may plan to use.
SHARE = 0.5


def available_memory() -> int:
    """Bytes of memory available to a new allocation (Linux MemAvailable, or
    physical memory where /proc is missing)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def _gb(n: float) -> str:
    return f"{n / 1e9:.3g} GB"


def max_runs() -> int:
    return int(SHARE * available_memory() / BYTES_PER_RUN)


def check_run_count(runs: int, what: str) -> None:
    """Refuse `runs` runs (named by `what`, e.g. '--samples 1000000000') when
    they cannot fit in memory."""
    limit = max_runs()
    if runs > limit:
        raise StudyError(
            f"{what}: {runs:,} runs need about {_gb(runs * BYTES_PER_RUN)} of memory; "
            f"this machine has {_gb(available_memory())} available, enough for about "
            f"{limit:,} runs: split the study or run fewer"
        )
