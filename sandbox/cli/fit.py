"""``crash-sandbox fit``: calibrate deck parameters to targets (side impact or springs)."""

from __future__ import annotations

import argparse
import json
import sys

from reference.side_impact import APPENDIX_A, MODES
from reference.side_impact.modes import DEFAULT_MODE
from reference.side_impact.runner import step_counts
from sandbox.cli.common import (
    EXIT_OK,
    EXIT_RUN_FAILED,
    add_outputs,
    check_steps,
    checked,
    changed_deck,
    printout_wanted,
)
from sandbox.io.safety import FORMAT_TAG, InputError, write_outputs

DESCRIPTION = """\
Fit parameters to targets, as Demonstration Problem 5 matched an experiment
by iteration: bounded least squares (scipy, trust-region reflective) in log
parameters, residuals relative to each target.

  fit side [DECK]   --param KEY=lo:hi[:start]   KEY: a deck line number or name
  fit springs DECK  --param rate_I|yield_I|delay_I|mass_J|v0_J=lo:hi[:start]

Targets: --target KEY=VALUE (side: the summary keys of crash-sandbox sweep;
springs: peak_force_I, max_deflection_I, permanent_deflection_I,
separation_time_I, restitution_I, peak_acceleration_J) and --history
FILE:COLUMN, a whole time history: COLUMN against time_s of a CSV in the
program's own columns (side --csv, springs --csv).  Prints the fitted values
with standard errors, the residuals and the sensitivities d ln(output) / d
ln(parameter); inf: the targets do not determine that parameter (null in the
JSON, with a note).
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter}
MAX_EVALUATIONS = 10_000
"""The most least-squares evaluations a fit may ask for."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("program", choices=("side", "springs"), help="which program's deck")
    p.add_argument("deck", nargs="?", metavar="DECK", help="deck file (side: default Appendix A)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=lo:hi[:start]", help="parameter")
    p.add_argument("--target", action="append", default=[], metavar="KEY=VALUE", help="target value")
    p.add_argument("--history", action="append", default=[], metavar="FILE:COLUMN", help="target history")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="side: change a value of the deck first (as for side)")
    p.add_argument("--mode", choices=tuple(MODES), default=DEFAULT_MODE, help="side: law set")
    p.add_argument("--search", choices=("local", "global"), default="local",
                   help="local: least squares from the start values (default); global: a seeded "
                        "differential evolution over the whole box first, for fits with several "
                        "minima (an oscillation matched out of phase)")
    p.add_argument("--max-evaluations", type=int, default=200, metavar="N",
                   help=f"limit on the least-squares evaluations, 1 to {MAX_EVALUATIONS} (default 200)")
    add_outputs(p, {"json": "write the fit (values, residuals, sensitivities) as JSON"},
                quiet="do not print the fit")


def run(args) -> int:
    from sandbox.study import fit

    if not args.param:
        raise InputError("nothing to fit: give --param KEY=lo:hi[:start]")
    if not args.target and not args.history:
        raise InputError("nothing to fit to: give --target KEY=VALUE or --history FILE:COLUMN")
    if not 1 <= args.max_evaluations <= MAX_EVALUATIONS:
        raise InputError(f"--max-evaluations {args.max_evaluations}: valid range [1, {MAX_EVALUATIONS}]")
    parameters = [fit.Parameter.parse(spec) for spec in args.param]
    targets = [fit.Target.parse(spec) for spec in args.target]
    histories = []
    for spec in args.history:
        path, sep, column = spec.rpartition(":")
        if not sep or not path or not column:
            raise InputError(f"--history {spec!r}: expected FILE:COLUMN, e.g. run.csv:occupant_ay_g")
        histories.append(path)
        targets.append(fit.Target.history(path, column))
    if args.program == "side":
        from sandbox.io.load import load_side_input

        deck = changed_deck(load_side_input(args.deck)[0] if args.deck else APPENDIX_A, args)
        check_steps(int(step_counts(deck.as_array())[0][0]), dt=deck.calc_period, stop=deck.stop_time,
                    names=("calc_period", "stop_time"))
        out, _ = checked(args, ("json",), inputs=[args.deck, *histories])
        result = fit.fit_side(deck, parameters, targets, mode=args.mode, max_evaluations=args.max_evaluations,
                              search=args.search)
    else:
        from reference.springs.runner import step_counts as spring_steps
        from sandbox.cli.springs import load

        if args.deck is None:
            raise InputError("fit springs needs a DECK (TOML or RMN12 DATA statements)")
        if args.set:
            raise InputError("--set changes a side-impact deck; edit the spring deck instead")
        deck = load(args)
        check_steps(spring_steps(deck), dt=deck.dt, stop=deck.t_stop, names=("dt", "t_stop"),
                    unit="(deck units)")
        out, _ = checked(args, ("json",), inputs=[args.deck, *histories])
        result = fit.fit_springs(deck, parameters, targets, max_evaluations=args.max_evaluations,
                                 search=args.search)
    if printout_wanted(args, out.values()):
        sys.stdout.write(result.report())
    write_outputs([(t, lambda: json.dumps({FORMAT_TAG: "fit", **result.as_dict()}, indent=2,
                                          allow_nan=False) + "\n") for t in out.values()])
    return EXIT_OK if result.success else EXIT_RUN_FAILED
