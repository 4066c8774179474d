"""Study plots: any output against any input; the Monte Carlo convergence."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from sabotsep.files import save_figure
from sabotsep.study.paths import StudyError
from sabotsep.study.stats import OUTPUTS, convergence


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_xy(frame: pd.DataFrame, x: str, y: str, path: Path, x_unit: str = "") -> Path:
    for name in (x, y):
        if name not in frame:
            raise StudyError(f"{name!r}: not a column of the results ({', '.join(frame.columns)})")
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    ok = frame[frame["error"].isna()] if "error" in frame else frame
    ax.plot(ok[x], ok[y], "o", ms=3)
    ax.set_xlabel(f"{x} [{x_unit}]" if x_unit else x)
    ax.set_ylabel(y)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path


def plot_convergence(frame: pd.DataFrame, path: Path) -> Path:
    plt = _pyplot()
    names = [n for n in OUTPUTS if n in frame]
    fig, axes = plt.subplots(len(names), 1, figsize=(6, 2.4 * len(names)), squeeze=False)
    ok = frame[frame["error"].isna()] if "error" in frame else frame
    for ax, name in zip(axes[:, 0], names, strict=True):
        c = convergence(ok[name].to_numpy())
        if not c.empty:
            ax.fill_between(c["n"], c["ci_low"], c["ci_high"], alpha=0.3, label="95 % CI of mean")
            ax.plot(c["n"], c["mean"], label="mean")
            ax.plot(c["n"], c["mean"] + c["std"], "--", lw=0.8, label="mean ± std")
            ax.plot(c["n"], c["mean"] - c["std"], "--", lw=0.8)
        ax.set_xscale("log")
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("samples")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path
