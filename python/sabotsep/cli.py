"""The ``sabotsep`` command line: list, show and run cases; write reports."""

from __future__ import annotations

import argparse
import importlib
import json
import logging
import os
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

from sabotsep import __version__, _core
from sabotsep.case import Case, CaseError, CaseWarning, list_cases, load_case
from sabotsep.extras import MissingExtra, require
from sabotsep.files import OutputError, OutputFolder, OutputRefused
from sabotsep.results import SimulationResult

EXIT_OK = 0
EXIT_RUN_FAILED = 1  # the integration stopped with an error
EXIT_BAD_INPUT = 2  # bad case, bad --set, bad arguments (argparse also uses 2)
EXIT_INTERRUPTED = 130  # Ctrl-C (128 + SIGINT)

log = logging.getLogger("sabotsep")


class UsageError(ValueError):
    """A command-line argument that cannot be used."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sabotsep", description="Sabot separation: petal trajectories after muzzle exit."
    )
    parser.add_argument("--version", action="version", version=f"sabotsep {__version__}")
    verbosity_arguments(parser)
    commands = Subcommands(parser.add_subparsers(dest="command"))

    commands.add_parser("cases", help="list the built-in cases")

    def case_arguments(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("case", help="a built-in case name (see 'sabotsep cases') or a .toml")
        sub.add_argument("--preset", choices=("original", "modified"), help="models preset")
        sub.add_argument(
            "--set",
            dest="overrides",
            action="append",
            default=[],
            metavar="PATH=VALUE",
            help='override a field, e.g. --set freestream.pressure="430 torr"',
        )

    show = commands.add_parser("show", help="print the resolved case as TOML")
    case_arguments(show)
    commands.add_parser(
        "schema",
        help="print the case file's JSON Schema (for editors), e.g. sabotsep schema > case.json",
    )
    draw = commands.add_parser(
        "draw",
        help="draw the petal's section and front view, each dimension labelled by its "
        "case field, e.g. sabotsep draw hvp_009 -o petal.png",
    )
    case_arguments(draw)
    draw.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("petal.png"),
        help="image file (default petal.png)",
    )
    force_argument(draw)

    run = commands.add_parser("run", help="simulate a case and write its outputs")
    case_arguments(run)
    run.add_argument("--out", type=Path, help="output directory (default runs/<case>)")
    force_argument(run)
    run.add_argument("--plot", action="store_true", help="also write trajectory.png")
    run.add_argument("--view", action="store_true", help="also write view.html")
    add_plotly_option(run)
    add_view_parser(commands)
    add_study_parsers(commands, case_arguments)
    add_deck_and_new_commands(commands)
    add_analysis_commands(commands, case_arguments)

    report = commands.add_parser("report", help="rerun a study and write it as an HTML report")
    report_arguments(report)
    readings = commands.add_parser(
        "readings",
        help="run every open reading of the paper on a case (docs/model.md §14)",
        description="Run the default reading, each alternative one at a time and the cross "
        "product of scoop loading × contact; write readings.csv, "
        "trends.csv and readings.png. Example: sabotsep readings hvp_009 --out runs/readings",
    )
    readings.add_argument("case", help="a built-in case name (see 'sabotsep cases') or a .toml")
    readings.add_argument(
        "--out", type=Path, help="output directory (default runs/<case>-readings)"
    )
    examples = commands.add_parser(
        "examples", help="copy the example input files (decks, a synthetic measurement file)"
    )
    examples.add_argument("--out", type=Path, default=Path("examples"), help="default examples")
    force_argument(examples)
    return parser


# One example per subcommand, shown at the end of its --help.
EXAMPLES = {
    "cases": "sabotsep cases",
    "show": "sabotsep show hvp_009 --preset original > hvp_009_original.toml",
    "schema": "sabotsep schema > sabotsep-case.schema.json",
    "draw": "sabotsep draw hvp_016 -o hvp_016_petal.png",
    "run": 'sabotsep run hvp_015 --set freestream.pressure="430 torr" --out runs/015 --plot',
    "report": "sabotsep report paper --out report --data hvp_009=shots_009.csv",
    "readings": "sabotsep readings hvp_009 --out runs/readings",
    "examples": "sabotsep examples --out sabotsep-examples",
    "sweep": "sabotsep sweep hvp_009 --vary freestream.pressure=370torr:500torr:5 --out runs/sweep",
    "montecarlo": "sabotsep montecarlo hvp_009 --samples 200 --seed 1 --plate 3m --out runs/mc",
    "plot": "sabotsep plot runs/sweep --x freestream.pressure --y free_flight_last_x_m",
    "view": 'sabotsep view runs/hvp_009 --plate 1m --plate "118 in"',
    "deck": "sabotsep deck import modified.deck -o case.toml",
    "new": "sabotsep new -o my_sabot.toml --from hvp_009",
    "analytic": "sabotsep analytic hvp_009 --out runs/analytic",
    "compare": "sabotsep compare hvp_009 --data hvp_009_synthetic --out runs/cmp",
    "calibrate": "sabotsep calibrate hvp_009 --data hvp_009_synthetic --fit pulse_factor",
}


class Subcommands:
    """The subcommands' parsers: each one takes -q / -v and shows its example."""

    def __init__(self, action: Any) -> None:
        self.action = action

    def add_parser(self, name: str, **kwargs: Any) -> argparse.ArgumentParser:
        kwargs.setdefault("epilog", f"example:\n  {EXAMPLES[name]}")
        kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
        sub: argparse.ArgumentParser = self.action.add_parser(name, **kwargs)
        verbosity_arguments(sub)
        return sub


