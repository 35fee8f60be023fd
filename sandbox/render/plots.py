"""Plots of side-impact results in the style of the report's Figs. III-10 and III-11.

Top: the occupant's lateral deceleration against time (Fig. III-10, one
curve per result, e.g. a family of restraint stiffnesses).  Middle and
bottom: the vehicles' decelerations and their penetrations against time
(Fig. III-11).
Decelerations are plotted positive in the crush pulse: the occupant's and
vehicle 1's along vehicle 1's -y axis (the direction vehicle 2 pushes), and
vehicle 2's against its heading.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from reference import units
from reference.side_impact.result import SideImpactResult
from sandbox.render.figure import figure, png_bytes


def curves(result: SideImpactResult, i: int) -> dict[str, np.ndarray]:
    """Scenario i's plotted quantities at every recorded step and print line: t [s],
    decelerations [g] (occupant, struck, striking), penetrations pen_1, pen_2 [in] and the
    occupant's lateral displacement in the struck car [in]."""
    c = result.histories(i)
    cos1, sin1 = np.cos(c["yaw_1"]), np.sin(c["yaw_1"])
    heading2 = np.stack([np.sin(c["yaw_2"]), -np.cos(c["yaw_2"])])
    out = {
        "t": c["t"],
        "occupant": -units.g_from_in_s2(c["ay_3"] * cos1 - c["ax_3"] * sin1),
        "struck": -units.g_from_in_s2(c["ay_1"] * cos1 - c["ax_1"] * sin1),
        "striking": -units.g_from_in_s2(c["ax_2"] * heading2[0] + c["ay_2"] * heading2[1]),
        "pen_1": c["pen_1"],
        "pen_2": c["pen_2"],
        "occupant_lateral": c["occupant_dy"],
    }
    if result.cfc is not None and result.record == "steps":  # the decelerations as the CSV filters them
        from reference.severity.filters import cfc_filter

        dt = float(c["t"][1] - c["t"][0])
        for name in ("occupant", "struck", "striking"):
            out[name] = cfc_filter(out[name], dt, result.cfc)
    return out


def side_impact_png(runs: Sequence[tuple[str, SideImpactResult, int]], title: str = "",
                    dpi: int = 110) -> bytes:
    """A three-panel PNG of one or more runs, each given as (label, result, scenario index)."""
    fig = figure(8.0, 9.0, dpi)
    top, middle, bottom = fig.subplots(3, 1, sharex=True)
    for n, (label, result, i) in enumerate(runs):
        c = curves(result, i)
        top.plot(c["t"], c["occupant"], label=label, lw=1.4)
        style = {"color": f"C{n}", "lw": 1.2}
        middle.plot(c["t"], c["struck"], ls="-", **style)
        middle.plot(c["t"], c["striking"], ls="--", **style)
        bottom.plot(c["t"], c["pen_1"], ls="-", **style)
        bottom.plot(c["t"], c["pen_2"], ls="--", **style)
        for t, code in result.events(i):
            top.axvline(t, color=f"C{n}", lw=0.5, alpha=0.5)
            top.annotate(code, (t, 1.0), xycoords=("data", "axes fraction"), fontsize=7,
                         color=f"C{n}", ha="center", va="bottom")
    top.set_ylabel("occupant lateral deceleration [g]")
    top.axhline(0, color="0.6", lw=0.6)
    if any(label for label, _, _ in runs):
        top.legend(fontsize=8, loc="lower left")
    top.grid(alpha=0.3)
    middle.set_ylabel("vehicle deceleration [g]")
    bottom.set_ylabel("penetration [in]")
    middle.set_title("solid: struck car (lateral)   dashed: striking car (along its heading)",
                     fontsize=8)
    bottom.set_title("solid: struck car (side crush f1)   dashed: striking car (front crush f2)",
                     fontsize=8)
    bottom.set_xlabel("time [s]")
    for ax in (middle, bottom):
        ax.axhline(0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    return png_bytes(fig)
