"""The viewer page: one self-contained HTML file (plotly.js embedded) with the
animated 3-D discard, the linked displacement plots and the witness plates
(docs/view.md §5)."""

from __future__ import annotations

import html
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sabotsep.extras import require
from sabotsep.files import write_text
from sabotsep.view.plates import (
    CONTACT_COLOUR,
    CONTACT_LABEL,
    REGIME_COLOURS,
    REGIME_LABELS,
    ROD_COLOUR,
    Crossing,
    distance_label,
    on_rod_at,
    plate_crossings,
    regime_colour,
    write_plate_png,
)
from sabotsep.view.scene import (
    DEFAULT_MAX_FRAMES,
    DEFAULT_PHI_STEPS,
    Scene,
    Track,
    ViewError,
    frame_rows,
    load_scene,
    petal_mesh,
    rod_mesh,
)

VIEW_HTML = "view.html"
PLOTLY_JS = "plotly.min.js"
PLOTLY_MODES = ("inline", "directory")
SCENE_DIV = "scene"
MAX_LINE_POINTS = 2000  # points per drawn line of the 2-D plots


def regime_at(track: Track, row: int) -> str:
    """The petal's aerodynamic regime at a stored row: 'interaction' or 'free_flight'."""
    return str(track.frame["regime"].iloc[row])


def body_colours(tracks: list[Track]) -> dict[str, str]:
    """One line colour per body in the 2-D plots; the rod grey."""
    from plotly.colors import qualitative

    palette = qualitative.Plotly
    petals = [t.name for t in tracks if t.k is not None]
    colours = {name: palette[i % len(palette)] for i, name in enumerate(petals)}
    return colours | {"rod": ROD_COLOUR}


def _every(n: int, at_most: int) -> np.ndarray:
    return np.unique(np.linspace(0, n - 1, min(n, at_most)).round().astype(int))