def verbosity_arguments(sub: argparse.ArgumentParser) -> None:
    """-q / -v, accepted before or after the subcommand (logging levels)."""
    sub.add_argument("-q", "--quiet", action="count", default=argparse.SUPPRESS, help="errors only")
    sub.add_argument(
        "-v", "--verbose", action="count", default=argparse.SUPPRESS, help="more detail"
    )


def force_argument(sub: argparse.ArgumentParser) -> None:
    sub.add_argument(
        "--force",
        action="store_true",
        help="write into a folder that holds files: the previous command's outputs there "
        "(listed in its .sabotsep-outputs.json) are removed first, other files kept",
    )


def positive_int(option: str) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number ≥ 1") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number ≥ 1")
        return value

    parse.__name__ = option  # argparse names the option in its message
    return parse


def distance(text: str) -> float:
    """A distance in metres: a length with any unit ('3m', '118 in') or a bare
    number of metres."""
    from sabotsep.units import UnitError, parse_quantity, to_si

    try:
        value = float(text)
    except ValueError:
        try:
            value = to_si(parse_quantity(text, "length"), "length")
        except UnitError as err:
            raise argparse.ArgumentTypeError(f"{text!r}: {err}") from None
    if not (value >= 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text!r}: expected a distance ≥ 0")
    return value


def duration(text: str) -> float:
    """A time in seconds: a time with any unit ('10 s', '500 ms') or a bare number of seconds."""
    from sabotsep.units import UnitError, parse_quantity, to_si

    try:
        value = float(text)
    except ValueError:
        try:
            value = to_si(parse_quantity(text, "time"), "time")
        except UnitError as err:
            raise argparse.ArgumentTypeError(f"{text!r}: {err}") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text!r}: expected a time > 0")
    return value


