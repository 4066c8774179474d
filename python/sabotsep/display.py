"""How a case and a result show themselves in a notebook or a terminal: a
one-line repr, an HTML table (`_repr_html_`) and the text of `.info()`.

Each is drawn from one list of (label, value) rows per object, so the three
forms cannot disagree. Reads the objects; computes nothing.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

import numpy as np

from sabotsep.plotting import display_unit
from sabotsep.units import display_quantity

if TYPE_CHECKING:
    from sabotsep.case import Case
    from sabotsep.results import SimulationResult

Rows = list[tuple[str, str]]


def _q(value: Any) -> str:
    return display_quantity(value) if hasattr(value, "units") else str(value)


def _scaled(value: float | None, si_unit: str) -> str:
    if value is None or not np.isfinite(value):
        return "—"
    factor, unit = display_unit([value], si_unit)
    return f"{value / factor:.4g} {unit}"


# ---------------------------------------------------------------- case


def case_rows(case: Case) -> Rows:
    fs, petal, sol = case.freestream, case.petal, case.solver
    state = [f"p = {_q(fs.pressure)}"]
    state += [f"T = {_q(fs.temperature)}"] if fs.temperature is not None else []
    state += [f"ρ = {_q(fs.density)}"] if fs.density is not None else []
    end = sol.end_time if sol.end_time is not None else sol.end_distance
    rows: Rows = [
        ("case", case.meta.name),
        ("description", case.meta.description or "—"),
        (
            "projectile",
            f"V = {_q(case.projectile.velocity)}, rod radius {_q(case.projectile.rod_radius)}",
        ),
        ("freestream", ", ".join(state)),
        (
            "petals",
            f"{petal.petal_count()} petals, mass {_petal_mass(case)} each, "
            f"mass properties {petal.mass_properties}",
        ),
        ("discard", case.simulation.discard),
        ("models", f"preset {case.models.preset}"),
        ("solver", f"{sol.method or 'preset method'}, to {_q(end) if end is not None else '—'}"),
    ]
    return rows


def _petal_mass(case: Case) -> str:
    if case.petal.mass is not None:
        return _q(case.petal.mass)
    return f"{case.petal_geometry()['mass_properties']['mass']:.4g} kg (computed)"


def case_repr(case: Case) -> str:
    petal = case.petal
    return (
        f"<Case {case.meta.name}: {petal.petal_count()} petals, "
        f"V = {_q(case.projectile.velocity)}, p = {_q(case.freestream.pressure)}, "
        f"{case.simulation.discard} discard, preset {case.models.preset}>"
    )


# ---------------------------------------------------------------- result


def _name(result: SimulationResult) -> str:
    if result.case is not None:
        return result.case.meta.name
    return str(result.summary.get("case") or "run")


def result_rows(result: SimulationResult) -> Rows:
    s = result.summary
    t, x = result.columns["t_s"], result.columns["x_m"]
    petals = [b for b in result.bodies if b != "rod"]
    rows: Rows = [
        ("case", _name(result)),
        ("status", "finished" if result.ok else f"failed: {result.error}"),
        ("bodies", ", ".join(result.bodies)),
        (
            "outputs",
            f"{len(t)} rows, t = 0 to {_scaled(float(t.max()), 's')}, x to {float(x.max()):.4g} m",
        ),
    ]
    if s.get("n_steps") is not None:
        rows.append(
            (
                "steps",
                f"{s['n_steps']} accepted ({s.get('n_cut', '?')} ended at a load switch),"
                f" {s.get('n_rejected', '?')} rejected",
            )
        )
    rows.append(("lift-off", _scaled(s.get("lift_off_first_t_s"), "s")))
    free = s.get("free_flight_first_x_m")
    rows.append(("free flight", "not reached" if free is None else f"from x = {free:.4g} m"))
    for name in petals:
        last = result.body(name).iloc[-1]
        rows.append(
            (
                f"{name} at the end",
                f"dr = {1e3 * last['dr_m']:.4g} mm, α = {last['alpha_deg']:.4g}°, "
                f"regime {last['regime']}",
            )
        )
    if "rod_jump_angle_rad" in s:
        speed = s.get("rod_transverse_velocity_m_s") or {}
        rate = s.get("rod_angular_rate_rad_s") or {}
        rows.append(
            (
                "rod disturbance",
                f"jump angle {_scaled(s['rod_jump_angle_rad'], 'rad')}, transverse velocity "
                f"{_scaled(speed.get('magnitude'), 'm/s')}, angular rate "
                f"{_scaled(rate.get('magnitude'), 'rad/s')}",
            )
        )
    if s.get("run_time_s") is not None:
        rows.append(("run time", _scaled(s["run_time_s"], "s")))
    return rows


def result_repr(result: SimulationResult) -> str:
    petals = sum(b != "rod" for b in result.bodies)
    rod = " + rod" if "rod" in result.bodies else ""
    free = result.summary.get("free_flight_first_x_m")
    where = f", free flight from x = {free:.3g} m" if free is not None else ""
    status = "finished" if result.ok else "failed"
    return (
        f"<SimulationResult {_name(result)}: {status}, {petals} petals{rod}, "
        f"{len(result.columns['t_s'])} rows{where}>"
    )


# ---------------------------------------------------------------- forms


def html_table(title: str, rows: Rows) -> str:
    body = "".join(
        f"<tr><th style='text-align:left;padding-right:1em'>{html.escape(k)}</th>"
        f"<td style='text-align:left'>{html.escape(v)}</td></tr>"
        for k, v in rows
    )
    caption = f"<caption style='text-align:left'><b>{html.escape(title)}</b></caption>"
    return f"<table>{caption}{body}</table>"


def text_table(title: str, rows: Rows) -> str:
    width = max(len(k) for k, _ in rows)
    return "\n".join([title] + [f"  {k:<{width}}  {v}" for k, v in rows])
