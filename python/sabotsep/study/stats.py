"""Statistics of a Monte Carlo study: moments, percentiles, confidence
intervals, their convergence with sample count, and a sensitivity ranking.

Confidence intervals (95 %): the mean's from Student's t, the standard
deviation's from the χ² distribution of (n−1)s²/σ² (both assume near-normal
outputs); a percentile's distribution-free from order statistics (the
binomial count of samples below it). Sensitivity: Spearman rank correlation
of each input with each output (monotone, not only linear, dependence), its
p-value from Student's t with n − 2 degrees of freedom.

The quantiles come from `scipy.special` (the functions `scipy.stats` itself
calls), whose import costs a third of `scipy.stats`'s; a test checks them
against `scipy.stats`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

OUTPUTS = (
    "rod_transverse_velocity_m_s",
    "rod_jump_angle_rad",
    "rod_angular_rate_rad_s",
    "free_flight_last_x_m",
)
PERCENTILES = (5.0, 50.0, 95.0)
LEVEL = 0.95


def binomial_quantile(q: float, n: int, p: float) -> int:
    """The smallest k with P(K ≤ k) ≥ q, K ~ Binomial(n, p)."""
    from scipy import special

    k = max(math.ceil(float(special.bdtrik(q, n, p))), 0)
    while k > 0 and special.bdtr(k - 1, n, p) >= q:
        k -= 1
    while k < n and special.bdtr(k, n, p) < q:
        k += 1
    return k


def ranks(x: np.ndarray) -> np.ndarray:
    """Ranks 1..n, ties given their mean rank."""
    order = np.argsort(x, kind="stable")
    r = np.empty(len(x))
    r[order] = np.arange(1, len(x) + 1)
    _, tie, count = np.unique(x, return_inverse=True, return_counts=True)
    return (np.bincount(tie, weights=r) / count)[tie]


def spearman(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Spearman's ρ (Pearson's correlation of the ranks) and its two-sided
    p-value from t = ρ √((n − 2)/(1 − ρ²)) on n − 2 degrees of freedom."""
    from scipy import special

    n = len(x)
    rho = float(np.corrcoef(ranks(x), ranks(y))[0, 1])
    if abs(rho) >= 1.0:
        return rho, 0.0
    t = rho * math.sqrt((n - 2) / (1.0 - rho * rho))
    return rho, float(2.0 * special.stdtr(n - 2, -abs(t)))


def describe(x: np.ndarray, level: float = LEVEL) -> dict[str, Any]:
    from scipy import special

    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = int(x.size)
    out: dict[str, Any] = {"n": n}
    if n < 2:
        return out | {"mean": float(x.mean()) if n else None}
    mean, std = float(x.mean()), float(x.std(ddof=1))
    alpha = 1.0 - level
    t = special.stdtrit(n - 1, 1 - alpha / 2)
    # χ² quantiles: chdtri inverts the upper tail.
    chi_hi, chi_lo = special.chdtri(n - 1, alpha / 2), special.chdtri(n - 1, 1 - alpha / 2)
    out |= {
        "mean": mean,
        "std": std,
        "mean_ci": [mean - t * std / math.sqrt(n), mean + t * std / math.sqrt(n)],
        "std_ci": [std * math.sqrt((n - 1) / chi_hi), std * math.sqrt((n - 1) / chi_lo)],
        "percentiles": {},
    }
    xs = np.sort(x)
    for q in PERCENTILES:
        lo = binomial_quantile(alpha / 2, n, q / 100)
        hi = binomial_quantile(1 - alpha / 2, n, q / 100)
        out["percentiles"][f"p{q:g}"] = {
            "value": float(np.percentile(x, q)),
            "ci": [float(xs[max(lo - 1, 0)]), float(xs[min(hi, n - 1)])],
        }
    return out


def convergence(x: np.ndarray, points: int = 20) -> pd.DataFrame:
    """Mean, std and the mean's CI of the first n samples, for growing n."""
    x = np.asarray(x, dtype=float)
    ns = np.unique(np.geomspace(2, max(len(x), 2), num=points).astype(int))
    rows = []
    for n in ns:
        d = describe(x[:n])
        if "std" in d:
            rows.append(
                {
                    "n": int(n),
                    "mean": d["mean"],
                    "std": d["std"],
                    "ci_low": d["mean_ci"][0],
                    "ci_high": d["mean_ci"][1],
                }
            )
    return pd.DataFrame(rows)


def sensitivity(frame: pd.DataFrame, inputs: list[str], output: str) -> list[dict[str, Any]]:
    """Inputs ranked by |Spearman ρ| with the output (constant inputs left out)."""
    ok = frame[np.isfinite(frame[output])]
    ranking = []
    for name in inputs:
        x = ok[name].to_numpy(dtype=float)
        y = ok[output].to_numpy(dtype=float)
        if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
            continue
        rho, p = spearman(x, y)
        ranking.append({"input": name, "spearman_rho": float(rho), "p_value": float(p)})
    return sorted(ranking, key=lambda r: -abs(r["spearman_rho"]))


def statistics(
    frame: pd.DataFrame, inputs: list[str], done: Callable[[str], None] | None = None
) -> dict[str, Any]:
    """Moments, intervals and sensitivity of each summary output over the
    finished runs; `done(output)` after each (a progress bar's step)."""
    ok = frame[frame["error"].isna()] if "error" in frame else frame
    outputs = {}
    for name in (n for n in OUTPUTS if n in ok):
        outputs[name] = describe(ok[name].to_numpy()) | {
            "sensitivity": sensitivity(ok, inputs, name)
        }
        if done is not None:
            done(name)
    return {
        "samples": int(len(frame)),
        "failed": int(len(frame) - len(ok)),
        "confidence_level": LEVEL,
        "outputs": outputs,
    }