def add_study_parsers(commands: Any, case_arguments: Callable[[Any], None]) -> None:
    """The sweep, montecarlo and plot subcommands (docs/study.md)."""
    from sabotsep.study.defaults import DEFAULT_CHUNK, DEFAULT_SEED, DEFAULT_STATIONS_M

    stations = ", ".join(f"{d:g}" for d in DEFAULT_STATIONS_M)

    def scale_out(sub: argparse.ArgumentParser, command: str) -> None:
        sub.add_argument(
            "--out", type=Path, help=f"output directory (default runs/<case>-{command})"
        )
        force_argument(sub)
        sub.add_argument(
            "--workers", type=positive_int("--workers"), help="local processes (default: threads)"
        )
        sub.add_argument(
            "--threads",
            type=positive_int("--threads"),
            help="core threads per chunk (default: all cores; 1 per worker process or Dask task)",
        )
        where = sub.add_mutually_exclusive_group()
        where.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://HOST:PORT")
        where.add_argument(
            "--scheduler-file",
            type=Path,
            help="Dask scheduler file (as written by dask-scheduler --scheduler-file, "
            "dask-jobqueue or dask-mpi)",
        )
        sub.add_argument(
            "--connect-timeout",
            type=duration,
            metavar="TIME",
            help="with --scheduler or --scheduler-file: give up on an unreachable "
            "scheduler after this long (default 10 s)",
        )
        sub.add_argument(
            "--chunk",
            type=positive_int("--chunk"),
            default=DEFAULT_CHUNK,
            help=f"runs per chunk (default {DEFAULT_CHUNK})",
        )
        sub.add_argument("--resume", action="store_true", help="continue a stopped study")
        sub.add_argument(
            "--station",
            dest="stations",
            type=distance,
            action="append",
            metavar="DISTANCE",
            help="downrange distance for displacement outputs, e.g. --station 3m "
            f"(a bare number is metres; repeatable; default {stations} m)",
        )

    sweep = commands.add_parser("sweep", help="run a design over case fields")
    case_arguments(sweep)
    sweep.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="PATH=SPEC",
        required=True,
        help="a field and its values: start:stop:count (370torr:500torr:5) or a list a,b,c; "
        "repeatable (a grid is their product)",
    )
    sweep.add_argument(
        "--design", choices=("grid", "lhs"), default="grid", help="grid (default) or lhs"
    )
    sweep.add_argument(
        "--samples", type=positive_int("--samples"), help="points of a Latin hypercube (lhs)"
    )
    sweep.add_argument(
        "--seed", type=int, help=f"seed of a Latin hypercube (lhs; default {DEFAULT_SEED})"
    )
    scale_out(sweep, "sweep")

    mc = commands.add_parser("montecarlo", help="Monte Carlo discard study")
    case_arguments(mc)
    mc.add_argument("--samples", type=int, required=True, help="number of samples, e.g. 200")
    mc.add_argument(
        "--seed",
        type=int,
        default=DEFAULT_SEED,
        help=f"seed of the draws (default {DEFAULT_SEED}; written to study.json)",
    )
    mc.add_argument(
        "--perturb", type=Path, help="TOML/JSON perturbation file (default: docs/study.md)"
    )
    mc.add_argument(
        "--discard",
        choices=("asymmetric", "symmetric"),
        default="asymmetric",
        help="discard of every sample (default asymmetric)",
    )
    mc.add_argument(
        "--plate",
        dest="plates",
        type=distance,
        action="append",
        default=[],
        metavar="DISTANCE",
        help="dispersion on a witness plate at this distance, e.g. --plate 3m (repeatable; "
        "added to the stations)",
    )
    scale_out(mc, "montecarlo")

    plot = commands.add_parser("plot", help="plot a study output against an input")
    plot.add_argument("dir", type=Path, help="a sweep or montecarlo output directory")
    plot.add_argument("--x", required=True, help="an input column")
    plot.add_argument("--y", required=True, help="an output column")
    plot.add_argument("--file", type=Path, help="image file (default DIR/X_vs_Y.png)")


def add_view_parser(commands: Any) -> None:
    view = commands.add_parser("view", help="write RESULT_DIR/view.html and witness plates")
    view.add_argument("result_dir", type=Path, help="an output directory of 'sabotsep run'")
    force_argument(view)
    view.add_argument(
        "--plate",
        dest="plates",
        type=distance,
        action="append",
        default=[],
        metavar="DISTANCE",
        help="a witness plate at this downrange distance, e.g. --plate 3m (repeatable)",
    )
    add_plotly_option(view)


def add_plotly_option(sub: argparse.ArgumentParser) -> None:
    sub.add_argument(
        "--plotly",
        choices=("inline", "directory"),
        help="inline (default): plotly.js inside view.html, which opens offline on its own; "
        "directory: plotly.min.js written once beside it, a much smaller page "
        "(e.g. --plotly directory)",
    )


def add_deck_and_new_commands(commands: Any) -> None:
    """`sabotsep deck import|export` (legacy AVCO decks) and `sabotsep new`."""
    deck = commands.add_parser("deck", help="import or export a legacy AVCO input deck")
    actions = deck.add_subparsers(dest="deck_action", required=True, help="import or export")
    layout_help = "deck layout (default: detected on import, the case's on export)"
    to_case = actions.add_parser("import", help="read a deck, write a case file")
    to_case.add_argument(
        "deck", help="the deck file, or a built-in example (modified.deck, original.deck)"
    )
    to_case.add_argument("-o", "--output", type=Path, required=True, help="case .toml to write")
    to_case.add_argument("--layout", choices=("original", "modified"), help=layout_help)
    to_case.add_argument("--name", help="case name (default: the deck's file name)")
    to_case.add_argument(
        "--side-faces", metavar="CASE", help="take the side faces from this case (e.g. hvp_009)"
    )
    to_deck = actions.add_parser("export", help="write a case as a deck")
    to_deck.add_argument("case", help="a built-in case name or a .toml")
    to_deck.add_argument("-o", "--output", type=Path, required=True, help="deck file to write")
    to_deck.add_argument("--layout", choices=("original", "modified"), help=layout_help)

    new = commands.add_parser("new", help="build a case interactively")
    new.add_argument("-o", "--output", type=Path, default=Path("case.toml"), help="case file")
    new.add_argument("--from", dest="start", default="hvp_009", help="case giving the defaults")
    new.add_argument("--force", action="store_true", help="replace an existing output file")


