"""Studies from Python: `sabotsep.sweep()` and `sabotsep.montecarlo()`.

Each builds a study (the design's rows of one case), runs it through the
study runner (`run_study`) on the chosen executor and returns a
`StudyResult`. In memory by default; with `out=` the chunks go to that folder
as they finish, and the folder ends as `sabotsep sweep`/`montecarlo --out`
leaves it (the command line calls these functions). Running the same call
again with the same `out` continues a stopped study, or returns a finished
one without running it again (`resume=True`, the default).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from sabotsep.case import Case, load_case
from sabotsep.files import COMMAND_LINE, PYTHON, FolderOptions, OutputFolder
from sabotsep.study.defaults import DEFAULT_CHUNK, DEFAULT_SEED, DEFAULT_STATIONS_M
from sabotsep.study.designs import Axis, _number, grid_design, lhs_design, option, parse_vary
from sabotsep.study.paths import CasePatcher, StudyError, canonical
from sabotsep.study.result import (
    CONVERGENCE_PNG,
    STATISTICS_JSON,
    TABLES,
    StudyFailed,
    StudyResult,
    StudyWarning,
)
from sabotsep.study.run import Study, run_study
from sabotsep.study.store import ChunkStore
from sabotsep.units import format_quantity, is_pint_quantity

Vary = str | Sequence[str] | Mapping[str, Any]
Distances = Sequence[float | str] | None


def sweep(
    case: Case | str | Path,
    vary: Vary,
    *,
    design: str = "grid",
    samples: int | None = None,
    seed: int | None = None,
    overrides: Mapping[str, Any] | None = None,
    stations: Distances = None,
    chunk: int = DEFAULT_CHUNK,
    client: Any = None,
    workers: int | None = None,
    threads: int | None = None,
    out: str | Path | None = None,
    overwrite: bool = False,
    resume: bool = True,
    progress: bool = True,
    executor: Any = None,
    options: FolderOptions = PYTHON,
) -> StudyResult:
    """Run a case over a design of field values.

    `vary`: each field and its values, as a mapping ``{"freestream.pressure":
    "370 torr:500 torr:5", "initial.pitch_rate": [0, 100, 200]}`` (a grid
    ``start:stop:count`` with units allowed on the ends, a list ``"a,b,c"``,
    or a sequence of numbers in the case's unit of the field or quantities),
    or ``"PATH=SPEC"`` strings as ``--vary`` takes them. `design`: "grid"
    (every combination) or "lhs" (a Latin hypercube of `samples` points over
    each field's range, seeded by `seed`). `case`: a Case, a built-in name or
    a case file (`overrides` applied as `simulate` applies them).
    `stations`: downrange distances of the per-station outputs (metres or
    lengths with a unit, "3 m"; default 1, 2, 4 m). Where it runs: the
    core's threads (`threads`, default all cores), `workers` local
    processes, or a Dask cluster (`client`: a distributed.Client or a
    scheduler address; needs the [cluster] extra); with either of these,
    `threads` is each chunk's core threads (default 1). `out`, `overwrite`,
    `resume`: the folder it is written to (see the module); `progress`: a
    progress bar (terminal or notebook). Bad input raises StudyError (a
    ValueError) before anything runs; a study of which every run failed
    raises StudyFailed. `executor`: instead of client/workers/threads, a
    function returning an executor of `sabotsep.study.executors` (closed
    after the study); `options`: how folder messages name the options."""
    if chunk < 1:
        raise StudyError(f"chunk = {chunk}: expected at least 1 run per chunk")
    python = options != COMMAND_LINE  # how messages name the arguments
    name = {n: option(n, python) for n in ("design", "samples", "vary", "seed")}
    resolved = _case(case, overrides)
    patcher = CasePatcher(resolved)
    axes = _axes(vary, patcher, python)
    used_seed = DEFAULT_SEED if seed is None else seed
    if design == "lhs":
        if samples is None:
            raise StudyError(f"{name['design']} lhs needs {name['samples']} N")
        rows = lhs_design(axes, samples, used_seed, python)
    elif design == "grid":
        for given, value in (("samples", samples), ("seed", seed)):
            if value is not None:
                raise StudyError(
                    f"{name[given]} is for {name['design']} lhs; "
                    f"a grid is every combination of its {name['vary']} values"
                )
        rows = grid_design(axes, python)
    else:
        raise StudyError(f"design {design!r}: expected 'grid' or 'lhs'")
    extra = {"design": design, "seed": used_seed}
    study = Study("sweep", patcher, rows, _stations(stations), chunk, extra)
    return _execute(
        study,
        [],
        out,
        overwrite,
        resume,
        progress,
        _executor(executor, client, workers, threads),
        options,
    )


def montecarlo(
    case: Case | str | Path,
    perturb: str | Path | Sequence[Any] | None = None,
    *,
    samples: int,
    seed: int = DEFAULT_SEED,
    discard: str = "asymmetric",
    plates: Distances = (),
    overrides: Mapping[str, Any] | None = None,
    stations: Distances = None,
    chunk: int = DEFAULT_CHUNK,
    client: Any = None,
    workers: int | None = None,
    threads: int | None = None,
    out: str | Path | None = None,
    overwrite: bool = False,
    resume: bool = True,
    progress: bool = True,
    executor: Any = None,
    options: FolderOptions = PYTHON,
) -> StudyResult:
    """A Monte Carlo discard study: `samples` draws of the perturbed fields,
    sample i drawn from its own stream (`seed`, i), so a sample is the same
    whatever the count, the executor or the order (`seed` defaults to
    `sabotsep.study.defaults.DEFAULT_SEED`, and study.json records it).

    `perturb`: a TOML/JSON perturbation file, or a list of entries
    ``{"path": "initial.pitch_rate", "distribution": "normal", "std": "5
    rad/s"}`` (docs/study.md); None: the default release asymmetries.
    `discard`: "asymmetric" (default) or "symmetric". `plates`: witness
    plates (distances, added to the stations) whose dispersion the
    statistics and `plot.dispersion` give. The other arguments as `sweep`'s."""
    from sabotsep.study import montecarlo as mc

    if chunk < 1:
        raise StudyError(f"chunk = {chunk}: expected at least 1 run per chunk")
    if discard not in ("asymmetric", "symmetric"):
        raise StudyError(f"discard {discard!r}: expected 'asymmetric' or 'symmetric'")
    base = _case(case, overrides)
    if perturb is None:
        perturbations = mc.default_perturbations(base.petal.petal_count(), discard)
    elif isinstance(perturb, str | Path):
        perturbations = mc.load_perturbations(perturb)
    else:
        perturbations = mc.parse_perturbations(list(perturb))
    patcher = CasePatcher(mc.monte_carlo_case(base, discard))
    rows = mc.sample_rows(perturbations, patcher, seed, samples, options != COMMAND_LINE)
    plates_m = _distances(plates, "plates")
    stations_m = _stations(stations)
    stations_m += [x for x in plates_m if x not in stations_m]
    extra = {
        "seed": seed,
        "perturbations": [[p.path, p.distribution, p.params] for p in perturbations],
    }
    study = Study("montecarlo", patcher, rows, stations_m, chunk, extra)
    return _execute(
        study, plates_m, out, overwrite, resume, progress,
        _executor(executor, client, workers, threads), options,
    )  # fmt: skip


# ---------------------------------------------------------------- running


def _execute(
    study: Study,
    plates_m: list[float],
    out: str | Path | None,
    overwrite: bool,
    resume: bool,
    progress: bool,
    make_executor: Callable[[], Any],
    options: FolderOptions,
) -> StudyResult:
    """Everything is checked before anything is written: the rows (by the
    case layer), the folder policy, then the executor (a scheduler is
    reached); a forced folder is cleared only then."""
    study.patcher.validate(study.rows)
    definition = study.definition()
    where = Path(out) if out is not None else None
    resume = resume and not overwrite  # overwrite=True starts again
    if where is not None:
        folder = OutputFolder(where, study.kind, force=overwrite, resume=resume, options=options)
        folder.check()
    start = time.perf_counter()
    executor = make_executor()
    try:
        if where is None:
            frame = run_study(study, None, executor, progress=progress)
            return _finish(study, frame, definition, plates_m, start, progress)
        with folder:
            store = ChunkStore(where, definition, resume, options)
            written = len(store.done()) == study.n_chunks and _written(study.kind, where)
            frame = run_study(study, where, executor, progress=progress, store=store)
            return _finish(study, frame, definition, plates_m, start, progress, where, not written)
    finally:
        executor.close()


def _written(kind: str, out: Path) -> bool:
    """A finished study's files are all in the folder (a rerun rewrites nothing)."""
    names = [f"{TABLES[kind]}.parquet", f"{TABLES[kind]}.csv"]
    names += [STATISTICS_JSON, CONVERGENCE_PNG] if kind == "montecarlo" else []
    return all((out / name).is_file() for name in names)


def _finish(
    study: Study,
    frame: Any,
    definition: dict[str, Any],
    plates_m: list[float],
    start: float,
    progress: bool,
    out: Path | None = None,
    write: bool = False,
) -> StudyResult:
    """The result, run in `out` (None: in memory); `write`: its files written there."""
    result = StudyResult(
        study.kind,
        frame,
        study.patcher.case,
        definition,
        plates_m,
        out,
        time.perf_counter() - start,
        progress,
    )
    if write and out is not None:
        result.save_table(out)
    failed = result.failed
    if failed:
        first = frame["error"].dropna().iloc[0]
        if failed == len(frame):
            raise StudyFailed(f"every run of the study failed; the first: {first}", result)
        warnings.warn(f"{failed} of {len(frame)} runs failed; the first: {first}", StudyWarning, 3)
    if write and out is not None and study.kind == "montecarlo":
        result.save_statistics(out)
    return result


def _executor(executor: Any, client: Any, workers: int | None, threads: int | None) -> Any:
    """A maker of the executor, called once the folder is checked."""
    from sabotsep.study import executors

    chosen = {"executor": executor, "client": client, "workers": workers, "threads": threads}
    unused = executors.unused_choice(n for n, v in chosen.items() if v is not None)
    if unused is not None:
        raise StudyError(
            f"{unused[0]}= with {unused[1]}=: the {unused[1]} would leave {unused[0]} unused; "
            "give one place to run (threads= combines with client= or workers=)"
        )
    for name in ("workers", "threads"):
        if chosen[name] is not None and chosen[name] < 1:
            raise StudyError(f"{name} = {chosen[name]}: expected at least 1")
    if executor is not None:
        return executor
    if client is not None:
        return lambda: executors.DaskExecutor(client, threads_per_task=threads)
    if workers is not None:
        return lambda: executors.ProcessExecutor(workers, threads)
    return lambda: executors.ThreadExecutor(threads)


# ---------------------------------------------------------------- arguments


def _case(case: Case | str | Path, overrides: Mapping[str, Any] | None) -> Case:
    if isinstance(case, Case):
        return case.with_overrides(dict(overrides)) if overrides else case
    return load_case(case, overrides)


def _axes(vary: Vary, patcher: CasePatcher, python: bool) -> list[Axis]:
    items: list[Any]
    if isinstance(vary, str):
        items = [vary]
    elif isinstance(vary, Mapping):
        items = list(vary.items())
    else:
        items = list(vary)
    if not items:
        raise StudyError(f"{option('vary', python)}: expected at least one field and its values")
    axes = []
    for item in items:
        if isinstance(item, str):
            axes.append(parse_vary(item, patcher, python))
            continue
        path, spec = item
        if isinstance(spec, str):
            axes.append(parse_vary(f"{path}={spec}", patcher, python))
            continue
        path = canonical(path)
        unit = patcher.unit_of(path)
        where = f"{option('vary', python)} {path}"
        values = tuple(_number(_text(v), unit, where) for v in spec)
        if not values:
            raise StudyError(f"{where}: expected at least one value")
        axes.append(Axis(path, values, unit))
    return axes


def _text(value: Any) -> str:
    return format_quantity(value) if is_pint_quantity(value) else str(value)


def _distances(values: Distances, what: str) -> list[float]:
    """Distances in metres: numbers of metres or lengths with a unit."""
    from sabotsep.units import UnitError, parse_quantity, to_si

    out = []
    for value in values or ():
        try:
            metres = (
                float(value)
                if isinstance(value, int | float)
                else to_si(parse_quantity(value, "length"), "length")
            )
        except UnitError as err:
            raise StudyError(f"{what}: {value!r}: {err}") from None
        if not (0 <= metres < float("inf")):
            raise StudyError(f"{what}: {value!r}: expected a distance ≥ 0")
        out.append(metres)
    return out


def _stations(stations: Distances) -> list[float]:
    return _distances(stations, "stations") if stations else list(DEFAULT_STATIONS_M)
