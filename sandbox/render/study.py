"""Plots of the side-collision study (Part III, Sec. 5) and of sweeps.

`case_png` redoes a case's pair of figures (Figs. III-10/11, 12/13, 14/15,
16/17): the occupant's lateral deceleration for the restraint family, the
vehicles' decelerations and penetrations.  `yielding_png` redoes Figs.
III-18/19, the yielding restraint of Sec. 5.2.  `sweep_png` shows a sweep's
outputs against its inputs: against the one varied input; over two inputs
that form a grid, as a response surface with contours; otherwise as points
over the first two inputs, coloured by the output.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from reference.side_impact.fields import FIELDS, INDEX
from reference.side_impact.result import SideImpactResult
from sandbox.render.figure import figure, png_bytes
from sandbox.render.html import label
from sandbox.render.plots import curves, side_impact_png
from sandbox.study.sweep import SweepResult


def case_png(result: SideImpactResult, labels: Sequence[str], title: str) -> bytes:
    """A case's family of runs (one per restraint) in the three panels of Figs. III-10/11."""
    return side_impact_png([(label, result, i) for i, label in enumerate(labels)], title=title)


def yielding_png(result: SideImpactResult, labels: Sequence[str], title: str, dpi: int = 110) -> bytes:
    """Figs. III-18 and III-19: the occupant's lateral deceleration and lateral displacement
    in the car against time, one curve per yield limit."""
    fig = figure(8.0, 7.0, dpi)
    top, bottom = fig.subplots(2, 1, sharex=True)
    for i, label in enumerate(labels):
        c = curves(result, i)
        top.plot(c["t"], c["occupant"], label=label, lw=1.4)
        bottom.plot(c["t"], c["occupant_lateral"], label=label, lw=1.4)
    top.set_ylabel("occupant lateral deceleration [g]")
    top.set_title("Fig. III-18: occupant deceleration", fontsize=9)
    bottom.set_ylabel("occupant lateral displacement in the car [in]")
    bottom.set_title("Fig. III-19: occupant displacement", fontsize=9)
    bottom.set_xlabel("time [s]")
    for ax in (top, bottom):
        ax.axhline(0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    return png_bytes(fig)


MAX_POINTS = 20_000
"""A sweep plot draws at most this many runs (evenly spaced in run order)."""


def sweep_png(result: SweepResult, keys: Sequence[str], title: str = "", dpi: int = 110) -> bytes:
    """Each output of `keys` against the first varied input (one input), or over the first
    two inputs coloured by the output (a response surface of a grid, a scatter of samples);
    the outputs labelled with their units as the HTML report labels them."""
    names = list(result.inputs)
    stride = max(1, -(-len(result) // MAX_POINTS))
    pick = slice(None, None, stride)
    fig = figure(7.0, 3.2 * len(keys), dpi)
    axes = np.atleast_1d(fig.subplots(len(keys), 1))
    x = result.inputs[names[0]][pick]
    grid = _grid(result) if len(names) == 2 else None
    xlabel = _axis_label(names[0])
    for ax, key in zip(axes, keys):
        y = result.outputs[key][pick]
        if len(names) == 1:
            ax.plot(x, y, ".", ms=3 if len(x) > 500 else 6)
            ax.set_ylabel(label(key))
        elif grid is not None:
            xs, ys, ix, iy = grid
            surface = np.full((len(ys), len(xs)), np.nan)
            surface[iy, ix] = result.outputs[key]
            mesh = ax.pcolormesh(xs, ys, surface, shading="nearest", cmap="viridis")
            if min(len(xs), len(ys)) >= 3 and np.isfinite(surface).all():
                lines = ax.contour(xs, ys, surface, colors="white", linewidths=0.7)
                ax.clabel(lines, fontsize=7)
            fig.colorbar(mesh, ax=ax, label=label(key))
            ax.set_ylabel(_axis_label(names[1]))
        else:
            points = ax.scatter(x, result.inputs[names[1]][pick], c=y, s=8 if len(x) > 2000 else 30,
                                marker="s", cmap="viridis")
            fig.colorbar(points, ax=ax, label=label(key))
            ax.set_ylabel(_axis_label(names[1]))
        if not np.isfinite(result.outputs[key]).any():
            ax.text(0.5, 0.5, f"{key} is undefined in every run", transform=ax.transAxes,
                    ha="center", va="center", fontsize=9)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    shown = f"{len(x)} of {len(result)} runs" if stride > 1 else f"{len(result)} runs"
    invalid = f", {len(result.invalid)} invalid (not drawn)" if result.invalid else ""
    fig.suptitle(f"{title}  ({shown}{invalid})".strip(), fontsize=10)
    return png_bytes(fig)


def _grid(result: SweepResult):
    """(xs, ys, ix, iy) if the two inputs form a full grid, one run per point, else None."""
    x, y = result.inputs.values()
    xs, ix = np.unique(x, return_inverse=True)
    ys, iy = np.unique(y, return_inverse=True)
    full = len(xs) * len(ys) == len(x) and len(np.unique(ix * len(ys) + iy)) == len(x)
    return (xs, ys, ix, iy) if full and min(len(xs), len(ys)) >= 2 else None


def _axis_label(name: str) -> str:
    """A deck field with its unit; a scene's dotted key as it is (in the scene's units)."""
    if name not in INDEX:
        return name
    field = FIELDS[INDEX[name]]
    return f"{name} [{field.unit}]" if field.unit else name