def report_arguments(sub: argparse.ArgumentParser) -> None:
    sub.add_argument("study", choices=("paper",), help="paper: Guillot & Reinecke 1995, §5")
    sub.add_argument("--out", type=Path, required=True, help="directory for index.html")
    force_argument(sub)
    sub.add_argument(
        "--data",
        action="append",
        default=[],
        metavar="[CASE=]FILE",
        help="measurement CSV to overlay; CASE= puts its points on that case's figure "
        "(otherwise each point's shot names its case); repeatable",
    )


def add_analysis_commands(commands: Any, case_arguments: Callable[[Any], None]) -> None:
    """The analytic, compare and calibrate subcommands (paper §4, §5)."""
    data_help = (
        "measurement CSV file, or the name of a built-in example "
        "(hvp_009_synthetic; 'sabotsep examples' copies them out)"
    )
    sub = commands.add_parser("analytic", help="the paper's analytical model (§4) of a case")
    case_arguments(sub)
    sub.add_argument("--out", type=Path, help="output directory (default runs/<case>-analytic)")
    force_argument(sub)
    sub = commands.add_parser("compare", help="overlay models on measurements")
    case_arguments(sub)
    sub.add_argument("--data", required=True, help=data_help)
    sub.add_argument("--out", type=Path, help="output directory (default runs/<case>-compare)")
    force_argument(sub)
    sub.add_argument(
        "--models", default="modified,original,analytic", help="comma-separated model names"
    )
    sub.add_argument(
        "--drop-outside",
        action="store_true",
        help="leave out measured points beyond a model's run (otherwise they are an error)",
    )
    sub = commands.add_parser("calibrate", help="fit model parameters to measurements")
    case_arguments(sub)
    sub.add_argument("--data", required=True, help=data_help)
    sub.add_argument("--fit", required=True, help="parameters, e.g. pulse_factor,underside_factor")
    sub.add_argument("--out", type=Path, help="output directory (default runs/<case>-calibrate)")
    force_argument(sub)


def say(args: argparse.Namespace, text: str) -> None:
    """A command's report on stdout (what it found, what it wrote); -q
    leaves errors only. `cases`, `show` and `schema` print their content
    whatever -q says."""
    if not getattr(args, "quiet", 0):
        print(text)


def _out_dir(args: argparse.Namespace, suffix: str = "") -> Path:
    return args.out if args.out is not None else Path("runs") / (Path(args.case).stem + suffix)


def output_folder(args: argparse.Namespace, path: Path, command: str, **kw: Any) -> OutputFolder:
    """The one folder policy (sabotsep.files): locked, refused when it holds
    files unless --force (or --resume), a forced write replacing only what
    the previous command wrote."""
    return OutputFolder(
        path,
        command,
        force=getattr(args, "force", False),
        resume=getattr(args, "resume", False),
        **kw,
    )


def command_analytic(args: argparse.Namespace) -> int:
    from sabotsep.analytic import AnalyticModelError, analytic, write_analytic

    case = prepare_case(args)
    try:
        result = analytic(case)
    except AnalyticModelError as err:
        print(f"sabotsep: analytical model failed: {err}", file=sys.stderr)
        return EXIT_RUN_FAILED
    out_dir = _out_dir(args, "-analytic")
    with output_folder(args, out_dir, "analytic"):
        write_analytic(result, out_dir)
    c = result.constants
    say(
        args,
        f"analytical model of {result.case_name}: P0 = {c['P0_Pa']:.4g} Pa, "
        f"P2 = {c['P2_Pa']:.4g} Pa, M_t = {c['M_t_N_m']:.4g} N m, "
        f"F_radial = {c['F_radial_N']:.4g} N; truncation error {result.truncation_error:.2g} m",
    )
    say(args, f"outputs written to {out_dir}")
    return EXIT_OK


def _load_data(path: str) -> Any:
    from sabotsep.examples import example_path
    from sabotsep.measurements import MeasurementError, load_measurements

    try:
        return load_measurements(example_path(path, "measurements"))
    except MeasurementError as err:
        raise UsageError(str(err)) from None


