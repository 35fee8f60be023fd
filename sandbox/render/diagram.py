"""The scale diagram of a sandbox run, as a reconstructionist draws one: where each vehicle
started, the path of its CG, where the vehicles met, where they came to rest, and the damage.

Drawn to scale (equal aspect) in the scene's length unit, in the space frame of the
animation (X to the right, Y down): each vehicle's outline at t = 0 (dashed, an arrow along
its heading), its CG's path, its outline at the end of the run (filled, each face pushed in
by its crush, strip by strip: the deformed outline at rest), the barriers, and a numbered
cross at the point of impact of each collision (the crush-weighted centre of the crushed
strips of each face in it, on the crushed face, at its largest crush, averaged over its
vehicles).  Drawing
reads the result; it never steps physics.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from reference import units
from sandbox.render.figure import figure, png_bytes
from sandbox.render.gif import BODY_COLOURS, tint
from sandbox.render.scene import _dented, _dents_at, _to_ground, plot_barriers
from sandbox.world.result import SandboxResult
from sandbox.world.scene import FACES


def impact_points(result: SandboxResult, i: int = 0) -> list[np.ndarray]:
    """Each collision's point of impact [in, ground frame], in the order of the run's
    collisions: the crush-weighted centre of the crushed strips of every vehicle face in the
    collision at its largest crush, on the face as crushed then, averaged over those faces
    (NaN where none was crushed)."""
    run = result.runs[i]
    t = run.record["t"]
    names = [v.name for v in run.scene.vehicles]
    out = []
    for c in run.collisions:
        step = int(np.clip(np.searchsorted(t, c["max_crush_s"] - 1e-12), 0, len(t) - 1))
        points = []
        for body, face in zip(c["bodies"], c["faces"]):
            if body not in names or face is None:
                continue
            k, f = names.index(body), FACES.index(face)
            damage = run.damage[k][face]
            crush = damage.at_step(step)
            if not crush.any():
                continue
            outline = run.scene.vehicles[k].outline()
            a, b = np.array(outline[f]), np.array(outline[(f + 1) % len(outline)])
            s = float(np.dot(damage.centres, crush) / crush.sum())
            along = (b - a) / np.hypot(*(b - a))
            inward = np.array([-along[1], along[0]])  # the box is counter-clockwise: inward is left of the face
            local = a + along * s + inward * float(np.interp(s, damage.centres, crush))
            pose = (run.record[f"{body}.{q}"][step] for q in ("x", "y", "heading"))
            points.append(_to_ground([local], *pose)[0])
        out.append(np.mean(points, axis=0) if points else np.full(2, np.nan))
    return out


def diagram_png(result: SandboxResult, i: int = 0, summary: dict | None = None, dpi: int = 110) -> bytes:
    """The scale diagram of scene i (see the module) as PNG bytes; `summary`, its
    `summary_dict` where the caller has it (whether each vehicle is at rest)."""
    return png_bytes(diagram(result, i, summary, dpi))


def diagram(result: SandboxResult, i: int = 0, summary: dict | None = None, dpi: int = 110) -> Figure:
    """The scale diagram of scene i as a matplotlib figure of one axes, in the scene's length
    unit: each vehicle's path is the line of gid "path <name>", the nth point of impact
    "impact <n>"."""
    summary = summary or result.summary_dict(i)
    run = result.runs[i]
    scene, r = run.scene, run.record
    per = units.scene_factor("length", scene.units)  # model units (in) per the scene's length unit
    unit = units.scene_unit("length", scene.units)
    last = len(r["t"]) - 1
    dents = _dents_at(result, i, last)
    fig = figure(9.0, 7.0, dpi)
    ax = fig.subplots()
    plot_barriers(ax, scene, per)
    for k, v in enumerate(scene.vehicles):
        edge = BODY_COLOURS[k % len(BODY_COLOURS)]
        fill, edge = (tuple(c / 255 for c in colour) for colour in (tint(edge), edge))
        x, y, heading = r[f"{v.name}.x"], r[f"{v.name}.y"], r[f"{v.name}.heading"]
        start = _to_ground(v.outline(), x[0], y[0], heading[0]) / per
        ax.add_patch(Polygon(start, closed=True, fill=False, ec=edge, ls="--", lw=1.2))
        ahead = 0.5 * v.length / per * np.array([np.cos(heading[0]), np.sin(heading[0])])
        ax.annotate("", xy=(x[0] / per + ahead[0], y[0] / per + ahead[1]), xytext=(x[0] / per, y[0] / per),
                    arrowprops={"arrowstyle": "->", "color": edge})
        ax.plot(x / per, y / per, color=edge, lw=1, alpha=0.8, gid=f"path {v.name}")
        rest = _to_ground(_dented(v.outline(), dents[k]), x[-1], y[-1], heading[-1]) / per
        ax.add_patch(Polygon(rest, closed=True, fc=fill, ec=edge, lw=1.5, alpha=0.9))
        ax.annotate(f"{v.name}, t = 0", (x[0] / per, y[0] / per), fontsize=8, color=edge, ha="center", va="bottom",
                    xytext=(0, 4), textcoords="offset points")
        ax.annotate(f"{v.name}, {'at rest' if summary['vehicles'][v.name]['at_rest'] else 'at the end'}",
                    (x[-1] / per, y[-1] / per), fontsize=8, color=edge, ha="center", va="top",
                    xytext=(0, -4), textcoords="offset points", weight="bold")
    for n, point in enumerate(impact_points(result, i), start=1):
        if np.isfinite(point).all():
            ax.plot(*(point / per), marker="X", ms=9, color="k", mec="w", gid=f"impact {n}")
            ax.annotate(str(n), point / per, fontsize=8, xytext=(5, 5), textcoords="offset points")
    ax.set_aspect("equal", adjustable="datalim")
    ax.invert_yaxis()  # Y to the vehicles' right at heading 0, drawn down as in the animation
    ax.set_xlabel(f"X [{unit}]")
    ax.set_ylabel(f"Y [{unit}]")
    ax.grid(alpha=0.3)
    ax.set_title(f"{scene.title or 'scene'}\ndashed: t = 0; filled: the end, deformed; X: the point of each "
                 f"collision's impact; lines: the CGs' paths (to scale, {unit})", fontsize=9)
    return fig

