"""The report page: one self-contained index.html, figures as PNG files beside it
(referenced relatively), the resolved case of every run in cases/. Nothing is
fetched at view time."""

from __future__ import annotations

import platform
from html import escape
from pathlib import Path
from string import Template
from typing import Any

from sabotsep.case import Case
from sabotsep.files import write_text
from sabotsep.plotting import save_figure
from sabotsep.report.figures import draw_all
from sabotsep.report.paper import (
    NOT_REPRODUCED,
    REPRODUCED,
    Run,
    Study,
)
from sabotsep.report.readings import CROSSED, TRENDS, WHY_NOT

INDEX = "index.html"
CASES_DIR = "cases"

PAGE = Template("""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>sabotsep: Guillot &amp; Reinecke 1995, the numerical study rerun</title>
<style>
body { font-family: sans-serif; max-width: 62rem; margin: 1.5rem auto; padding: 0 1rem;
       line-height: 1.4; color: #222; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.92rem; }
th, td { border: 1px solid #bbb; padding: 0.25rem 0.5rem; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.reproduced { background: #dff3df; }
.not-reproduced { background: #f8dcdc; }
.not-evaluated { background: #eee; }
figure { margin: 1rem 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
code, pre { background: #f6f6f6; padding: 0 0.2rem; }
.note { color: #555; font-size: 0.9rem; }
</style>
</head>
<body>
<h1>The paper's numerical study, rerun</h1>
<p>Guillot &amp; Reinecke 1995, <em>A Numerical and Experimental Investigation of Sabot
Separation Dynamics</em>, §5: Figure 9 (time-stepping schemes) and Figures 10–13 (modified
code, original code and analytical model for three sabots), with the paper's qualitative
claims measured on these runs. sabotsep $version, generated $started in $seconds s.
Regenerate with <code>$command</code>.</p>
$notes
<h2 id="claims">The paper's claims</h2>
<p>Each criterion was fixed before the runs; nothing was tuned to make a claim hold.
"Last station": $station_rule</p>
$claims
<h2 id="figure9">Figure 9: time-stepping schemes, HVP_009 at 380 torr</h2>
<p>The old code's 5th-order scheme with step doubling/halving and the new error-controlled
scheme with the 2nd, 5th, 6th, 7th and 8th-order Fehlberg pairs, all at the same
tolerance ($tolerance) and with the modified code's models. The paper's "n-th order"
names the Fehlberg pair n(n+1), which propagates its n-th order solution: 2nd → rkf23,
5th → rkf56, 6th → rkf67, 7th → rkf78, 8th → rkf89.</p>
$figure9
<h2 id="comparisons">Figures 10–13: the models side by side</h2>
<p>Radial and angular displacement of one petal (all petals of a symmetric discard move
alike). $data_note</p>
$comparisons
$readings
<h2 id="provenance">Provenance</h2>
$provenance
</body>
</html>
""")


