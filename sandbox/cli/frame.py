"""``crash-sandbox frame``: limit analysis of a planar frame (Part I)."""

from __future__ import annotations

import argparse

from sandbox.cli.common import (
    EXIT_RUN_FAILED,
    add_outputs,
    checked,
    gif_settings,
    lazy,
    number,
    ran,
    write_run,
)
from sandbox.io.safety import InputError

DESCRIPTION = """\
Limit analysis of a planar frame (Part I): the elastic-plastic, hinge-by-hinge
analysis from the first plastic hinge to collapse under a proportional
reference load.  FRAME is a TOML file: units = "kip-in" (FORCE-LENGTH, FORCE
lb, kip, N or kN, LENGTH in, ft, mm or m), [[node]] id x y [hinge],
[[member]] id i j E A I Mp [release_i release_j], [[support]] node fix,
[[load]] node fx fy mz, [control] node dof (x, y or rz).
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("frame", metavar="FRAME", help="frame file (TOML)")
    p.add_argument("--angle", metavar="DEG", help="turn the reference load by DEG degrees "
                   "(counterclockwise), as the report varies the impact direction")
    add_outputs(p, {"json": "write load factors, stiffness, hinges, curve, crush curve",
                    "csv": "write the load-deflection curve",
                    "png": "write the frame, its collapse mechanism and the curve",
                    "gif": "write the hinges forming as the load grows",
                    "html": "write a self-contained HTML report: the frame, the hinges, the collapse",
                    "crush": "write the force-deflection curve as a crush characteristic (TOML, lb "
                             "and in) for the spring and side-impact programs"},
                gif=("25", "1"), quiet="do not print the summary")


def run(args) -> int:
    from reference.frames import analyse
    from sandbox.io.load import load_frame

    frame = load_frame(args.frame)
    if args.angle is not None:
        frame = frame.rotated(number(args.angle, "--angle", "deg", "[-360, 360]"))
    if args.crush and not frame.units:
        raise InputError(f"--crush {args.crush}: a crush curve is in lb and in, so the frame needs "
                         "units = \"FORCE-LENGTH\" (e.g. \"kip-in\")")
    gif = gif_settings(args)
    if gif is not None:
        from sandbox.render.frames import FRAME_COUNT

        gif.check_size(0.0, frames=FRAME_COUNT)
    targets, _ = checked(args, ("json", "csv", "png", "gif", "crush", "html"), inputs=[args.frame])
    result = analyse(frame)
    if not ran("frame", result):
        return EXIT_RUN_FAILED
    from reference.frames.crush import CrushCurve
    from sandbox.io.writers import csv_text, json_text

    return write_run(args, targets, printout=lambda: summary_text(result),
                     tables={"json": lambda: json_text(result), "csv": lambda: csv_text(result),
                             "crush": lambda: CrushCurve.from_result(result).to_toml()},
                     png=lambda: lazy("sandbox.render.frames:frame_png")(result),
                     gif=lambda: lazy("sandbox.render.frames:frame_gif")(result, gif),
                     report=lambda png, animation: lazy("sandbox.render.report:frame_report")(
                         result, printout=summary_text(result), png=png, gif=animation))


def summary_text(result) -> str:
    """The analysis as a few lines of text."""
    u = result.frame.units or "consistent units"
    stiffness = (f"{result.initial_stiffness:.6g} (force per unit control deflection)"
                 if result.initial_stiffness is not None else f"none: {result.stiffness_note}")
    lines = [f"{result.frame.title}  ({u})",
             f"initial stiffness        {stiffness}",
             f"first hinge load factor  {result.first_hinge_load_factor:.6g}"
             if result.first_hinge_load_factor is not None
             else "first hinge load factor  none (no hinge forms under this load)",
             f"collapse load factor     {result.collapse_load_factor:.6g}" if result.collapse_load_factor
             else "collapse load factor     none (no mechanism forms under this load)",
             "", f"{'order':>5} {'member':>6} {'end':>3} {'node':>5} {'load factor':>12} {'rotation':>12}"]
    for h in result.hinges:
        note = "" if h.active else "  (unloaded, closed)"
        lines.append(f"{h.order:>5} {h.member:>6} {h.end:>3} {h.node:>5} {h.load_factor:>12.6g} "
                     f"{h.rotation:>12.4e}{note}")
    return "\n".join(lines) + "\n"
