"""Designing a three-petal sabot from scratch, through a run, a sweep, a
Monte Carlo study and a witness plate.

Run it with `python design_a_sabot.py [OUT_DIR]` (default
`design_a_sabot_out`); what it printed last time is in
`design_a_sabot.out.txt` beside it, and its drawing is `petal.png`.

The petal is given by its geometry alone: its mass, cg and inertias are
computed by the core from the profile at the material's density
(`mass_properties = "computed"`), and its five side faces are cut from the
profile (no `side_faces` given; docs/model.md §5.5.1). The range air is
given by pressure and temperature, so a pressure sweep re-derives the
density and speed of sound at each point.

The sweep and the Monte Carlo study are the Python functions
`sabotsep.sweep()` and `sabotsep.montecarlo()` (the commands `sabotsep sweep`
and `sabotsep montecarlo` are shells over them); each writes its folder as
the command would.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import sabotsep
from sabotsep.case import CaseWarning, load_case
from sabotsep.draw import petal_figure
from sabotsep.files import save_figure, write_text

# A 3 mm-radius tungsten rod at 1600 m/s carrying three aluminium petals.
# The lengths are chosen so the profile closes: the base cone at 135° from
# the underside's aft end (R1, -80 mm) reaches the bore radius 16 mm at
# z = -80 mm + (16 - 3) mm = -67 mm, and the 160° scoop puts the lip at
# z = cot(20°) (16 - 8) mm = 21.98 mm, so outer_length = 88.98 mm.
CASE = """
[meta]
name = "three_petal"
description = "A three-petal aluminium sabot designed from scratch"
source = "sabotsep worked example (examples/design_a_sabot)"

[projectile]
velocity = "1600 m/s"
rod_radius = "3 mm"
# the rod as a body, for asymmetric discard: tungsten (17 600 kg/m**3), 100 mm long
rod_mass = "0.049763 kg"
rod_inertia = "4.1581e-05 kg*m**2"
rod_axial_inertia = "2.2393e-07 kg*m**2"

[freestream]
pressure = "1 atm"
temperature = "288.15 K"

[petal]
count = 3
scoop_angles = ["90 deg", "160 deg"]
scoop_radii = ["3 mm", "8 mm", "16 mm"]
base_angle = "135 deg"
underside_length = "80 mm"
outer_length = "88.98 mm"
pivot_offset = "30 mm"
zsep = "20 mm"
density = "2700 kg/m**3"
mass_properties = "computed"

[solver]
end_distance = "3 m"
"""


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    case_file = write_text(out / "three_petal.toml", CASE)

    print("== 1. the case, and what the core computes for it")
    case = load_case(case_file)
    case.info()
    print("\n".join(case.computed_notes()))

    print("\n== 2. the drawing (petal.png): every dimension labelled by its field")
    save_figure(petal_figure(case), out / "petal.png")

    print("\n== 3. one run")
    result = sabotsep.simulate(case)
    for name, final in result.summary["final"].items():
        print(
            f"  {name}: r = {1e3 * final['r_m']:.3g} mm, "
            f"alpha = {final['alpha_deg']:.3g} deg at x = {final['x_m']:.3g} m"
        )
    save_figure(result.plot(), out / "trajectory.png")

    print("\n== 4. a pressure sweep (temperature held: density and a derived)")
    swept = sabotsep.sweep(
        case,
        vary={"freestream.pressure": "0.5 atm:1 atm:3"},
        stations=["2 m"],
        out=out / "sweep",
        overwrite=True,
        progress=False,
    )
    table = swept.table
    columns = [c for c in table.columns if c.startswith(("freestream.pressure", "dr_max_m@"))]
    print(table[columns].to_string(index=False))

    print("\n== 5. a Monte Carlo study of release asymmetry, a witness plate at 2 m")
    dispersion = sabotsep.montecarlo(
        case,
        samples=12,
        seed=1,
        plates=["2 m"],
        out=out / "montecarlo",
        overwrite=True,
        progress=False,
    )
    failed = int(dispersion.table["error"].notna().sum())
    print(f"  {len(dispersion.table)} samples, {failed} failed")
    written = sorted(p.name for p in (out / "montecarlo").iterdir() if p.is_file())
    print("  wrote " + ", ".join(n for n in written if not n.startswith(".")))


if __name__ == "__main__":
    with warnings.catch_warnings():
        warnings.simplefilter("default", CaseWarning)
        main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("design_a_sabot_out"))