def command_compare(args: argparse.Namespace) -> int:
    from sabotsep.compare import (
        CompareError,
        PointsOutside,
        compare,
        parse_models,
        write_comparison,
    )

    case = prepare_case(args)
    data = _load_data(args.data)
    try:
        models = parse_models(args.models)
    except CompareError as err:
        raise UsageError(str(err)) from None
    try:
        result = compare(case, data, models, drop_outside=args.drop_outside)
    except PointsOutside as err:
        raise UsageError(str(err)) from None
    except CompareError as err:
        print(f"sabotsep: {err}", file=sys.stderr)
        return EXIT_RUN_FAILED
    for note in result.dropped:
        log.warning(f"left out (--drop-outside): {note}")
    out_dir = _out_dir(args, "-compare")
    with output_folder(args, out_dir, "compare"):
        write_comparison(result, out_dir)
    say(args, result.table().to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    say(args, f"outputs written to {out_dir}")
    return EXIT_OK


def command_calibrate(args: argparse.Namespace) -> int:
    from sabotsep.calibrate import (
        CalibrationError,
        calibrate,
        make_parameter,
        write_calibration,
    )

    case = prepare_case(args)
    data = _load_data(args.data)
    names = [n.strip() for n in args.fit.split(",") if n.strip()]
    if not names:
        raise UsageError("--fit: name at least one parameter, e.g. --fit pulse_factor")
    try:
        for name in names:
            make_parameter(case, name)
    except CalibrationError as err:
        raise UsageError(f"--fit: {err}") from None
    try:
        result = calibrate(case, data, names)
    except CalibrationError as err:
        print(f"sabotsep: calibration failed: {err}", file=sys.stderr)
        return EXIT_RUN_FAILED
    out_dir = _out_dir(args, "-calibrate")
    with output_folder(args, out_dir, "calibrate"):
        write_calibration(result, out_dir)
    for p, v, s in zip(result.parameters, result.values, result.uncertainties, strict=True):
        say(args, f"{p.path} = {v:.6g} ± {s:.2g} {p.unit} (was {p.initial:.6g})")
    for when, m in (("before", result.before), ("after", result.after)):
        say(
            args,
            f"{when}: radial RMS {m['dr']['rms']:.4g} mm, angular RMS {m['alpha']['rms']:.4g} deg",
        )
    say(args, f"reduced chi2 {result.chi2 / result.dof:.3g}; outputs written to {out_dir}")
    return EXIT_OK


def parse_overrides(items: list[str]) -> dict[str, str]:
    overrides = {}
    for item in items:
        path, sep, value = item.partition("=")
        if not sep or not path.strip():
            raise UsageError(f"bad --set {item!r}: expected PATH=VALUE")
        overrides[path.strip()] = value.strip()
    return overrides


def prepare_case(args: argparse.Namespace) -> Case:
    """The case named on the command line, with --preset and --set applied
    before it is validated (so that --set can repair a file)."""
    overrides: dict[str, Any] = {}
    if args.preset is not None:
        overrides["models.preset"] = args.preset
    overrides.update(parse_overrides(args.overrides))
    return load_case(args.case, overrides)


def simulate_function() -> Callable[[Case], SimulationResult]:
    # Looked up at call time so that tests can stand in a fake module.
    return importlib.import_module("sabotsep.simulation").simulate


def command_cases() -> int:
    cases = list_cases()
    width = max(len(name) for name, _ in cases)
    for name, description in cases:
        print(f"{name:<{width}}  {description}")
    return EXIT_OK


def command_show(args: argparse.Namespace) -> int:
    print(prepare_case(args).show_toml(), end="")
    return EXIT_OK


def command_schema() -> int:
    import json

    print(json.dumps(Case.model_json_schema(), indent=2, ensure_ascii=False))
    return EXIT_OK


def command_draw(args: argparse.Namespace) -> int:
    from sabotsep.draw import petal_figure
    from sabotsep.plotting import save_figure

    case = prepare_case(args).resolved()
    path: Path = args.output
    if path.exists() and not args.force:
        raise UsageError(f"{path} exists: pass --force to replace it")
    save_figure(petal_figure(case), path)
    say(args, f"wrote {path}")
    return EXIT_OK


def command_run(args: argparse.Namespace) -> int:
    case = prepare_case(args).resolved()
    out_dir = _out_dir(args)
    output_folder(args, out_dir, "run").check()  # refused before the run, not after
    if args.plotly is not None and not args.view:
        raise UsageError("--plotly: is for --view (how view.html carries plotly.js)")
    if args.view:
        require("plotly")  # the [view] extra, also before the run
    try:
        result = simulate_function()(case)
    except (CaseError, _core.ProblemError):  # bad input (the core names the field): exit 2
        raise
    except Exception as err:  # the core's errors carry their own message
        print(f"sabotsep: simulation failed: {err}", file=sys.stderr)
        return EXIT_RUN_FAILED
    from sabotsep.files import COMMAND_LINE

    if result.case is None:  # a stand-in simulate (tests) may leave it unset
        result.case = case
    with output_folder(args, out_dir, "run"):
        result.save(out_dir, overwrite=args.force, plot=args.plot, options=COMMAND_LINE)
        say(args, run_summary(result, case))
        say(args, f"outputs written to {out_dir}")
        if args.view:
            write_view_outputs(args, out_dir, [])
    if result.error is not None:
        print(f"sabotsep: integration failed: {result.error}", file=sys.stderr)
        return EXIT_RUN_FAILED
    return EXIT_OK


def command_deck(args: argparse.Namespace) -> int:
    from sabotsep import deck
    from sabotsep.examples import example_path

    try:
        if args.deck_action == "import":
            source = example_path(str(args.deck), "decks")
            case = deck.import_deck(source, args.output, args.layout, args.side_faces, args.name)
            layout = (case.legacy or {}).get("layout")  # an imported case keeps its deck's
            say(args, f"case {case.meta.name} ({layout} deck) written to {args.output}")
        else:
            deck.export_deck(args.case, args.output, args.layout)
            say(args, f"deck written to {args.output}")
    except deck.DeckError as err:
        raise UsageError(str(err)) from None
    return EXIT_OK


def command_new(args: argparse.Namespace) -> int:
    from sabotsep.builder import run_builder

    return run_builder(args.output, args.start, force=args.force)


def command_report(args: argparse.Namespace) -> int:
    """Rerun the paper's study and write DIR/index.html with its figures."""
    from sabotsep.measurements import MeasurementError
    from sabotsep.report import build_paper_report
    from sabotsep.report.paper import data_files

    files = data_files(args.data)
    for item in files:
        if not item.path.is_file():
            raise UsageError(f"--data {str(item)!r}: no such file {str(item.path)!r}")
    try:
        with output_folder(args, args.out, "report"):
            index = build_paper_report(args.out, files, progress=not getattr(args, "quiet", 0))
    except MeasurementError as err:  # names the file, line and column
        raise UsageError(str(err)) from None
    say(args, f"report written to {index}")
    return EXIT_OK


def command_readings(args: argparse.Namespace) -> int:
    """The readings study of one case (report/readings.py)."""
    from sabotsep.report.readings import readings

    out = _out_dir(args, "-readings")
    with output_folder(args, out, "readings"):  # refused before the runs, not after
        study = readings(args.case)
        paths = study.save(out)
    trends = study.trends()
    default = trends[trends["reading"] == "default"]
    say(args, f"{len(study.runs)} readings of {args.case} in {study.seconds:.1f} s")
    for _, row in default.iterrows():
        say(args, f"  default reading, trend {row['trend']}: {row['verdict']}")
    say(args, "written: " + ", ".join(str(p) for p in paths))
    return EXIT_OK


def run_summary(result: SimulationResult, case: Case) -> str:
    """Steps taken, where each petal reached free flight, final r and α per
    body: all read from the run's summary (docs/model.md §7.5.1)."""
    summary = result.summary
    method = case.run_choices()["method"]
    lines = [f"case {case.meta.name} (preset {case.models.preset}, {method})"]
    steps = f"steps: {summary.get('n_steps', 'unknown')}"
    if summary.get("n_cut") is not None and summary.get("n_rejected") is not None:
        steps += (
            f" ({summary['n_cut']} ended at a load switch, {summary['n_rejected']} rejected;"
            f" {summary.get('n_fevals')} evaluations)"
        )
    lines.append(steps)
    petals = summary.get("petals", {})
    for name, final in summary.get("final", {}).items():
        where = ""
        if name in petals:
            t, x = petals[name]["free_flight_t_s"], petals[name]["free_flight_x_m"]
            where = (
                f"free flight from x = {x:.4g} m (t = {1e3 * t:.4g} ms); "
                if t is not None
                else "no free flight; "
            )
        lines.append(
            f"  {name}: {where}final r = {1e3 * final['r_m']:.4g} mm, "
            f"alpha = {final['alpha_deg']:.4g} deg at x = {final['x_m']:.4g} m"
        )
    lines += case.computed_notes()
    check = result.summary.get("mass_properties_check")
    if check:
        keys = ("mass", "cg_radius", "cg_axial", "ixx", "iyy", "izz", "iyz", "side_face_area")
        diffs = ", ".join(f"{k} {100 * check[k]:+.1f} %" for k in keys if check.get(k) is not None)
        lines.append(
            f"given mass properties against the geometry at {check['density_kg_m3']:g} kg/m3 "
            f"(computed - given)/given: {diffs}; the masses match at "
            f"{check['matching_density_kg_m3']:.4g} kg/m3"
        )
    return "\n".join(lines)


def _check_study_options(args: argparse.Namespace) -> None:
    """Refused before anything runs: an option given that another would
    leave unused (where the study runs: sabotsep.study.executors.unused_choice)."""
    from sabotsep.study.executors import cluster_address, unused_choice

    chosen = [n for n in ("scheduler", "scheduler_file", "workers", "threads") if getattr(args, n)]
    unused = unused_choice(chosen)
    if unused is not None:
        used, over = (f"--{n.replace('_', '-')}" for n in unused)
        raise UsageError(f"{used} with {over}: {over} runs the chunks, so {used} would be unused")
    if args.resume and args.force:
        raise UsageError(
            "--resume with --force: --force starts the study again, so --resume would be unused"
        )
    on_scheduler = args.scheduler_file or cluster_address(args.scheduler, args.workers)
    if args.connect_timeout is not None and not on_scheduler:
        raise UsageError(
            "--connect-timeout: is for --scheduler or --scheduler-file (no scheduler was given)"
        )


def _study_executor(args: argparse.Namespace) -> Any:
    from sabotsep.study.executors import make_executor

    if args.scheduler_file is not None and not args.scheduler_file.is_file():
        raise UsageError(f"--scheduler-file {args.scheduler_file}: no such file")
    return make_executor(
        workers=args.workers,
        scheduler=args.scheduler,
        threads=args.threads,
        scheduler_file=str(args.scheduler_file) if args.scheduler_file else None,
        connect_timeout=args.connect_timeout,
    )


class StudyStopped(Exception):
    """Ctrl-C during a study: its finished chunks are on disk."""

    def __init__(self, out: Path) -> None:
        super().__init__(
            f"interrupted; the finished chunks are kept in {out}: rerun the same command "
            "with --resume to continue"
        )


def _study_arguments(args: argparse.Namespace) -> dict[str, Any]:
    """What sweep and montecarlo share: where the study runs and is written.
    The executor is made by the study function once the folder is checked."""
    from sabotsep.files import COMMAND_LINE

    return {
        "stations": args.stations,
        "chunk": args.chunk,
        "out": args.out,
        "overwrite": args.force,
        "resume": args.resume,
        "progress": getattr(args, "quiet", 0) == 0,
        "executor": lambda: _study_executor(args),
        "options": COMMAND_LINE,
    }


def _run_study_command(run: Callable[[], Any], args: argparse.Namespace) -> Any:
    """Run the study function and say what it wrote (`sabotsep.study.api`)."""
    from sabotsep.study.result import TABLES, StudyFailed

    try:
        result = run()
    except KeyboardInterrupt:
        raise StudyStopped(args.out) from None
    except StudyFailed as err:
        _say_table(args, err.result, args.out / TABLES[err.result.kind])
        raise
    _say_table(args, result, args.out / TABLES[result.kind])
    return result


def _say_table(args: argparse.Namespace, result: Any, table: Path) -> None:
    say(args, f"{len(result.table)} runs ({result.failed} failed) written to {table}.parquet, .csv")


def command_sweep(args: argparse.Namespace) -> int:
    from sabotsep.study.api import sweep

    args.out = _out_dir(args, "-sweep")
    _check_study_options(args)
    case = prepare_case(args)
    _run_study_command(
        lambda: sweep(
            case,
            args.vary,
            design=args.design,
            samples=args.samples,
            seed=args.seed,
            **_study_arguments(args),
        ),
        args,
    )
    return EXIT_OK


def command_montecarlo(args: argparse.Namespace) -> int:
    from sabotsep.study.api import montecarlo
    from sabotsep.study.result import CONVERGENCE_PNG, STATISTICS_JSON

    args.out = _out_dir(args, "-montecarlo")
    _check_study_options(args)
    case = prepare_case(args)
    _run_study_command(
        lambda: montecarlo(
            case,
            args.perturb,
            samples=args.samples,
            seed=args.seed,
            discard=args.discard,
            plates=list(args.plates),
            **_study_arguments(args),
        ),
        args,
    )
    say(args, f"statistics in {args.out / STATISTICS_JSON}, convergence plot {CONVERGENCE_PNG}")
    plates = json.loads((args.out / STATISTICS_JSON).read_text(encoding="utf-8")).get("plates", {})
    for label, plate in plates.items():
        say(args, f"plate at {label}: " + (plate.get("png") or "too few crossings for a picture"))
    return EXIT_OK


def command_plot(args: argparse.Namespace) -> int:
    import pandas as pd

    from sabotsep.study.plots import plot_xy

    for table in ("results", "samples"):
        path = args.dir / f"{table}.parquet"
        if path.exists():
            break
    else:
        raise UsageError(f"{args.dir}: no results.parquet or samples.parquet")
    frame = pd.read_parquet(path)
    units = json.loads((args.dir / "study.json").read_text(encoding="utf-8")).get("inputs", {})
    safe = f"{args.x}_vs_{args.y}".replace("/", "_").replace("[", "_").replace("]", "")
    out = args.file or args.dir / f"{safe}.png"
    plot_xy(frame, args.x, args.y, out, units.get(args.x, ""))
    say(args, f"plot written to {out}")
    return EXIT_OK


STUDY_COMMANDS = {
    "sweep": command_sweep,
    "montecarlo": command_montecarlo,
    "plot": command_plot,
}


def write_view_outputs(args: argparse.Namespace, result_dir: Path, plates: list[float]) -> None:
    from sabotsep.view import ViewError, write_view

    try:
        with output_folder(args, result_dir, "view", option="view", adds=VIEW_OUTPUTS):
            mode = (
                {} if args.plotly is None else {"plotly": args.plotly}
            )  # else write_view's default
            paths = write_view(result_dir, plates, **mode)
    except ViewError as err:
        raise UsageError(str(err)) from None
    for path in paths.values():
        say(args, f"wrote {path}")


# What `view` adds to a run's folder: refused over these, not over the run's files.
VIEW_OUTPUTS = ("view.html", "plate_*.png")


def command_view(args: argparse.Namespace) -> int:
    if not args.result_dir.is_dir():
        raise UsageError(f"view {args.result_dir}: no such folder (an output folder of 'run')")
    write_view_outputs(args, args.result_dir, list(args.plates))
    return EXIT_OK


def command_examples(args: argparse.Namespace) -> int:
    from sabotsep.examples import copy_examples

    with output_folder(args, args.out, "examples"):
        for path in copy_examples(args.out):
            say(args, f"wrote {path}")
    return EXIT_OK


class _StderrHandler(logging.Handler):
    """One line per message on the current sys.stderr (tests swap it)."""

    def emit(self, record: logging.LogRecord) -> None:
        level = "" if record.levelno == logging.INFO else f"{record.levelname.lower()}: "
        print(f"sabotsep: {level}{record.getMessage()}", file=sys.stderr)


def _configure_logging(args: argparse.Namespace) -> logging.Handler:
    level = logging.WARNING - 10 * getattr(args, "verbose", 0) + 10 * getattr(args, "quiet", 0)
    handler = _StderrHandler()
    log.addHandler(handler)
    log.setLevel(max(logging.DEBUG, min(level, logging.ERROR)))
    log.propagate = False
    return handler


def _warn_once(seen: set[str]) -> Callable[..., None]:
    def show(message: Any, category: Any, *_: Any, **__: Any) -> None:
        text = str(message)
        if text not in seen:  # the same case validated again warns again: print it once
            seen.add(text)
            log.warning(text)

    return show


COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "cases": lambda args: command_cases(),
    "show": lambda args: command_show(args),
    "schema": lambda args: command_schema(),
    "draw": lambda args: command_draw(args),
    "readings": lambda args: command_readings(args),
    "run": lambda args: command_run(args),
    "sweep": lambda args: command_sweep(args),
    "montecarlo": lambda args: command_montecarlo(args),
    "plot": lambda args: command_plot(args),
    "report": lambda args: command_report(args),
    "view": lambda args: command_view(args),
    "analytic": lambda args: command_analytic(args),
    "compare": lambda args: command_compare(args),
    "calibrate": lambda args: command_calibrate(args),
    "deck": lambda args: command_deck(args),
    "new": lambda args: command_new(args),
    "examples": lambda args: command_examples(args),
}