def scene_figure(scene: Scene, max_frames: int = DEFAULT_MAX_FRAMES, phi_steps=DEFAULT_PHI_STEPS):
    """The plotly figure: 3-D scene (left), dr and α against x (right), frames.
    Petal meshes are coloured by regime; a dark marker at a petal's aft end
    shows it on the rod (docs/view.md)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    petals = scene.petals
    lead = petals[0]
    rows = frame_rows(lead, max_frames)
    vb, tris = petal_mesh(scene.shape, phi_steps)
    fig = make_subplots(
        rows=2,
        cols=2,
        column_widths=[0.6, 0.4],
        specs=[[{"type": "scene", "rowspan": 2}, {"type": "xy"}], [None, {"type": "xy"}]],
        subplot_titles=("", "radial displacement", "", "angular displacement"),
        horizontal_spacing=0.08,
    )
    x_aft, x_front = scene.rod_extent()
    rv, rt = rod_mesh(scene.shape.rod_radius, x_aft, x_front)
    rod = scene.rod
    rod_at = (lambda r: rod.cg(r)) if rod is not None else (lambda r: np.zeros(3))
    fig.add_trace(_mesh(go, rv + rod_at(0), rt, "rod", ROD_COLOUR), row=1, col=1)

    def petal_trace(track: Track, row: int):
        v = scene.petal_vertices(track, row, vb)
        return _mesh(go, v, tris, track.name, regime_colour(regime_at(track, row)))

    def petal_moved(track: Track, row: int):
        """A frame's update of a petal: its vertices (float32 is ample for
        drawing) and colour; the triangles stay those of the first frame."""
        v = scene.petal_vertices(track, row, vb).astype(np.float32)
        colour = regime_colour(regime_at(track, row))
        return go.Mesh3d(x=v[:, 0], y=v[:, 1], z=v[:, 2], color=colour)

    def contact_trace(row: int):
        return go.Scatter3d(name=CONTACT_LABEL, **_contact_points(scene, row))

    for track in petals:
        fig.add_trace(petal_trace(track, rows[0]), row=1, col=1)
    fig.add_trace(
        go.Scatter3d(
            name=CONTACT_LABEL,
            mode="markers",
            marker={"size": 5, "color": CONTACT_COLOUR, "symbol": "diamond"},
            showlegend=False,
            hoverinfo="name",
            **_contact_points(scene, rows[0]),
        ),
        row=1,
        col=1,
    )
    colours = body_colours(scene.tracks)
    for track in petals + ([rod] if rod is not None else []):
        f = track.frame
        keep = _every(len(f), MAX_LINE_POINTS)
        x = f["x_m"].to_numpy()[keep]
        for row, y, first in (
            (1, 1e3 * f["dr_m"].to_numpy()[keep], True),
            (2, f["alpha_deg"].to_numpy()[keep], False),
        ):
            fig.add_trace(
                go.Scatter(
                    x=x,
                    y=y,
                    name=track.name,
                    mode="lines",
                    line={"color": colours[track.name], "width": 1.5},
                    legendgroup=track.name,
                    showlegend=first,
                ),
                row=row,
                col=2,
            )
    for track in petals:  # where free flight begins, as the trajectory tabulates it
        free = np.flatnonzero(track.frame["regime"].astype(str).to_numpy() == "free_flight")
        if free.size:
            x = float(track.frame["x_m"].iloc[free[0]])
            style = {"color": colours[track.name], "dash": "dot", "width": 1}
            for row in (1, 2):
                fig.add_vline(x=x, line=style, row=row, col=2)
    _add_colour_key(fig, go)
    marker = {"mode": "markers", "marker": {"size": 9, "color": "black"}, "showlegend": False}
    fig.add_trace(go.Scatter(name="now", **marker, **_marks(petals, rows[0], "dr")), row=1, col=2)
    fig.add_trace(
        go.Scatter(name="now", **marker, **_marks(petals, rows[0], "alpha")), row=2, col=2
    )
    n_traces = len(fig.data)
    contact = 1 + len(petals)
    moving = [1 + i for i in range(len(petals))] + [contact, n_traces - 2, n_traces - 1]

    # All petals share the time grid of the lead petal (one run, one output grid).
    frames = []
    for row in rows:
        data = [petal_moved(t, min(row, len(t.frame) - 1)) for t in petals]
        data += [
            contact_trace(row),
            go.Scatter(**_marks(petals, row, "dr")),
            go.Scatter(**_marks(petals, row, "alpha")),
        ]
        frames.append(
            go.Frame(
                name=str(row), data=data, traces=moving, layout={"title": _title(scene, lead, row)}
            )
        )
    fig.frames = frames
    fig.update_layout(
        title=_title(scene, lead, rows[0]),
        height=680,
        margin={"l": 10, "r": 10, "t": 60, "b": 10},
        scene=_scene_layout(scene, petals, rows, vb, rv),
        updatemenus=[_play_pause()],
        sliders=[_slider(lead, rows)],
        legend={"groupclick": "togglegroup"},
    )
    fig.update_xaxes(title_text="downrange distance x (m)", row=1, col=2)
    fig.update_xaxes(title_text="downrange distance x (m)", row=2, col=2)
    fig.update_yaxes(title_text="radial displacement dr (mm)", row=1, col=2)
    fig.update_yaxes(title_text="angular displacement α (deg)", row=2, col=2)
    return fig


def _contact_points(scene: Scene, row: int) -> dict:
    """The aft contact point (pivot on the rod) of each petal on the rod at
    `row`, in N; None for a petal off the rod, so plotly leaves it out."""
    xs: list[float | None] = []
    ys: list[float | None] = []
    zs: list[float | None] = []
    for track in scene.petals:
        r = min(row, len(track.frame) - 1)
        if on_rod_at(track, r):
            p = scene.petal_vertices(track, r, scene.shape.aft_contact[None, :])[0]
            xs.append(float(p[0]))
            ys.append(float(p[1]))
            zs.append(float(p[2]))
        else:
            xs.append(None)
            ys.append(None)
            zs.append(None)
    return {"x": xs, "y": ys, "z": zs}


def _add_colour_key(fig, go) -> None:
    """Legend entries for the two channels of the scene and the plates."""
    key = [(REGIME_LABELS[r], "square", c) for r, c in REGIME_COLOURS.items()]
    key.append((CONTACT_LABEL, "diamond", CONTACT_COLOUR))
    for label, symbol, colour in key:
        fig.add_trace(
            go.Scatter(
                x=[None],
                y=[None],
                name=label,
                mode="markers",
                marker={"symbol": symbol, "size": 10, "color": colour},
                legendgroup="key",
                legendgrouptitle={"text": "petal in the scene"},
                hoverinfo="skip",
            ),
            row=1,
            col=2,
        )


def _mesh(go, v: np.ndarray, tris: np.ndarray, name: str, colour: str):
    return go.Mesh3d(
        x=v[:, 0],
        y=v[:, 1],
        z=v[:, 2],
        i=tris[:, 0],
        j=tris[:, 1],
        k=tris[:, 2],
        color=colour,
        flatshading=True,
        name=name,
        hovertext=name,
        hoverinfo="text",
    )


def _marks(petals: list[Track], row: int, which: str) -> dict:
    xs, ys = [], []
    for t in petals:
        r = min(row, len(t.frame) - 1)
        xs.append(float(t.frame["x_m"].iloc[r]))
        y = t.frame["dr_m"].iloc[r] * 1e3 if which == "dr" else t.frame["alpha_deg"].iloc[r]
        ys.append(float(y))
    return {"x": xs, "y": ys}


def _title(scene: Scene, lead: Track, row: int) -> str:
    f = lead.frame
    at = [min(row, len(t.frame) - 1) for t in scene.petals]
    regimes = sorted(
        {REGIME_LABELS.get(regime_at(t, r), "?") for t, r in zip(scene.petals, at, strict=True)}
    )
    touching = sum(on_rod_at(t, r) for t, r in zip(scene.petals, at, strict=True))
    return (
        f"{html.escape(scene.case.meta.name)}: t = {1e3 * f['t_s'].iloc[row]:.3f} ms, "
        f"x = {f['x_m'].iloc[row]:.3f} m — {', '.join(regimes)}; "
        f"{touching} of {len(scene.petals)} petals {CONTACT_LABEL} "
        "(orange: interaction, blue: free flight, ◆: on the rod)"
    )


def _scene_layout(scene: Scene, petals, rows, vb, rv) -> dict:
    """Fixed axes over the whole animation, true proportions."""
    pts = [rv] + [
        scene.petal_vertices(t, min(r, len(t.frame) - 1), vb) for t in petals for r in rows
    ]
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = 0.05 * (hi - lo).max()
    lo, hi = lo - pad, hi + pad
    span = hi - lo
    ratio = span / span.max()
    axes = {}
    for name, a, b in zip(("xaxis", "yaxis", "zaxis"), lo, hi, strict=True):
        axes[name] = {"range": [float(a), float(b)], "title": name[0].upper() + " (m)"}
    return {
        **axes,
        "aspectmode": "manual",
        "aspectratio": dict(zip("xyz", map(float, ratio), strict=True)),
    }


def _play_pause() -> dict:
    play = {
        "frame": {"duration": 60, "redraw": True},
        "transition": {"duration": 0},
        "fromcurrent": True,
    }
    pause = {
        "frame": {"duration": 0, "redraw": False},
        "mode": "immediate",
        "transition": {"duration": 0},
    }
    return {
        "type": "buttons",
        "direction": "left",
        "x": 0.0,
        "y": 0.0,
        "xanchor": "left",
        "yanchor": "top",
        "pad": {"t": 40},
        "buttons": [
            {"label": "play", "method": "animate", "args": [None, play]},
            {"label": "pause", "method": "animate", "args": [[None], pause]},
        ],
    }


def _slider(lead: Track, rows: np.ndarray) -> dict:
    f = lead.frame
    steps = [
        {
            "label": f"{f['x_m'].iloc[r]:.2f}",
            "method": "animate",
            "args": [
                [str(r)],
                {
                    "mode": "immediate",
                    "frame": {"duration": 0, "redraw": True},
                    "transition": {"duration": 0},
                },
            ],
        }
        for r in rows
    ]
    return {
        "active": 0,
        "x": 0.12,
        "y": 0.0,
        "len": 0.85,
        "pad": {"t": 30},
        "currentvalue": {"prefix": "downrange x (m) = "},
        "steps": steps,
    }


def plate_figure(crossings: list[Crossing], distance_m: float):
    """The plate as plotly draws it: footprints filled by regime, a ◆ at the
    pivot of a petal on the rod, cg marks, the rod."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for c in crossings:
        tri = 1e3 * c.footprint
        closed = np.concatenate(
            [tri, tri[:, :1], np.full((len(tri), 1, 2), np.nan)], axis=1
        ).reshape(-1, 2)
        colour = ROD_COLOUR if c.body == "rod" else regime_colour(c.regime)
        state = "" if c.body == "rod" else f" ({REGIME_LABELS.get(c.regime, c.regime)}"
        state += f", {CONTACT_LABEL})" if c.on_rod else (")" if state else "")
        fig.add_trace(
            go.Scatter(
                x=closed[:, 0],
                y=closed[:, 1],
                fill="toself",
                mode="lines",
                line={"width": 0.5, "color": colour},
                fillcolor=colour,
                name=c.body + state,
                hoverinfo="skip",
            )
        )
        if c.on_rod:
            fig.add_trace(
                go.Scatter(
                    x=[1e3 * c.pivot[0]],
                    y=[1e3 * c.pivot[1]],
                    mode="markers",
                    marker={"symbol": "diamond", "color": CONTACT_COLOUR, "size": 9},
                    name=f"{c.body} {CONTACT_LABEL}",
                    showlegend=False,
                    hoverinfo="name",
                )
            )
        text = (
            "rod"
            if c.body == "rod"
            else f"{c.body}: r = {1e3 * c.r_m:.1f} mm, α = {c.alpha_deg:.1f}°"
        )
        fig.add_trace(
            go.Scatter(
                x=[1e3 * c.y_m],
                y=[1e3 * c.z_m],
                mode="markers+text",
                marker={"symbol": "cross", "color": "black", "size": 8},
                text=[text],
                textposition="top right",
                showlegend=False,
                hovertext=[f"{text}, t = {1e3 * c.t_s:.3f} ms"],
                hoverinfo="text",
            )
        )
    fig.update_layout(
        title=f"witness plate at {distance_m:g} m (seen from downrange)",
        height=520,
        xaxis={"title": "Y (mm)", "scaleanchor": "y"},
        yaxis={"title": "Z (mm)"},
    )
    return fig


