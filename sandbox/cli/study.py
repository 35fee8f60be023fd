"""``crash-sandbox study``: the report's studies (Part III, Sec. 5: Table III-3 and its figures)."""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
from pathlib import Path

from reference.side_impact import MODES
from reference.side_impact.modes import DEFAULT_MODE
from sandbox.cli.common import EXIT_OK, add_outputs, checked, printout_wanted
from sandbox.io.safety import (
    FORMAT_TAG,
    Output,
    check_outputs,
    check_output_folder,
    write_outputs,
)

DESCRIPTION = """\
The side-collision study of Part III, Sec. 5 (Table III-3): production and
prototype cars striking each other (Cases I-IV of Table III-2), each with
restraints of 300, 600, 1200, 2400 and 4800 lb/in.  Prints our table, the
report's and the differences.  The prototype's crush characteristics (Fig.
III-8) are lost; the set used is inferred from Table III-3 by calibration,
one per mode (--infer repeats the inference).
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("name", choices=("table-iii-3",), help="the study")
    p.add_argument("--mode", choices=tuple(MODES), default=DEFAULT_MODE, help="law set (as for side)")
    p.add_argument("--figures", metavar="DIR", help="write Figs. III-10 to III-19 as PNG files into DIR "
                   "(made if it does not exist)")
    p.add_argument("--infer", action="store_true", help="infer the prototype set from Table III-3 "
                   "again (about 15 s) and use it; prints the fit")
    add_outputs(p, {"csv": "write the table (ours, the report's, differences) as CSV",
                    "json": "write the table, its RMS miss and the car sets as JSON",
                    "html": "write a self-contained HTML report: the table and every figure of the study"},
                quiet="do not print the table")


def figure_files(folder: str | None, case_figures: dict) -> list[tuple[str, Path]]:
    """(what, path) of each figure file of the study in `folder`."""
    if folder is None:
        return []
    names = [(case, f"fig_iii_{a}_{b}_case_{case}.png") for case, (a, b) in case_figures.items()]
    names.append(("yielding", "fig_iii_18_19_yielding_restraint.png"))
    return [(what, Path(folder) / name) for what, name in names]


def _folder_to_make(folder: str | None) -> Path | None:
    """The --figures folder if it is still to be made; None if it exists (or is not asked
    for).  Refuses a file, or a folder whose parent is missing or not writable."""
    if folder is None or check_output_folder(folder, f"--figures {folder}"):
        return None
    return Path(os.path.realpath(folder))


def run(args) -> int:
    from sandbox.study import table_iii_3

    files = figure_files(args.figures, table_iii_3.CASE_FIGURES)
    to_make = _folder_to_make(args.figures)
    figures = [Output("--figures", path, "png") for _, path in files]
    targets, figure_targets = checked(args, ("csv", "json", "html"), extra=[] if to_make else figures)
    prototype = table_iii_3.PROTOTYPE[args.mode]
    show = printout_wanted(args, targets.values())
    if args.infer:
        fit = table_iii_3.infer_prototype(args.mode)
        side_k, side_g, front_k, front_g = (float(f"{v:.4g}") for v in fit.values)
        prototype = {"side": (side_k, side_g), "front": (front_k, front_g)}
        if show:
            sys.stdout.write("prototype inferred from Table III-3 (relative residuals):\n" + fit.report() + "\n")
    table = table_iii_3.study(args.mode, prototype)
    draw = functools.cache(lambda what: figure(what, args.mode, prototype))  # for the files and the HTML
    if show:
        sys.stdout.write(table.text())
    jobs = [(targets[k], make) for k, make in (
        ("csv", table.csv),
        ("json", lambda: json.dumps({FORMAT_TAG: "table iii-3 study", **table.as_dict()}, indent=2,
                                    allow_nan=False) + "\n"),
        ("html", lambda: study_html(table, args.mode, draw))) if k in targets]
    if to_make is not None:
        to_make.mkdir()
        figure_targets = check_outputs(figures)
    jobs += [(target, functools.partial(draw, what)) for (what, _), target in zip(files, figure_targets)]
    write_outputs(jobs)
    return EXIT_OK


def study_html(table, mode: str, draw) -> str:
    """The study's page: its table against the report's and every figure (`draw(what)`: its
    PNG bytes)."""
    from sandbox.render.report import study_report
    from sandbox.study import table_iii_3

    files = figure_files(".", table_iii_3.CASE_FIGURES)
    return study_report(table, text=table.text(), figures=[(path.stem, draw(what))
                                                            for what, path in files], mode=mode)


def figure(what: str, mode: str, prototype: dict) -> bytes:
    """One figure of the study as PNG bytes: a case's pair, or the yielding restraint."""
    from sandbox.render.study import case_png, yielding_png
    from sandbox.study import table_iii_3

    front, side = table_iii_3.CASES.get(what, ("prototype", "prototype"))
    cars = f"{front} car into {side} car"
    if what == "yielding":
        labels = [f"yield {g:g} lb" for g in table_iii_3.YIELD_LIMITS]
        return yielding_png(table_iii_3.yielding_results(mode, prototype), labels,
                            f"Sec. 5.2, Case II ({cars}): restraint 4800 lb/in, yielding ({mode})")
    a, b = table_iii_3.CASE_FIGURES[what]
    labels = [f"{k:g} lb/in" for k in table_iii_3.STIFFNESSES]
    return case_png(table_iii_3.case_results(what, mode, prototype), labels,
                    f"Figs. III-{a}/{b}: Case {what}, {cars} ({mode})")