def main(argv: list[str] | None = None) -> int:
    """The command's exit code: 0 done, 1 a run or a write failed, 2 bad input,
    130 interrupted."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # --help, --version, or an argument argparse refused
        return done.code if isinstance(done.code, int) else EXIT_BAD_INPUT
    if args.command is None:
        parser.print_help()
        return EXIT_OK
    handler = _configure_logging(args)
    with warnings.catch_warnings():  # restores showwarning afterwards
        warnings.simplefilter("always", CaseWarning)
        warnings.showwarning = _warn_once(set())
        try:
            return COMMANDS[args.command](args)
        except (CaseError, UsageError, OutputRefused, ValueError, MissingExtra) as err:
            log.error(str(err))
            return EXIT_BAD_INPUT
        except OutputError as err:  # a full disk, a read-only folder: one line
            log.error(str(err))
            return EXIT_RUN_FAILED
        except StudyStopped as err:
            log.error(str(err))
            return EXIT_INTERRUPTED
        except KeyboardInterrupt:
            log.error("interrupted")
            return EXIT_INTERRUPTED
        except BrokenPipeError:  # the reader left (`sabotsep schema | head`): stop quietly
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_RUN_FAILED
        except RuntimeError as err:  # an unreachable scheduler, a failed study setup
            if getattr(args, "verbose", 0):
                log.exception(str(err))
            else:
                log.error(str(err))
            return EXIT_RUN_FAILED
        finally:
            log.removeHandler(handler)


if __name__ == "__main__":
    sys.exit(main())