def _table(
    header: list[str],
    rows: list[list[str]],
    row_classes: list[str] | None = None,
    table_id: str = "",
) -> str:
    """An HTML table; cells are HTML already (escape text before)."""
    head = "".join(f"<th>{h}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        cls = f' class="{row_classes[i]}"' if row_classes else ""
        body.append(f"<tr{cls}>" + "".join(f"<td>{cell}</td>" for cell in row) + "</tr>")
    ident = f' id="{table_id}"' if table_id else ""
    return f"<table{ident}><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _num(value: float | int | str, fmt: str = "") -> str:
    return f'<span class="num">{format(value, fmt)}</span>'


def _figure(path: Path, caption: str) -> str:
    return (
        f'<figure><img src="{escape(path.name)}" alt="{escape(caption)}">'
        f"<figcaption>{escape(caption)}</figcaption></figure>"
    )


def _verdict_class(verdict: str) -> str:
    return {REPRODUCED: "reproduced", NOT_REPRODUCED: "not-reproduced"}.get(
        verdict, "not-evaluated"
    )


def claims_html(study: Study) -> str:
    rows = [
        [
            escape(c.claim),
            escape(c.source),
            escape(c.criterion),
            "<br>".join(escape(n) for n in c.numbers),
            f"<strong>{escape(c.verdict)}</strong>",
        ]
        for c in study.claims
    ]
    classes = [_verdict_class(c.verdict) for c in study.claims]
    return _table(
        ["claim", "where", "criterion", "numbers", "verdict"], rows, classes, "claims-table"
    )


def _run_error(run: Run) -> str:
    return "" if run.result.error is None else f" (stopped: {escape(run.result.error)})"


def figure9_html(study: Study, figures: dict[str, Path]) -> str:
    fig9 = study.figure9
    capped = {s.key: r for s, r in fig9.capped}
    rows = [
        [
            escape(s.label) + _run_error(r),
            f"<code>{escape(s.method)}</code>",
            escape(s.controller),
            _num(r.steps),
            _num(r.rejected),
            _num(r.steps + r.rejected),
            _num(r.fevals),
            _num(1e3 * r.seconds, ".1f"),
            _num(capped[s.key].steps),
            _num(s.paper_steps),
        ]
        for s, r in fig9.runs
    ]
    steps = _table(
        [
            "scheme",
            "pair",
            "controller",
            "accepted steps",
            "rejected steps",
            "all attempts",
            "RHS evaluations",
            "run time (ms)",
            f"accepted steps, largest step {escape(fig9.case_max_step)}",
            "paper's time steps",
        ],
        rows,
        table_id="steps-table",
    )
    sweep_rows = []
    for i, (s, _) in enumerate(fig9.runs):
        cells = [escape(s.label), f"<code>{escape(s.method)}</code>"]
        for _, pairs in fig9.sweep:
            run = pairs[i][1]
            cells.append(_num(f"{run.steps} ({run.rejected})"))
        sweep_rows.append(cells)
    sweep = _table(
        ["scheme", "pair"] + [f"rtol = {rtol:g}" for rtol, _ in fig9.sweep],
        sweep_rows,
        table_id="sweep-table",
    )
    spread = (
        f"<p>Largest difference between any two schemes' curves at one downrange distance: "
        f"Δr {1e3 * fig9.spread_dr_m:.3g} mm (of {1e3 * fig9.largest_dr_m:.3g} mm), "
        f"α {fig9.spread_alpha_deg:.3g}° (of {fig9.largest_alpha_deg:.3g}°).</p>"
    )
    return (
        _figure(figures["figure9a"], "Figure 9a: radial displacement by scheme")
        + _figure(figures["figure9b"], "Figure 9b: angular displacement by scheme")
        + spread
        + "<h3>Steps taken</h3>"
        "<p>The comparison runs set the largest step to the run's length, so that the "
        "controller alone sets the step; the column before the paper's gives the accepted "
        f"steps with a largest step of {escape(fig9.case_max_step)}, which then binds for "
        "every scheme.</p>"
        + steps
        + _figure(figures["figure9c"], "Figure 9: steps taken, here and in the paper")
        + "<p>Supplement: accepted (rejected) steps at tighter tolerances, atol scaled with "
        "rtol, largest step lifted as above. Not used by any claim.</p>" + sweep
    )


def comparisons_html(study: Study, figures: dict[str, Path]) -> str:
    parts = []
    for c in study.comparisons:
        n = c.shot.figure
        x = c.station_x_m
        rows = []
        runs = [("modified code", c.modified), ("original code", c.original)]
        for label, run in runs:
            if run is None:
                continue
            dr, alpha = run.curve.at(x)
            rows.append(
                [escape(label) + _run_error(run), _num(1e3 * dr, ".2f"), _num(alpha, ".2f")]
            )
        if c.analytic is not None:
            dr, alpha = c.analytic.at(x)
            rows.append(["analytical model", _num(1e3 * dr, ".2f"), _num(alpha, ".2f")])
        else:
            why = escape(c.analytic_error) if c.analytic_error else "not available"
            rows.append(["analytical model", why, why])
        missing = (
            ""
            if c.shot.with_original
            else (
                "<p class='note'>No original-code run: the paper did not model this sabot's "
                "three-segment scoop with the original code.</p>"
            )
        )
        measured = f"<p class='note'>{len(c.measured)} measured points.</p>" if c.measured else ""
        parts.append(
            f"<h3 id='figure{n}'>{escape(c.shot.title)}</h3>"
            + missing
            + _figure(figures[f"figure{n}a"], f"Figure {n}a: radial displacement by model")
            + _figure(figures[f"figure{n}b"], f"Figure {n}b: angular displacement by model")
            + f"<p>At the last station, x = {x:.3f} m ({x / 0.3048:.2f} ft):</p>"
            + _table(["model", "Δr (mm)", "α (deg)"], rows, table_id=f"station-table-{n}")
            + measured
        )
    return "".join(parts)


def readings_html(study: Study, out_dir: Path) -> str:
    """The open readings of the paper (docs/model.md §14): their spread and the
    trends' verdicts under each."""
    found = study.readings
    if found is None:
        return ""
    figure = out_dir / "readings.png"
    save_figure(found.figure(), figure)
    labels = [label for label, _ in TRENDS]
    rows, classes = [], []
    for r in found.runs:
        row = r.row()
        verdicts = [r.claims[index].verdict for _, index in TRENDS]
        rows.append(
            [escape(r.reading.name)]
            + [_num(row[key], ".2f") for key in ("dr_mm@end", "alpha_deg@end")]
            + [
                _num(row["free_flight_x_m"], ".3f") if row["free_flight_x_m"] else "never",
                _num(row["n_steps"]),
            ]
            + [f"<span class='{_verdict_class(v)}'>{escape(v)}</span>" for v in verdicts]
        )
        classes.append("" if all(v == REPRODUCED for v in verdicts) else "not-evaluated")
    table = _table(
        [
            "reading (what differs from the default)",
            "Δr at end (mm)",
            "α at end (deg)",
            "free flight from x (m)",
            "steps",
        ]
        + [escape(x) for x in labels],
        rows,
        classes,
        "readings-table",
    )
    crossed = " × ".join(key.replace("_", " ") for key in CROSSED)
    default = ", ".join(f"{k} = {v}" for k, v in found.default.choices.items())
    failing = found.failing_under_default()
    verdict = (
        "Under the default reading every trend is reproduced."
        if not failing
        else "Under the default reading ("
        + escape(default)
        + ") these trends are not reproduced: "
        + "; ".join(
            f"<b>{escape(label)}</b> — {escape(WHY_NOT.get(label, 'see docs/model.md §14.2'))}"
            for label in failing
        )
        + " (docs/model.md §14.2)."
    )
    return (
        f"<h2 id='readings'>The paper's open readings, {escape(found.case)}</h2>"
        "<p>Each reading the paper leaves open is a named model choice (docs/model.md §14). "
        "The default reading, every alternative one at a time, and the cross product of "
        f"{escape(crossed)}; each with the trends measured by "
        "the criteria of the claims above. Regenerate alone with "
        f"<code>sabotsep readings {escape(found.case)} --out DIR</code>.</p>"
        f"<p>{verdict}</p>"
        + _figure(figure, "The spread of every reading around the default")
        + table
    )


def _case_file(run: Run) -> str:
    return f"{CASES_DIR}/{run.key}.toml"


def write_cases(study: Study, out_dir: Path) -> None:
    """The resolved case of every run, each rerunnable with `sabotsep run FILE`."""
    folder = out_dir / CASES_DIR
    folder.mkdir(parents=True, exist_ok=True)
    for run in study.runs:
        header = (
            f"# {run.key}: {run.label} (sabotsep {study.version}).\n"
            f"# Rerun with: sabotsep run {run.key}.toml\n\n"
        )
        write_text(out_dir / _case_file(run), header + run.case.to_toml())


def _settings(case: Case) -> dict[str, Any]:
    """A case's model and solver choices by dotted field, as run."""
    choices = case.run_choices()
    models = {"preset": choices["preset"], **choices["models"], "attitude": choices["attitude"]}
    return {f"models.{k}": v for k, v in models.items()} | {
        f"solver.{k}": choices[k] for k in ("method", "controller", "propagate")
    }


def provenance_html(study: Study, command: str) -> str:
    # every choice as the core resolves it from the preset
    modified = _settings(study.comparisons[0].modified.case)
    original_run = study.comparisons[0].original
    original = _settings(original_run.case) if original_run else {}
    variant_rows = [
        [f"<code>{escape(key)}</code>", escape(str(value)), escape(str(original.get(key, "")))]
        for key, value in modified.items()
    ]
    variants = _table(["setting", "modified code", "original code"], variant_rows)
    run_rows = []
    for run in study.runs:
        case = run.case.to_dict()
        solver = case["solver"] | run.case.run_choices()
        run_rows.append(
            [
                f'<a href="{escape(_case_file(run))}">{escape(run.key)}</a>',
                escape(run.case.meta.name),
                escape(case["freestream"]["pressure"]),
                escape(case["models"]["preset"]),
                f"<code>{escape(solver['method'])}</code> / {escape(solver['controller'])}",
                escape(f"rtol {solver.get('rtol', '')}, atol {solver.get('atol', '')}"),
                _num(1e3 * run.seconds, ".1f"),
                "finished" if run.result.error is None else escape(run.result.error),
            ]
        )
    runs = _table(
        [
            "run (resolved case)",
            "case",
            "pressure",
            "preset",
            "method / controller",
            "tolerance",
            "run time (ms)",
            "status",
        ],
        run_rows,
        table_id="runs-table",
    )
    data = (
        "measurements from " + ", ".join(f"<code>{escape(str(d))}</code>" for d in study.data)
        if study.data
        else "no measurement file"
    )
    return (
        f"<p>sabotsep {escape(study.version)}, Python {escape(platform.python_version())}, "
        f"{escape(platform.machine())}; {data}. Started {escape(study.started)}; "
        f"{len(study.runs)} simulations in {study.seconds:.2f} s.</p>"
        f"<p>Regenerate: <code>{escape(command)}</code>. Each case file below is the "
        "run's resolved case (every model choice and solver setting explicit); "
        "<code>sabotsep run FILE</code> reruns it alone.</p>"
        "<h3>Model variants</h3>"
        "<p>The modified code is the preset <code>modified</code>; the original code "
        "the preset <code>original</code> (docs/case.md, [models]). Figure 9 keeps the "
        "modified models and changes only the solver.</p>" + variants + "<h3>Runs</h3>" + runs
    )


def write_report(study: Study, out_dir: str | Path) -> Path:
    """Write index.html, its figures and the runs' case files into out_dir."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    command = study.command(out_dir)
    figures = draw_all(study, out)
    write_cases(study, out)
    solver = study.figure9.runs[0][1].case.to_dict()["solver"]
    analytic_missing = any(c.analytic is None for c in study.comparisons)
    notes = (
        "<p class='note'>This sabotsep has no analytical model (sabotsep.analytic): its "
        "curves and the claims about it are marked not available / not evaluated.</p>"
        if analytic_missing
        else ""
    )
    failed = [r for r in study.runs if r.result.error is not None]
    if failed:
        notes += (
            "<p class='note'>Runs that stopped early: "
            + ", ".join(escape(f"{r.key}: {r.result.error}") for r in failed)
            + "</p>"
        )
    if study.unplaced:
        shots = sorted({p.shot for p in study.unplaced})
        notes += (
            f"<p class='note'>{len(study.unplaced)} measured points are on no figure: their "
            f"shot ({escape(', '.join(shots))}) names no case of the study; give the file as "
            "<code>--data CASE=FILE</code>.</p>"
        )
    page = PAGE.substitute(
        version=escape(study.version),
        started=escape(study.started),
        seconds=f"{study.seconds:.2f}",
        command=escape(command),
        notes=notes,
        station_rule=(
            "the farthest measured station inside every model's range, or without "
            "measurements the end of the range every model covers."
        ),
        claims=claims_html(study),
        tolerance=escape(f"rtol = {solver.get('rtol')}, atol = {solver.get('atol')}"),
        figure9=figure9_html(study, figures),
        data_note=(
            "Measured points are from the file given with <code>--data</code>."
            if study.data
            else "No measurement file was given (<code>--data</code>): no measured points."
        ),
        comparisons=comparisons_html(study, figures),
        readings=readings_html(study, out),
        provenance=provenance_html(study, command),
    )
    index = out / INDEX
    write_text(index, page)
    return index