def write_view(
    result_dir: str | Path,
    plates_m: Sequence[float] = (),
    max_frames: int = DEFAULT_MAX_FRAMES,
    phi_steps: int = DEFAULT_PHI_STEPS,
    plotly: str = "inline",
) -> dict[str, Path]:
    """Write view.html and plate_<distance>.png for each plate into result_dir.
    `plotly`: "inline" puts plotly.js in the page (opens offline, ~5 MB);
    "directory" writes plotly.min.js beside it once and links it."""
    check_plotly_mode(plotly)
    require("plotly")  # refused before any work when the [view] extra is missing
    out = Path(result_dir)
    scene = load_scene(out)
    figures = [(SCENE_DIV, scene_figure(scene, max_frames, phi_steps))]
    paths: dict[str, Path] = {}
    for d in plates_m:
        crossings = plate_crossings(scene, float(d))
        label = distance_label(float(d))
        paths[f"plate_{label}.png"] = write_plate_png(
            crossings, float(d), out / f"plate_{label}.png"
        )
        figures.append((f"plate-{label}", plate_figure(crossings, float(d))))
    paths.update(write_page(figures, scene.case.meta.name, out / VIEW_HTML, plotly))
    return paths


def check_plotly_mode(plotly: str) -> None:
    if plotly not in PLOTLY_MODES:
        raise ViewError(f"plotly = {plotly!r}: expected one of {', '.join(PLOTLY_MODES)}")


