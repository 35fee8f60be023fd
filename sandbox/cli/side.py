"""``crash-sandbox side``: the side-impact program of Part III (CTDV)."""

from __future__ import annotations

import argparse

from reference.side_impact import APPENDIX_A, MODES
from reference.side_impact.deck import field_table
from reference.side_impact.modes import DEFAULT_MODE
from reference.side_impact.runner import step_counts
from sandbox.cli.common import (
    EXIT_OK,
    EXIT_RUN_FAILED,
    add_method_arguments,
    add_outputs,
    add_severity,
    check_cfc,
    check_mme,
    check_steps,
    changed_deck,
    checked,
    chosen_method,
    gif_settings,
    lazy,
    ran,
    warner,
    with_severity,
    write_mme,
    write_run,
)
from sandbox.io.safety import InputError

DESCRIPTION = """\
Run the side-impact program of Part III (CTDV) on a deck and print the
report's tables.  With no DECK it runs Appendix A.

DECK is a TOML file of name = value pairs (*.toml; fields not given keep
their Appendix A value; an optional [engine] table holds the engine options
below by name, e.g. walls = "contact", wall_restitution = 0.2) or the
report's data file CTDVF1 (any other name: one value per line in line order
1-32, optionally followed by the four identification numbers).  --set changes
a value by line number or by name, as program CTDV04 did: --set 32=4000 and
--set restraint_force_limit=4000 are the same.
"""
PARSER = {"description": DESCRIPTION, "epilog": "deck fields (report units):\n" + field_table(),
          "formatter_class": argparse.RawDescriptionHelpFormatter}
TIMING = (("dt", "calc_period"), ("stop", "stop_time"), ("print_period", "print_period"))
"""The timing flags and the deck fields they set."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    from sandbox.engine.options import WALLS

    add_deck_arguments(p)
    add_method_arguments(p, "ctvdyn", "the report's CTVDYN scheme")
    engine = p.add_argument_group("physics engine options (methods pymunk-report, pymunk)")
    engine.add_argument("--walls", choices=WALLS, help="pass: the report's compartment, OC "
                        "flagged once (default); contact: the occupant collides with the walls")
    engine.add_argument("--wall-restitution", metavar="E",
                        help="occupant-wall restitution [0, 1] (default 0; --walls contact)")
    engine.add_argument("--wall-friction", metavar="MU",
                        help="occupant-wall friction coefficient [0, 10] (default 0)")
    engine.add_argument("--occupant-radius", metavar="IN",
                        help="radius of the occupant's circle [in] (default 2; --walls contact)")
    add_outputs(p, {"csv": "write the print rows and event rows as CSV",
                    "json": "write the summary (peaks, events, deck) as JSON",
                    "gif": "write an animation (top view, to scale) as GIF",
                    "png": "write the plot of Figs. III-10/11 (decelerations, penetrations) as PNG",
                    "html": "write a self-contained HTML report: the animation, tables, plots, severity, inputs"},
                gif=("500", "0.05"), quiet="do not print the report's tables")
    add_severity(p)


def add_deck_arguments(p: argparse.ArgumentParser) -> None:
    """DECK, --set, --mode and the timing flags (side, and the studies on side-impact decks)."""
    p.add_argument("deck", nargs="?", metavar="DECK", help="deck file (TOML or CTDVF1); default Appendix A")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="change a deck value; KEY is a line number 1-32 or a name (repeatable)")
    p.add_argument("--mode", choices=tuple(MODES), default=DEFAULT_MODE,
                   help="the law set: as_run, the 1969 program as its tables show it (default); "
                        "as_run_relational, its other reading of CTDVIN 600; as_documented, the report's text")
    p.add_argument("--dt", metavar="S", help="calculation period [s] (deck line 2)")
    p.add_argument("--stop", metavar="S", help="stop time [s] (deck line 1)")
    p.add_argument("--print-period", metavar="S", help="print period [s] (deck line 3), a multiple of dt")


ENGINE_OPTIONS = ("walls", "wall_restitution", "wall_friction", "occupant_radius")
"""The engine's options by name (flags and the keys of a deck's [engine] table)."""


def method_and_options(args, table: dict | None):
    """The method and the engine options: a deck's [engine] table and the flags (which win);
    None for the reference method."""
    from sandbox.engine.options import EngineOptions

    table = dict(table or {}) if table is not None else None
    if table is not None:
        unknown = [k for k in table if k not in (*ENGINE_OPTIONS, "scheme")]
        if unknown:
            raise InputError(f"[engine] {unknown[0]} is unknown; valid keys: scheme, {', '.join(ENGINE_OPTIONS)}")
    method = chosen_method(args, "ctvdyn", (table or {}).pop("scheme", None), table is not None)
    given = {name: getattr(args, name) for name in ENGINE_OPTIONS if getattr(args, name) is not None}
    if method == "ctvdyn":
        if given:
            flag = "--" + next(iter(given)).replace("_", "-")
            raise InputError(f"{flag} is an engine option; add --engine pymunk (or --method pymunk-report)")
        return method, None
    return method, EngineOptions(**{**(table or {}), **given})


warn = warner("side")


def load(args):
    """The deck of the command line (file, --set and timing flags) and its [engine] table."""
    from sandbox.io.load import load_side_input

    deck, table = load_side_input(args.deck) if args.deck else (APPENDIX_A, None)
    return changed_deck(deck, args, TIMING), table


def run(args) -> int:
    deck, table = load(args)
    method, options = method_and_options(args, table)
    gif = gif_settings(args)
    n_steps, _ = step_counts(deck.as_array())
    check_steps(int(n_steps[0]), dt=deck.calc_period, stop=deck.stop_time,
                names=("calc_period", "stop_time"), warn=warn)
    check_cfc(args, deck.calc_period, "--dt" if args.dt is not None else "calc_period")
    if gif is not None:
        gif.check_size(n_steps[0] * deck.calc_period)
    targets, _ = checked(args, ("csv", "json", "gif", "png", "html"), inputs=[args.deck])
    check_mme(args)
    from reference.side_impact import simulate

    result = simulate(deck, mode=args.mode, method=method, options=options, record="steps")
    if not ran("side", result):
        return EXIT_RUN_FAILED
    result, mme = with_severity(args, result)
    from reference.severity.summary import severity_text
    from reference.side_impact.printout import report_text
    from sandbox.io.writers import csv_text, json_text

    name = args.deck or "Appendix A"
    write_run(args, targets, printout=lambda: report_text(result) + severity_text(result.severity(0)),
              tables={"csv": lambda: csv_text(result), "json": lambda: json_text(result)},
              png=lambda: lazy("sandbox.render.plots:side_impact_png")(
                  [("", result, 0)], title=f"{name}  ({result.mode}, {result.method})"),
              gif=lambda: lazy("sandbox.render.side:gif_bytes")(result, 0, gif),
              report=lambda png, animation: lazy("sandbox.render.report:side_report")(
                  result, title=f"{name}: side impact", printout=report_text(result), png=png, gif=animation,
                  fps=gif.fps))
    write_mme(args, mme)
    return EXIT_OK
