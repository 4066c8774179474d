"""The petal drawing of `sabotsep draw`: its section and front view, every
dimension labelled by the case field that sets it.

The geometry is the core's (`Case.petal_geometry()`: the profile, the
surfaces' ends, cg, pivot, side faces, the front outline); this module only
places arrows and words on it. Labels are the field names of the case's
[petal] section (and `rod_radius` of [projectile]); each label is a Text
artist with gid `FIELD_GID`, so a test can read them back.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.patches import Rectangle, Wedge

from sabotsep.plotting import figure_of, finish, new_figure, panels

if TYPE_CHECKING:
    from sabotsep.case import Case

MM = 1e3  # drawn in millimetres
FIELD_GID = "case-field"  # the gid of every field-name label
DIMENSION = {"arrowstyle": "<->", "color": "0.3", "lw": 0.8, "shrinkA": 0, "shrinkB": 0}
LABEL = {"fontsize": 7, "color": "tab:blue", "gid": FIELD_GID}


def _label(ax: Axes, text: str, xy: tuple[float, float], **kw: Any) -> None:
    ax.text(*xy, text, **{**LABEL, **kw})


def _dimension(
    ax: Axes, start: tuple[float, float], end: tuple[float, float], name: str, **kw: Any
) -> None:
    """A dimension line from start to end (mm) with the field name at its middle."""
    ax.annotate("", xy=end, xytext=start, arrowprops=DIMENSION)
    middle = (0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1]))
    _label(ax, name, middle, **{"ha": "center", "va": "bottom", **kw})


def section_view(case: Case, ax: Axes) -> None:
    """The meridional section (z along the axis, nose to the right; r up)."""
    g = case.petal_geometry()
    rod = float(case.core_dict()["projectile"]["rod_radius"]) * MM
    profile = [(z * MM, r * MM) for r, z in g["profile"]]
    ax.add_patch(PolygonPatch(profile, closed=True, fc="0.88", ec="k", lw=1.0))
    z_lo = min(p[0] for p in profile)
    z_hi = max(p[0] for p in profile)
    span = z_hi - z_lo
    ax.add_patch(Rectangle((z_lo - 0.05 * span, 0.0), 1.1 * span, rod, fc="0.7", ec="none"))
    ax.axhline(0.0, color="k", lw=0.6, ls="-.")
    _dimension(ax, (z_lo - 0.03 * span, 0.0), (z_lo - 0.03 * span, rod), "rod_radius", ha="right")

    scoop = g["scoop"]  # [r0, z0, r1, z1] per segment
    vertices = [(s[1] * MM, s[0] * MM) for s in scoop] + [(scoop[-1][3] * MM, scoop[-1][2] * MM)]
    for i, (z, r) in enumerate(vertices):  # the radii, drawn from the axis ahead of the nose
        x = z_hi + (0.04 + 0.05 * i) * span
        ax.plot([z, x], [r, r], color="0.6", lw=0.5, ls=":")
        _dimension(ax, (x, 0.0), (x, r), f"scoop_radii[{i}]", rotation=90, ha="right")
    for j, (r0, z0, r1, z1) in enumerate(scoop):
        _label(ax, f"scoop_angles[{j}]", (0.5 * (z0 + z1) * MM, 0.5 * (r0 + r1) * MM), ha="left")
    r0, z0, r1, z1 = g["base"]
    _label(ax, "base_angle", (0.5 * (z0 + z1) * MM, 0.5 * (r0 + r1) * MM), ha="right")

    r_u, zu0, zu1 = g["underside"]
    below = r_u * MM - 0.06 * span
    _dimension(ax, (zu1 * MM, below), (zu0 * MM, below), "underside_length")
    r_o, zo0, zo1 = g["outer"]
    above = r_o * MM + 0.03 * span
    _dimension(ax, (zo1 * MM, above), (zo0 * MM, above), "outer_length")

    cg = g["cg"]
    cg_z, cg_r = cg[2] * MM, cg[1] * MM
    ax.plot([cg_z], [cg_r], marker="o", mfc="w", mec="k", ms=7)
    ax.plot([cg_z], [cg_r], marker="+", color="k", ms=7)
    _dimension(ax, (cg_z, 0.0), (cg_z, cg_r), "cg_radius", rotation=90, ha="right")
    _dimension(ax, (0.0, cg_r), (cg_z, cg_r), "cg_axial")
    pivot_z = g["pivot"][2] * MM
    ax.plot([pivot_z], [r_u * MM], marker="^", color="k", ms=6)
    lower = r_u * MM - 0.12 * span
    _dimension(ax, (cg_z, lower), (pivot_z, lower), "pivot_offset")
    zsep = float(case.core_dict()["petal"]["zsep"]) * MM
    lowest = r_u * MM - 0.18 * span
    _dimension(ax, (zu0 * MM, lowest), (zu0 * MM + zsep, lowest), "zsep")

    for i, face in enumerate(g["side_faces"]):
        at = (face["axial"] * MM, face["radial"] * MM)
        ax.plot(*at, marker="s", mfc="tab:orange", mec="k", ms=5)
        _label(ax, f"side_faces[{i}]", at, ha="left", va="top", color="tab:orange")

    ax.set_aspect("equal")
    ax.set_xlim(z_lo - 0.12 * span, z_hi + 0.25 * span)
    ax.set_ylim(-0.25 * span + rod, max(r for _, r in profile) + 0.1 * span)
    ax.set_xlabel("axial position z from O (mm; forward to the right)")
    ax.set_ylabel("radius r (mm)")
    source = (
        f"side faces {g['side_faces_source']}, mass properties {g['mass_properties']['source']}"
    )
    ax.set_title(f"section at φ = ±φo (○ cg, ▲ pivot, ■ side-face centroids; {source})", fontsize=8)


def front_view(case: Case, ax: Axes) -> None:
    """One petal seen from the front, looking aft, on the rod."""
    g = case.petal_geometry()
    rod = float(case.core_dict()["projectile"]["rod_radius"]) * MM
    outline = [(x * MM, y * MM) for x, y in g["front"]]
    ax.add_patch(PolygonPatch(outline, closed=True, fc="0.88", ec="k", lw=1.0))
    ax.add_patch(Wedge((0.0, 0.0), rod, 0.0, 360.0, fc="0.7", ec="k", lw=0.5))
    outer = max(abs(complex(*p)) for p in outline)
    for x, y in (outline[0], outline[len(outline) // 2 - 1]):  # the edges at ±φo
        ax.plot([0.0, x], [0.0, y], color="0.5", lw=0.6, ls="--")
    _label(ax, "half_angle", (0.15 * outer, 0.45 * outer), ha="left")
    _label(ax, "count", (-outer, -0.35 * outer), ha="left")
    ax.set_aspect("equal")
    ax.set_xlim(-1.1 * outer, 1.1 * outer)
    ax.set_ylim(-0.5 * outer, 1.15 * outer)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"front view, looking aft: one of {g['count']} petals", fontsize=8)


def petal_figure(case: Case, ax: Sequence[Axes] | None = None) -> Figure:
    """The section and front view of the case's petal (two panels, or the two
    Axes given), every dimension labelled by its case field name."""
    if ax is None:  # the section is long and low: give it three quarters of the width
        grid = new_figure((14.0, 5.0)).subplots(1, 2, width_ratios=[3, 1])
        section, front = grid
    else:
        section, front = panels(ax, 2, 1, 2, (14.0, 5.0))
    fig = figure_of(section)
    section_view(case, section)
    front_view(case, front)
    return finish(fig, f"{case.meta.name}: petal geometry (labels are [petal] field names)")


def label_texts(figure: Figure) -> list[str]:
    """The field-name labels drawn on a figure."""
    from matplotlib.text import Text

    return [t.get_text() for t in figure.findobj(Text) if t.get_gid() == FIELD_GID]