def write_page(figures, title: str, path: Path, plotly: str = "inline") -> dict[str, Path]:
    """One HTML file; plotly.js inlined once (no network needed to open it),
    or, with plotly="directory", in plotly.min.js beside it (written when
    missing or different, so many pages in one folder share one copy)."""
    import plotly.io as pio
    from plotly.offline import get_plotlyjs

    check_plotly_mode(plotly)
    config = {"displaylogo": False, "responsive": True}
    divs = [
        pio.to_html(
            fig, full_html=False, include_plotlyjs=False, div_id=div, auto_play=False, config=config
        )
        for div, fig in figures
    ]
    written = {path.name: path}
    if plotly == "inline":
        script = f'<script type="text/javascript">{get_plotlyjs()}</script>'
    else:
        library = path.with_name(PLOTLY_JS)
        code = get_plotlyjs()
        if not library.is_file() or library.read_text(encoding="utf-8") != code:
            write_text(library, code)
        written[PLOTLY_JS] = library
        script = f'<script type="text/javascript" src="{PLOTLY_JS}"></script>'
    body = "\n".join(f'<section class="figure">{d}</section>' for d in divs)
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>sabotsep view: {html.escape(title)}</title>"
        f"{script}"
        "<style>body{font-family:sans-serif;margin:1em}</style></head><body>"
        f"<h1>sabotsep: {html.escape(title)}</h1>\n{body}\n</body></html>\n"
    )
    write_text(path, page)
    return written
