"""``crash-sandbox springs``: the lumped-mass, nonlinear-spring program of Part II (RMN12)."""

from __future__ import annotations

import argparse
import warnings

from sandbox.cli.common import (
    EXIT_RUN_FAILED,
    add_method_arguments,
    add_outputs,
    check_steps,
    checked,
    chosen_method,
    gif_settings,
    lazy,
    ran,
    warner,
    write_run,
)
from sandbox.io.safety import InputError

DESCRIPTION = """\
Run the lumped-mass, nonlinear-spring program of Part II (RMN12) on a deck
and print its output in the layout of Fig. II-8.

DECK is a TOML file (*.toml: title, units, [control] dt t_stop print_every,
[[mass]] id mass x0 v0, [[spring]] id from to rate yield delay, [[force]]
mass value [time]) or a text file of RMN12's DATA statements as the report
prints them, with optional lines E(J) = value for a constant force on mass J.
Mass 0 is the wall.  The program converts no units: results are in the
deck's.  Results are in the ground frame; a network free of the wall has its
rigid-body velocity in the JSON.
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("deck", metavar="DECK", help="TOML deck or RMN12 DATA statements")
    add_method_arguments(p, "rmn12", "RMN12's scheme (velocity Verlet)")
    p.add_argument("--dt", metavar="T", help="integration step (the deck's T)")
    p.add_argument("--stop", metavar="T", help="stop time (the deck's T2)")
    p.add_argument("--print-period", metavar="T", help="print interval in time, a multiple of dt (sets the "
                   "deck's R2 to print-period / dt)")
    p.add_argument("--print-every", metavar="N", help="print every N-th step (the deck's R2; the old "
                   "spelling of --print-period)")
    p.add_argument("--every-step", action="store_true", help="print and write every step")
    add_outputs(p, {"csv": "write time, x/v/a of every mass, force/xrel of every spring",
                    "json": "write peaks, deflections, separation, restitution",
                    "gif": "write an animation of the masses and springs",
                    "png": "write time histories and force-deflection loops",
                    "html": "write a self-contained HTML report: the animation, output, plots, inputs"},
                gif=("100", "0.25"), quiet="do not print the Fig. II-8 output")


def _control(args) -> dict:
    """--dt, --stop, --print-period (or --print-every) as deck control data, validated as the
    deck validates them."""
    out = {}
    for flag, name, attr, kind in (("--dt", "dt", "dt", float), ("--stop", "t_stop", "stop", float),
                                   ("--print-every", "print_every", "print_every", int),
                                   ("--print-period", "print_period", "print_period", float)):
        text = getattr(args, attr, None)
        if text is not None:
            try:
                out[name] = kind(text)
            except ValueError:
                raise InputError(f"{flag} {text!r} is not a {'whole ' if kind is int else ''}number") from None
    return out


warn = warner("springs")


def load(args):
    """The network of the command line, with the control flags applied."""
    from reference.springs import StepWarning
    from sandbox.io.load import load_spring_deck

    with warnings.catch_warnings():  # a coarse step is reported once, by run
        warnings.simplefilter("ignore", StepWarning)
        deck = load_spring_deck(args.deck)
        control = _control(args)
        if control:
            deck = deck.with_control(**control)
    return deck


def run(args) -> int:
    from reference.springs.runner import step_counts

    deck = load(args)
    method = chosen_method(args, "rmn12")
    gif = gif_settings(args)
    steps = step_counts(deck)
    check_steps(steps, dt=deck.dt, stop=deck.t_stop, names=("dt", "t_stop"), unit="(deck units)",
                warn=warn)
    if gif is not None:
        gif.check_size(steps * deck.dt)
    targets, _ = checked(args, ("csv", "json", "gif", "png", "html"), inputs=[args.deck])
    for message in deck.warnings:
        warn(message)
    every = args.every_step or bool(args.gif or args.png or args.html)
    record = "steps" if every else "print"
    from reference.springs import simulate

    result = simulate(deck, method=method, record=record)
    if not ran("springs", result):
        return EXIT_RUN_FAILED
    rows = result if args.every_step or not every else result.every(deck.print_every)
    from reference.springs.printout import report_text
    from sandbox.io.writers import csv_text, json_text

    title = deck.title or args.deck
    return write_run(args, targets, printout=lambda: report_text(rows),
                     tables={"csv": lambda: csv_text(rows), "json": lambda: json_text(result)},
                     png=lambda: lazy("sandbox.render.springs:springs_png")(result, title=title),
                     gif=lambda: lazy("sandbox.render.springs:gif_bytes")(result, 0, gif),
                     report=lambda png, animation: lazy("sandbox.render.report:springs_report")(
                         result, title=title, printout=report_text(rows), png=png, gif=animation, fps=gif.fps))
