"""A catalogue of bad inputs to the `sabotsep` command: case fields, case
files, command-line options, measurement files, decks, tableau files and
perturbation files. Each entry gives the command, the files it needs, the
exit code the CLI documents (2 bad input, 1 a failed run) and a word the
message must hold (the field, option or file it is about).

`test_bad_inputs.py` runs every entry in-process and sorts the outcomes:
clean (documented code, the word named), unclear (refused, but not as
documented), crash (a traceback) or silent (exit 0). Run this file as a
script for the tally.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Bad:
    id: str
    argv: tuple[str, ...]  # {dir} is the entry's own folder
    needle: str  # the message must contain this (case-insensitive)
    exit: int = 2
    files: dict[str, str | bytes] = field(default_factory=dict)


def _set(path: str, value: str, needle: str | None = None, case: str = "hvp_009") -> Bad:
    return Bad(
        f"set:{path}={value}",
        ("run", case, "--set", f"{path}={value}", "--out", "{dir}/out"),
        needle or path,
    )


# Quantity fields and a unit of their kind; `positive` ones refuse 0 and < 0.
QUANTITY_FIELDS = {
    "projectile.velocity": ("ft/s", "positive"),
    "projectile.rod_radius": ("ft", "positive"),
    "freestream.pressure": ("torr", "positive"),
    "freestream.density": ("slug/ft**3", "positive"),
    "freestream.speed_of_sound": ("ft/s", "positive"),
    "petal.base_angle": ("deg", "any"),
    "petal.underside_length": ("ft", "positive"),
    "petal.outer_length": ("ft", "positive"),
    "petal.mass": ("slug", "positive"),
    "petal.cg_radius": ("ft", "positive"),
    "petal.ixx": ("slug*ft**2", "positive"),
    "petal.iyy": ("slug*ft**2", "positive"),
    "petal.izz": ("slug*ft**2", "positive"),
    "petal.scoop_radii[1]": ("ft", "positive"),
    "petal.scoop_angles[0]": ("deg", "any"),
    "petal.side_faces[0].area": ("ft**2", "positive"),
    "solver.first_step": ("s", "positive"),
    "solver.output_interval": ("s", "positive"),
    "solver.end_time": ("s", "positive"),
    "petal.spin": ("rad/s", "any"),
}
WRONG_KIND = {"ft/s": "1 kg", "ft": "1 s", "torr": "1 m", "deg": "1 m", "s": "1 m"}


def case_field_entries() -> list[Bad]:
    out = []
    for path, (unit, check) in QUANTITY_FIELDS.items():
        wrong = WRONG_KIND.get(unit, "1 K")
        values = ["1", "abc", wrong, "true", '"inf ft"', "nan", "[1, 2]", '""']
        if check == "positive":
            values += [f'"-1 {unit}"', f'"0 {unit}"']
        values += [f'"1e999 {unit}"']
        out += [_set(path, v) for v in values]
    for path, values in {
        "freestream.gamma": ["1.0", "0.5", "inf", "nan", '"1.4 m"', "-inf"],
        "solver.rtol": ["0", "-1e-6", "inf", "nan", '"x"'],
        "solver.atol": ["0", "-1", "inf"],
        "solver.max_steps": ["0", "-5", "1.5", '"many"'],
        "models.pulse_factor": ["-1", "inf", "nan", '"big"'],
        "models.underside_factor": ["-0.5", "inf"],
        "models.preset": ['"fancy"', "3"],
        "models.scoop_geometry": ['"cubic"'],
        "models.newtonian": ['"modern"'],
        "models.attitude": ['"polar"'],
        "solver.method": ['"rk99"', '"missing.toml"', '"missing.json"'],
        "solver.controller": ['"fuzzy"'],
        "simulation.discard": ['"sideways"', "1"],
        "petal.count": ["1", "0", "-4", "3", '"four"'],
        "petal.mass_properties": ['"guessed"'],
    }.items():
        out += [_set(path, v) for v in values]
    out += [
        _set("petal.nonsense", "1", "nonsense"),
        _set("nosection.field", "1", "nosection"),
        _set("petal.scoop_radii[9]", '"1 ft"', "scoop_radii[9]"),
        _set("petal.scoop_angles", "[]", "scoop_angles"),
        _set("petal.scoop_radii", '["1 ft"]', "scoop_radii"),
        _set("petal.side_faces[0].radial", '"-1 ft"', "side_faces[0].radial"),
        # a first step larger than the largest step the case allows
        _set("solver.max_step", '"1e-5 s"', "first_step"),
        _set("freestream.pressure", '"1e308 atm"', "freestream.pressure"),
        _set("petal.zsep", '"1e308 mi"', "zsep"),
        _set("projectile.velocity", '"1e307 mi/s"', "velocity"),
        Bad("set:no-equals", ("show", "hvp_009", "--set", "petal.mass"), "--set"),
        Bad("set:empty-path", ("show", "hvp_009", "--set", "=1"), "--set"),
        Bad("set:bad-path", ("show", "hvp_009", "--set", "petal..mass=1"), "petal..mass"),
        Bad("set:index-on-scalar", ("show", "hvp_009", "--set", "petal.mass[0]=1"), "petal.mass"),
    ]
    return out


GOOD_CASE_HEAD = "[meta]\nname = 'x'\n"


def case_file_entries() -> list[Bad]:
    def file(name: str, content: str | bytes, needle: str) -> Bad:
        return Bad(
            f"case-file:{name}",
            ("run", "{dir}/case.toml", "--out", "{dir}/out"),
            needle,
            files={"case.toml": content},
        )

    return [
        file("empty", "", "meta"),
        file("not-toml", "this is [not toml", "TOML"),
        file("duplicate-key", "[meta]\nname='a'\nname='b'\n", "TOML"),
        file("latin1", b"[meta]\nname = '\xe9'\n", "offset"),
        file("binary", b"\x00\xff\xfe\x00", "offset"),
        file("only-meta", GOOD_CASE_HEAD, "projectile"),
        file("unknown-section", GOOD_CASE_HEAD + "[rocket]\nx = 1\n", "rocket"),
        file("inf-gamma", _hvp("gamma = 1.4", "gamma = inf"), "freestream.gamma"),
        file("nan-gamma", _hvp("gamma = 1.4", "gamma = nan"), "freestream.gamma"),
        file(
            "meta-not-table", _hvp('[meta]\nname = "hvp_009"', 'meta = 3\n[x]\nname = "a"'), "meta"
        ),
        file(
            "side-face-string",
            _hvp('area = "0.0029034 ft**2"', 'area = "big"'),
            "side_faces[0].area",
        ),
        file("array-for-mass", _hvp('mass = "3.125173e-3 slug"', "mass = [1, 2]"), "petal.mass"),
        file(
            "both-ends",
            _hvp('end_time = "2.25e-3 s"', 'end_time = "2 ms"\nend_distance = "3 m"'),
            "end_time",
        ),
        file("no-density-no-T", _hvp('density = "1.18305e-3 slug/ft**3"', ""), "density"),
        file(
            "profile-bad", _hvp('spin = "0 rad/s"', 'spin = "0 rad/s"\nprofile = [1, 2]'), "profile"
        ),
        Bad("case-file:missing", ("run", "{dir}/nope.toml"), "nope.toml"),
        Bad("case-file:a-folder", ("run", "{dir}/sub.toml"), "folder", files={"sub.toml/x": "1"}),
        Bad("case:unknown-builtin", ("run", "hvp_999"), "hvp_999"),
    ]


def _hvp(old: str, new: str) -> str:
    from importlib import resources

    text = (resources.files("sabotsep") / "cases" / "hvp_009.toml").read_text(encoding="utf-8")
    assert old in text, old
    return text.replace(old, new, 1)


def option_entries() -> list[Bad]:
    mc = ("montecarlo", "hvp_009", "--seed", "1", "--out", "{dir}/mc")
    sweep = ("sweep", "hvp_009", "--out", "{dir}/sw")
    vary = ("--vary", "freestream.pressure=370torr:500torr:2")
    out = []
    for option, values in {
        "--chunk": ["0", "-3", "x", "1.5"],
        "--workers": ["0", "-1", "two"],
        "--threads": ["0", "-2"],
        "--connect-timeout": ["0", "-1 s", "3 m", "soon"],
        "--station": ["abc", "-1m", "3 kg", "inf"],
    }.items():
        for v in values:
            out.append(Bad(f"mc:{option}={v}", (*mc, "--samples", "2", option, v), option))
    for v in ("0", "-5", "x"):
        out.append(Bad(f"mc:--samples={v}", (*mc, "--samples", v), "--samples"))
    out += [
        Bad("mc:--samples-huge", (*mc, "--samples", "1000000000000"), "--samples"),
        Bad(
            "mc:--seed-neg",
            ("montecarlo", "hvp_009", "--seed", "-1", "--samples", "2", "--out", "{dir}/mc"),
            "--seed",
        ),
        Bad(
            "mc:--seed-text",
            ("montecarlo", "hvp_009", "--seed", "abc", "--samples", "2", "--out", "{dir}/mc"),
            "--seed",
        ),
        Bad("mc:--plate-bad", (*mc, "--samples", "2", "--plate", "far"), "--plate"),
        Bad("mc:--plate-neg", (*mc, "--samples", "2", "--plate", "-3m"), "--plate"),
        Bad("mc:--discard", (*mc, "--samples", "2", "--discard", "both"), "--discard"),
        Bad("mc:--perturb-missing", (*mc, "--samples", "2", "--perturb", "{dir}/p.toml"), "p.toml"),
        Bad(
            "mc:--out-file",
            ("montecarlo", "hvp_009", "--seed", "1", "--samples", "2", "--out", "{dir}/f"),
            "not a folder",
            files={"f": "x"},
        ),
        Bad(
            "mc:--scheduler-file-missing",
            (*mc, "--samples", "2", "--scheduler-file", "{dir}/s.json"),
            "--scheduler-file",
        ),
        Bad(
            "mc:--scheduler-and-file",
            (*mc, "--samples", "2", "--scheduler", "tcp://x:1", "--scheduler-file", "s.json"),
            "--scheduler",
        ),
        Bad(
            "mc:unreachable",
            (*mc, "--samples", "2", "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "1 s"),
            "127.0.0.1:1",
            exit=1,
        ),
        Bad("mc:not-empty", (*mc, "--samples", "2"), "--force", files={"mc/old.csv": "x"}),
        # where to run: an option another one would leave unused is refused
        Bad(
            "mc:workers-with-scheduler",
            (*mc, "--samples", "2", "--workers", "2", "--scheduler", "tcp://x:1"),
            "--workers with --scheduler",
        ),
        Bad("mc:resume-and-force", (*mc, "--samples", "2", "--resume", "--force"), "--resume"),
        Bad(
            "mc:timeout-without-scheduler",
            (*mc, "--samples", "2", "--connect-timeout", "5 s"),
            "--connect-timeout",
        ),
        Bad(
            "sweep:seed-with-grid",
            (*sweep, "--vary", "freestream.pressure=370torr:380torr:2", "--seed", "5"),
            "--seed is for --design lhs",
        ),
        Bad("sweep:no-vary", sweep, "--vary"),
        Bad("sweep:vary-no-equals", (*sweep, "--vary", "freestream.pressure"), "--vary"),
        Bad(
            "sweep:vary-bad-count", (*sweep, "--vary", "freestream.pressure=1torr:2torr:0"), "count"
        ),
        Bad(
            "sweep:vary-text-count",
            (*sweep, "--vary", "freestream.pressure=1torr:2torr:x"),
            "count",
        ),
        Bad(
            "sweep:vary-two-colons",
            (*sweep, "--vary", "freestream.pressure=1torr:2torr"),
            "start:stop:count",
        ),
        Bad(
            "sweep:vary-wrong-unit",
            (*sweep, "--vary", "freestream.pressure=1m:2m:3"),
            "freestream.pressure",
        ),
        Bad("sweep:vary-unknown", (*sweep, "--vary", "petal.colour=1,2"), "colour"),
        Bad(
            "sweep:vary-huge",
            (*sweep, "--vary", "freestream.pressure=1torr:2torr:100000000000"),
            "count",
        ),
        Bad(
            "sweep:grid-huge",
            (
                *sweep,
                "--vary",
                "freestream.pressure=1torr:2torr:100000",
                "--vary",
                "initial.pitch_rate=0rad/s:1rad/s:100000",
            ),
            "runs",
        ),
        Bad("sweep:lhs-no-samples", (*sweep, *vary, "--design", "lhs"), "--samples"),
        Bad("sweep:grid-with-samples", (*sweep, *vary, "--samples", "3"), "--samples"),
        Bad("sweep:design", (*sweep, *vary, "--design", "sobol"), "--design"),
        Bad("sweep:--chunk0", (*sweep, *vary, "--chunk", "0"), "--chunk"),
        Bad(
            "sweep:--out-file",
            ("sweep", "hvp_009", *vary, "--out", "{dir}/f"),
            "not a folder",
            files={"f": "x"},
        ),
        Bad("run:--preset", ("run", "hvp_009", "--preset", "newest"), "--preset"),
        Bad(
            "run:--out-file",
            ("run", "hvp_009", "--out", "{dir}/f"),
            "not a folder",
            files={"f": "x"},
        ),
        Bad(
            "run:not-empty",
            ("run", "hvp_009", "--out", "{dir}/r"),
            "--force",
            files={"r/trajectory.csv": "x"},
        ),
        Bad("run:unknown-option", ("run", "hvp_009", "--colour", "red"), "--colour"),
        Bad("no-such-command", ("fly",), "fly"),
        Bad("view:missing", ("view", "{dir}/none"), "none"),
        Bad("view:not-a-run", ("view", "{dir}/empty"), "empty", files={"empty/x.txt": "x"}),
        Bad(
            "view:--plate",
            ("view", "{dir}/empty", "--plate", "3 kg"),
            "--plate",
            files={"empty/x.txt": "x"},
        ),
        Bad("plot:missing", ("plot", "{dir}/none", "--x", "a", "--y", "b"), "none"),
        Bad(
            "compare:--models",
            (
                "compare",
                "hvp_009",
                "--data",
                "hvp_009_synthetic",
                "--models",
                "best",
                "--out",
                "{dir}/c",
            ),
            "best",
        ),
        Bad(
            "compare:--models-empty",
            (
                "compare",
                "hvp_009",
                "--data",
                "hvp_009_synthetic",
                "--models",
                ",",
                "--out",
                "{dir}/c",
            ),
            "model",
        ),
        Bad("compare:missing-data", ("compare", "hvp_009", "--data", "{dir}/none.csv"), "none.csv"),
        Bad(
            "calibrate:--fit",
            (
                "calibrate",
                "hvp_009",
                "--data",
                "hvp_009_synthetic",
                "--fit",
                "colour",
                "--out",
                "{dir}/c",
            ),
            "colour",
        ),
        Bad(
            "report:--data-missing",
            ("report", "paper", "--out", "{dir}/r", "--data", "{dir}/none.csv"),
            "none.csv",
        ),
        Bad("report:study", ("report", "thesis", "--out", "{dir}/r"), "thesis"),
        Bad(
            "report:--out-file",
            ("report", "paper", "--out", "{dir}/f"),
            "not a folder",
            files={"f": "x"},
        ),
        Bad("new:-o-folder", ("new", "-o", "{dir}"), "folder"),
        Bad("new:-o-device", ("new", "-o", "/dev/null"), "regular file"),
        Bad("new:-o-exists", ("new", "-o", "{dir}/c.toml"), "--force", files={"c.toml": "x"}),
        Bad("new:--from", ("new", "-o", "{dir}/c.toml", "--from", "hvp_999"), "hvp_999"),
        Bad(
            "deck:import-missing",
            ("deck", "import", "{dir}/none.deck", "-o", "{dir}/c.toml"),
            "none.deck",
        ),
        Bad(
            "deck:import-to-device",
            ("deck", "import", "modified.deck", "-o", "/dev/null"),
            "regular file",
        ),
        Bad("deck:export-to-folder", ("deck", "export", "hvp_009", "-o", "{dir}"), "folder"),
        Bad(
            "deck:export-layout",
            ("deck", "export", "hvp_009", "-o", "{dir}/d", "--layout", "x"),
            "--layout",
        ),
        Bad(
            "deck:side-faces-from",
            ("deck", "import", "modified.deck", "-o", "{dir}/c.toml", "--side-faces", "hvp_999"),
            "hvp_999",
        ),
        Bad("deck:no-action", ("deck",), "deck"),
    ]
    return out


MEASUREMENT_HEADER = "shot,station,x [m],dr [mm],dr_unc [mm],alpha [deg],alpha_unc [deg],source\n"
ROW = "s1,1,1.0,1.0,0.2,1.0,0.1,xray\n"


def measurement_entries() -> list[Bad]:
    def csv(name: str, content: str | bytes, needle: str) -> Bad:
        return Bad(
            f"csv:{name}",
            ("compare", "hvp_009", "--data", "{dir}/m.csv", "--out", "{dir}/c"),
            needle,
            files={"m.csv": content},
        )

    h = MEASUREMENT_HEADER
    return [
        csv("empty", "", "header"),
        csv("comments-only", "# nothing\n", "header"),
        csv("header-only", h, "no data rows"),
        csv("no-x", "dr [mm],dr_unc [mm]\n1,0.1\n", "'x"),
        csv("no-dr-no-alpha", "x [m]\n1\n", "'dr'"),
        csv("unknown-column", "x [m],dr [mm],colour\n1,1,red\n", "colour"),
        csv("duplicate-column", "x [m],dr [mm],dr [mm]\n1,1,1\n", "appears twice"),
        csv("duplicate-x", "x [m],x [m],dr [mm]\n1,1,1\n", "appears twice"),
        csv("no-unit", "x,dr [mm]\n1,1\n", "'x'"),
        csv("bad-unit", "x [furlongs2],dr [mm]\n1,1\n", "furlongs2"),
        csv("wrong-kind", "x [s],dr [mm]\n1,1\n", "'x'"),
        csv("angle-not-angle", "x [m],alpha [m]\n1,1\n", "alpha"),
        csv("bad-header", "x [m],[mm]\n1,1\n", "[mm]"),
        csv("not-a-number", h + ROW.replace("1.0,1.0,0.2", "1.0,one,0.2"), "'dr'"),
        csv("inf", h + ROW.replace("1.0,1.0,0.2", "1.0,inf,0.2"), "finite"),
        csv("nan-x", h + ROW.replace("s1,1,1.0", "s1,1,nan"), "'x'"),
        csv("negative-x", h + ROW.replace("s1,1,1.0", "s1,1,-1"), "'x'"),
        csv("empty-x", h + ROW.replace("s1,1,1.0", "s1,1,"), "'x'"),
        csv("zero-unc", h + ROW.replace("0.2", "0"), "dr_unc"),
        csv("negative-unc", h + ROW.replace("0.1,xray", "-0.1,xray"), "alpha_unc"),
        csv("missing-unc", h + ROW.replace("0.2", ""), "dr_unc"),
        csv("short-row", h + "s1,1,1.0\n", "line 2"),
        csv("long-row", h + ROW.strip() + ",extra\n", "line 2"),
        csv("latin1", (h + "s\xe9,1,1.0,1.0,0.2,1.0,0.1,xray\n").encode("latin-1"), "offset"),
        csv("utf16", (h + ROW).encode("utf-16"), "offset"),
        csv("binary", b"\x89PNG\r\n\x1a\n\x00\x00", "offset"),
        csv("beyond-the-run", h + ROW.replace("s1,1,1.0", "s1,1,500"), "outside"),
        csv("before-the-run", "x [m],dr [mm],dr_unc [mm]\n500,1,0.1\n600,1,0.1\n", "outside"),
        csv("quoted-broken", h + '"s1,1,1.0,1.0,0.2,1.0,0.1,xray\n', "line 2"),
        Bad(
            "csv:a-folder",
            ("compare", "hvp_009", "--data", "{dir}/d", "--out", "{dir}/c"),
            "folder",
            files={"d/x": "1"},
        ),
    ]


def deck_entries() -> list[Bad]:
    from importlib import resources

    good = (resources.files("sabotsep") / "examples" / "modified.deck").read_text()
    lines = good.splitlines(keepends=True)

    def deck(name: str, content: str | bytes, needle: str = "d.deck") -> Bad:
        return Bad(
            f"deck:{name}",
            ("deck", "import", "{dir}/d.deck", "-o", "{dir}/c.toml"),
            needle,
            files={"d.deck": content},
        )

    first = lines[0].split()
    return [
        deck("empty", ""),
        deck("one-line", lines[0]),
        deck("truncated-half", "".join(lines[: len(lines) // 2])),
        deck("last-line-missing", "".join(lines[:-1])),
        deck("word-in-numbers", "".join(["x " + lines[0], *lines[1:]])),
        deck("first-value-text", "".join([" ".join(["abc", *first[1:]]) + "\n", *lines[1:]])),
        deck("nan", "".join([" ".join(["nan", *first[1:]]) + "\n", *lines[1:]])),
        deck("inf", "".join([" ".join(["inf", *first[1:]]) + "\n", *lines[1:]])),
        deck("negative-mass", "".join([" ".join(["-1.0", *first[1:]]) + "\n", *lines[1:]])),
        deck("latin1", good.encode() + b"\xe9\n", "offset"),
        deck("binary", b"\x00\x01\x02\xff", "offset"),
        deck("utf16", good.encode("utf-16"), "offset"),
        deck("extra-line-text", good + "abc def\n"),
        Bad(
            "deck:layout-mismatch",
            ("deck", "import", "{dir}/d.deck", "-o", "{dir}/c.toml", "--layout", "original"),
            "d.deck",
            files={"d.deck": good},
        ),
    ]


RKF23_TOML = """name = "bad"
order_main_b = 3
order_embedded_bhat = 2
c = [0.0, 1.0, 0.5]
a = [[], [1.0], [0.25, 0.25]]
b = [0.16666666666666666, 0.16666666666666666, 0.6666666666666666]
bhat = [0.5, 0.5, 0.0]
"""


def tableau_entries() -> list[Bad]:
    def tab(name: str, content: str | bytes, suffix: str = ".toml", needle: str = "method") -> Bad:
        return Bad(
            f"tableau:{name}",
            ("run", "hvp_009", "--set", f'solver.method="{{dir}}/t{suffix}"', "--out", "{dir}/o"),
            needle,
            files={f"t{suffix}": content},
        )

    return [
        tab("empty", ""),
        tab("not-toml", "name = [unclosed"),
        tab("not-json", "{", ".json"),
        tab("no-b", RKF23_TOML.replace("b = [", "bb = [")),
        tab("short-b", RKF23_TOML.replace("0.6666666666666666]", "]", 1)),
        tab("row-sum", RKF23_TOML.replace("[0.25, 0.25]", "[0.25, 0.5]")),
        tab("weights-sum", RKF23_TOML.replace("bhat = [0.5, 0.5, 0.0]", "bhat = [0.5, 0.6, 0.0]")),
        tab("text-coefficient", RKF23_TOML.replace("[1.0]", '["one"]')),
        tab("nan-coefficient", RKF23_TOML.replace("[1.0]", "[nan]")),
        tab("latin1", RKF23_TOML.encode() + b"# \xe9\n", needle="offset"),
        tab("c-length", RKF23_TOML.replace("c = [0.0, 1.0, 0.5]", "c = [0.0, 1.0]")),
        tab("json-array", "[1, 2]", ".json"),
        Bad(
            "tableau:missing",
            ("run", "hvp_009", "--set", 'solver.method="{dir}/none.toml"', "--out", "{dir}/o"),
            "none.toml",
        ),
        Bad(
            "tableau:wrong-suffix",
            ("run", "hvp_009", "--set", 'solver.method="{dir}/t.txt"', "--out", "{dir}/o"),
            "solver.method",
            files={"t.txt": "x"},
        ),
    ]


def perturbation_entries() -> list[Bad]:
    def pert(name: str, content: str | bytes, needle: str, suffix: str = ".toml") -> Bad:
        return Bad(
            f"perturb:{name}",
            (
                "montecarlo",
                "hvp_009",
                "--seed",
                "1",
                "--samples",
                "2",
                "--perturb",
                f"{{dir}}/p{suffix}",
                "--out",
                "{dir}/mc",
            ),
            needle,
            files={f"p{suffix}": content},
        )

    entry = '[[perturb]]\npath = "freestream.pressure"\ndistribution = "normal"\n'
    # draws the core takes, but no run survives its step limit
    wild = entry + 'std = "5 torr"\n'
    return [
        Bad(
            "perturb:every-run-fails",
            (
                "montecarlo",
                "hvp_009",
                "--set",
                "solver.max_steps=1",
                "--seed",
                "1",
                "--samples",
                "2",
                "--perturb",
                "{dir}/p.toml",
                "--out",
                "{dir}/mc",
            ),
            "every run",
            exit=1,
            files={"p.toml": wild},
        ),
        pert("empty", "", "perturb"),
        pert("not-toml", "[[perturb]\n", "perturb"),
        pert("not-json", "{", "perturb", ".json"),
        pert("empty-list", "perturb = []\n", "perturb"),
        pert("no-path", '[[perturb]]\ndistribution = "normal"\n', "path"),
        pert("no-distribution", '[[perturb]]\npath = "freestream.pressure"\n', "distribution"),
        pert("bad-distribution", entry.replace("normal", "cauchy"), "cauchy"),
        pert("unknown-path", entry.replace("freestream.pressure", "petal.colour"), "colour"),
        pert("negative-std", entry + 'std = "-5 torr"\n', "std"),
        pert("std-wrong-unit", entry + 'std = "5 m"\n', "std"),
        pert("std-text", entry + 'std = "wide"\n', "std"),
        pert("uniform-no-bounds", entry.replace("normal", "uniform"), "low"),
        pert(
            "uniform-reversed",
            entry.replace("normal", "uniform") + 'low = "500 torr"\nhigh = "400 torr"\n',
            "low",
        ),
        pert("latin1", entry.encode() + b"# \xe9\n", "offset"),
        Bad(
            "perturb:every-draw-refused",
            (
                "montecarlo",
                "hvp_009",
                "--seed",
                "1",
                "--samples",
                "2",
                "--perturb",
                "{dir}/p.toml",
                "--out",
                "{dir}/mc",
            ),
            "freestream.pressure",
            files={
                "p.toml": entry.replace("normal", "uniform")
                + 'low = "-20 torr"\nhigh = "-10 torr"\n'
            },
        ),
    ]


def catalogue() -> list[Bad]:
    return [
        *case_field_entries(),
        *case_file_entries(),
        *option_entries(),
        *measurement_entries(),
        *deck_entries(),
        *tableau_entries(),
        *perturbation_entries(),
    ]


if __name__ == "__main__":
    import sys

    from test_bad_inputs import tally_catalogue

    sys.exit(tally_catalogue())
