"""One hvp_009 trajectory: the core against SciPy driving the core's own
right-hand side (the route a user would take to use SciPy).

Both integrate the same ODE — the petal on the rod in the interaction region,
from rest to the deck's end time, no events — at the same tolerances; the
core's full simulation (phases, events, outputs) is timed too. Run on demand:

    python benchmarks/trajectory.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

import sabotsep
from sabotsep import _core

RTOL = 1e-8
ATOL = 1e-8  # dimensionless: scaled per component by PetalOde.scales()


def best_of(repeat: int, fn):
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return min(times), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()

    case = sabotsep.load_case("hvp_009").resolved()
    problem = case.to_core_json()
    solver = case.core_dict()["solver"]
    t_end, max_step = solver["end_time"], solver["max_step"]
    ode = _core.PetalOde(problem, "interaction", True)
    y0 = ode.initial_state()
    atol = ode.scales() * ATOL

    t_core, (t, y, nfev_core) = best_of(
        args.repeat, lambda: ode.solve(t_end, "rkf78", RTOL, ATOL, max_step)
    )
    y_core = y.reshape(len(t), -1)[-1]
    t_scipy, sol = best_of(
        max(1, args.repeat // 4),
        lambda: solve_ivp(
            ode, (0.0, t_end), y0, method="DOP853", rtol=RTOL, atol=atol, max_step=max_step
        ),
    )
    t_sim, result = best_of(args.repeat, lambda: _core.simulate(problem))
    diff = np.max(np.abs(sol.y[:, -1] - y_core) / (atol + RTOL * np.abs(y_core)))

    rows = [
        ("core rkf78 (Rust loop)", t_core, len(t) - 1, nfev_core),
        ("SciPy DOP853 on the core's f", t_scipy, len(sol.t) - 1, sol.nfev),
        ("core full simulation", t_sim, result["n_steps"], result["n_fevals"]),
    ]
    print(f"hvp_009, rtol {RTOL:g}, atol {ATOL:g} (scaled), t_end {t_end:g} s")
    attitude = case.core_dict()["models"]["attitude"]
    print(f"max step {max_step:g} s (the case's), no events, {len(y0)} states ({attitude} form)")
    print(f"{'':32s} {'time':>10s} {'steps':>6s} {'f-evals':>8s} {'per f-eval':>11s}")
    for name, secs, steps, nfev in rows:
        per_eval = secs / nfev * 1e6
        print(f"{name:32s} {secs * 1e3:8.3f} ms {steps:6d} {nfev:8d} {per_eval:8.3f} us")
    print(f"SciPy / core ratio: {t_scipy / t_core:.1f}x")
    print(f"end-state difference, in units of the tolerance: {diff:.2f}")


if __name__ == "__main__":
    main()
