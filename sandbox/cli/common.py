"""What every subcommand shares: the parser, the output flags (declared once), the deck
changes, the size limits, and how a run ends.

The promise (README, "Bad input"): an invalid value, an unknown key, a wrong
type, a non-physical number, a path that is not a regular file or a run too
big to finish stops the command before anything is written, with one line on
stderr naming the parameter, its value, its unit and the valid range, and exit
status 2; no traceback, no half-written output, no existing file harmed.
Ctrl-C stops a run with one line and exit status 130, leaving nothing behind.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import math
import re
import sys
from collections.abc import Callable, Iterable, Sequence

from reference.core import num, shown
from reference.side_impact.deck import resolve_key
from sandbox.io.safety import InputError, Output, Target, check_outputs, to_stdout, write_outputs

EXIT_OK, EXIT_RUN_FAILED, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130

MAX_STEPS = 1_000_000
"""The most integration steps one run may take (about 3 minutes for the side impact on
one core); a longer run is refused before it starts."""
WARN_STEPS = 100_000
"""Above this many steps a run says on stderr that it will take a while."""


LONG_WORD = 120
"""The longest word a message echoes whole [characters]: a longer one (a value typed or
pasted at length) is shown by its start, its end and its length."""
LONG_MESSAGE = 2000
"""The longest message printed whole [characters]."""


def brief(message: str) -> str:
    """`message` with every word over `LONG_WORD` characters shortened, and the whole
    shortened in its middle beyond `LONG_MESSAGE`.

    >>> message = brief("name = " + "x" * 100000 + " is not a name")
    >>> len(message), message[-40:]
    (136, 'x...xx (100000 characters) is not a name')
    """
    message = re.sub(rf"\S{{{LONG_WORD + 1},}}", lambda m: f"{m[0][:LONG_WORD - 30]}...{m[0][-2:]} ({len(m[0])} "
                     "characters)", message)
    if len(message) > LONG_MESSAGE:
        half = LONG_MESSAGE // 2
        message = f"{message[:half]} ... {message[-half:]} ({len(message)} characters)"
    return message


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``crash-sandbox side: error: ...``, exit 2."""

    def error(self, message: str):
        self.exit(EXIT_INPUT, f"{self.prog}: error: {brief(message)}\n")


OUTPUT_FLAGS = {
    "csv": ("--csv", "FILE", "csv"),
    "json": ("--json", "FILE", "json"),
    "png": ("--png", "FILE", "png"),
    "gif": ("--gif", "FILE", "gif"),
    "crush": ("--crush", "FILE", "crush"),
    "parquet": ("--parquet", "FILE", "parquet"),
    "html": ("--html", "FILE", "html"),
}
"""Every output flag: the option, its metavar and the kind of file it writes."""


def add_outputs(p: argparse.ArgumentParser, helps: dict[str, str], *, gif: tuple[str, str] | None = None,
                quiet: str = "do not print the results") -> None:
    """Add the output flags in `helps` (key of OUTPUT_FLAGS -> help text), the animation
    settings if `gif` gives their defaults (frames per simulated second, playback speed),
    and --quiet.  ``-`` writes a text output to standard output (and leaves the printout out)."""
    out = p.add_argument_group("outputs (FILE may be - for standard output, text outputs only)")
    for key, text in helps.items():
        option, metavar, _ = OUTPUT_FLAGS[key]
        out.add_argument(option, metavar=metavar, help=text)
    if gif is not None:
        fps, speed = gif
        out.add_argument("--gif-size", metavar="WxH", default="640x480", help="frame size [px] (640x480)")
        out.add_argument("--gif-fps", metavar="N", default=fps, help=f"frames per simulated second ({fps})")
        out.add_argument("--gif-speed", metavar="X", default=speed,
                         help=f"playback speed, simulated seconds per second ({speed})")
    out.add_argument("--quiet", action="store_true", help=quiet)


def add_severity(p: argparse.ArgumentParser) -> None:
    """--cfc and --mme: the channel class of the severity metrics and CSV accelerations, and
    the ISO-MME data set."""
    group = p.add_argument_group("severity")
    group.add_argument("--cfc", type=int, choices=(60, 180, 600, 1000), metavar="CLASS",
                       help="filter the acceleration channels (CSV, plots, severity metrics) with the SAE J211 "
                            "/ ISO 6487 channel frequency class CLASS: 60, 180, 600 or 1000")
    group.add_argument("--flail-space", choices=("standard", "compartment"), default="standard",
                       help="the occupant's flail space for OIV, ORA and THIV: standard (0.6 m forward, 0.3 m "
                            "to each side) or compartment (the deck's or scene's compartment walls)")
    group.add_argument("--mme", metavar="DIR", help="write the run as an ISO-MME data set into DIR (a new or "
                                                   "empty folder): vehicle and occupant accelerations, velocities")


def check_mme(args):
    """The --mme folder, checked before the run (None without --mme)."""
    if not getattr(args, "mme", None):
        return None
    from sandbox.io.mme import check_folder

    return check_folder(args.mme)


def check_cfc(args, dt: float, where: str) -> None:
    """Refuse, before the run, a --cfc class that the record's step `dt` [s] (named `where`)
    cannot carry."""
    from reference.severity.filters import CFC_CLASSES, DESIGN_FACTOR, largest_step

    cfc = getattr(args, "cfc", None)
    if cfc is None or dt < largest_step(cfc):
        return
    fits = [str(c) for c in CFC_CLASSES if dt < largest_step(c)]
    valid = f"the classes this step allows: {', '.join(fits)}" if fits else "no class fits this step"
    raise InputError(f"--cfc {cfc}: needs a step below {num(largest_step(cfc))} s (its design frequency "
                     f"{num(DESIGN_FACTOR * cfc)} Hz under the Nyquist frequency), and {where} = {num(dt)} s; "
                     f"{valid}")


def with_severity(args, result):
    """The result with the --cfc class, and the --mme data set's files (None without).  A
    record too short to be filtered is refused in one line."""
    import dataclasses

    from reference.severity.filters import MIN_SAMPLES

    cfc, mme = getattr(args, "cfc", None), getattr(args, "mme", None)
    records = result.severity_records(0) if cfc or mme else None  # built once, for both
    if cfc and len(records[0][0].t) < MIN_SAMPLES:
        samples = len(records[0][0].t)
        raise InputError(f"--cfc {cfc}: the run's record has {samples} sample{'s' * (samples != 1)} "
                         f"(it ended at once); a filter needs at least {MIN_SAMPLES}: run it without --cfc")
    if cfc or getattr(args, "flail_space", "standard") != "standard":
        result = dataclasses.replace(result, cfc=cfc, flail=args.flail_space)
    files = None
    if mme:
        from sandbox.io.mme import data_set

        vehicles, occupants, _ = records
        title = result.runs[0].scene.title if hasattr(result, "runs") else "side impact"
        files = data_set(vehicles, occupants, title=title, cfc=cfc)
    return result, files


def write_mme(args, files) -> None:
    if files is not None:
        from sandbox.io.mme import write_folder

        write_folder(args.mme, files)


def lazy(path: str) -> Callable:
    """The function at ``module:name``, imported when it is first called: the renderers
    import pygame and matplotlib, which a run without pictures does without."""
    module, _, name = path.partition(":")
    return lambda *a, **k: getattr(importlib.import_module(module), name)(*a, **k)


def ran(command: str, result) -> bool:
    """Whether the run succeeded; a failed one is said in one line (nothing is written)."""
    if not result.success:
        sys.stderr.write(f"crash-sandbox {command}: error: {result.message} Nothing was written.\n")
    return result.success


def write_run(args, targets: dict[str, Target], *, printout: Callable[[], str], tables: dict[str, Callable],
              png: Callable[[], bytes] | None = None, gif: Callable[[], bytes] | None = None,
              report: Callable[[bytes, bytes], str] | None = None) -> int:
    """The end of every program's run: its printout (unless --quiet, or an output goes to
    standard output), then each output asked for -- `tables` (key -> its text), the PNG,
    the GIF and the HTML `report` (given the same PNG and GIF: each is made once) --
    written atomically (`write_outputs`)."""
    if printout_wanted(args, targets.values()):
        sys.stdout.write(printout())
    png, gif = (functools.cache(f) if f is not None else None for f in (png, gif))
    makers = {**tables, "png": png, "gif": gif, "html": (lambda: report(png(), gif())) if report else None}
    write_outputs([(targets[k], makers[k]) for k in targets])
    return EXIT_OK


def outputs(args, keys: Iterable[str]) -> list[Output]:
    """The outputs `keys` of a parsed command line, as `Output`s."""
    return [Output(OUTPUT_FLAGS[k][0], getattr(args, k), OUTPUT_FLAGS[k][2]) for k in keys]


def checked(args, keys: Iterable[str], inputs: Iterable = (), extra: Sequence[Output] = ()
            ) -> tuple[dict[str, Target], list[Target]]:
    """Check the outputs `keys` of the command line and the `extra` ones before the run: the
    targets of `keys` that were asked for, by key, and those of `extra`, in order."""
    asked = outputs(args, keys)
    targets = check_outputs([*asked, *extra], inputs=[p for p in inputs if p])
    options = {OUTPUT_FLAGS[k][0]: k for k in keys}
    named = {options[t.output.option]: t for t in targets if t.output in asked}
    return named, [t for t in targets if t.output not in asked]


def printout_wanted(args, targets: Iterable[Target]) -> bool:
    """Print the results unless --quiet or an output goes to standard output."""
    return not args.quiet and not to_stdout(list(targets))


def gif_settings(args):
    """The validated animation settings, or None without --gif or --html (which inlines it)."""
    if not (getattr(args, "gif", None) or getattr(args, "html", None)):
        return None
    from sandbox.render.settings import GifSettings

    width, height = size(args.gif_size, "--gif-size")
    return GifSettings(width=width, height=height, fps=args.gif_fps, speed=args.gif_speed)


def size(text: str, option: str) -> tuple[int, int]:
    """WIDTHxHEIGHT in pixels from a command-line option, or a one-line error."""
    width, sep, height = text.lower().partition("x")
    if not sep or not (width + height).isascii() or not width.isdigit() or not height.isdigit():
        raise InputError(f"{option} {text!r}: expected WIDTHxHEIGHT in pixels, e.g. 640x480")
    return int(width), int(height)


def changed_deck(deck, args, timing: Sequence[tuple[str, str]] = ()):
    """`deck` with the --set KEY=VALUE items and the timing flags (flag attribute, deck name)
    of the command line.  The same field given twice -- by line and by name, or by --set and
    a flag -- is refused, naming both; a value that is refused names the setting that gave
    it (a rule between fields, every setting given)."""
    from reference.side_impact.fields import FIELDS, INDEX

    changes: dict[str, str] = {}
    given: dict[str, str] = {}
    items = [("--set", item) for item in getattr(args, "set", [])]
    for attr, name in timing:
        value = getattr(args, attr, None)
        if value is not None:
            items.append((f"--{attr.replace('_', '-')}", f"{name}={value}"))
    for flag, item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"{flag} {item!r}: expected KEY=VALUE, with KEY a line number 1-32 or a name")
        name = resolve_key(key)
        spelled = f"--set {item}" if flag == "--set" else f"{flag} {value}"
        if name in given:
            raise InputError(f"{given[name]} and {spelled} both set {name}; give it once")
        given[name] = spelled
        changes[name] = value.strip()
        try:
            FIELDS[INDEX[name]].check(changes[name])
        except InputError as exc:
            raise InputError(f"{spelled}: {exc}") from None
    try:
        return deck.with_changes(changes)
    except InputError as exc:
        if not given:
            raise
        raise InputError(f"{', '.join(given.values())}: {exc}") from None


def warner(command: str) -> Callable[[str], None]:
    """A function printing one warning line of `command` on standard error."""
    return functools.partial(_warn, command)


def _warn(command: str, message: str) -> None:
    sys.stderr.write(f"crash-sandbox {command}: warning: {brief(str(message))}\n")


def check_steps(steps: int, *, dt: float, stop: float, names: tuple[str, str], unit: str = "s",
                warn: Callable[[str], None] | None = None) -> None:
    """Refuse a run of more than MAX_STEPS steps (naming the step and stop fields), and warn
    (through `warn`) above WARN_STEPS."""
    dt_name, stop_name = names
    if steps > MAX_STEPS:
        raise InputError(f"{dt_name} = {num(dt)} {unit} with {stop_name} = {num(stop)} {unit} is "
                         f"{steps:.3g} steps; valid: at most {MAX_STEPS:.0e} steps, i.e. {dt_name} >= "
                         f"{num(stop / MAX_STEPS)} {unit} for this {stop_name}")
    if steps > WARN_STEPS and warn is not None:
        warn(f"{steps} steps ({dt_name} = {num(dt)} {unit}, {stop_name} = {num(stop)} {unit}): "
             "this run takes a while")


def number(text: str, option: str, unit: str, valid: str) -> float:
    """A finite number from a command-line option, or a one-line error."""
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{option} {text!r} is not a number; valid range {valid} {unit}".rstrip()) from None
    if not math.isfinite(value):
        raise InputError(f"{option} {text} is not a finite number; valid range {valid} {unit}".rstrip())
    return value



ENGINE_METHODS = {"report": "pymunk-report", "pymunk": "pymunk"}
"""The engine's schemes (the old spelling --engine pymunk --scheme S) and their methods."""


def add_method_arguments(p: argparse.ArgumentParser, reference: str, what: str) -> None:
    """--method (the reference method `reference`, pymunk-report, pymunk), and the old
    spellings --engine and --scheme, which keep working."""
    g = p.add_argument_group("method")
    g.add_argument("--method", choices=(reference, *ENGINE_METHODS.values()),
                   help=f"{reference}: {what} in numpy (the default); pymunk-report: the same scheme "
                        "carried by Pymunk's hooks (bit-identical); pymunk: Pymunk's own integration")
    g.add_argument("--engine", choices=("reference", "pymunk"),
                   help="old spelling: --engine pymunk is --method pymunk-report")
    g.add_argument("--scheme", choices=tuple(ENGINE_METHODS),
                   help="old spelling, with --engine pymunk: report is --method pymunk-report, pymunk "
                        "is --method pymunk")


def chosen_method(args, reference: str, table_scheme: str | None = None, table: bool = False) -> str:
    """The method of a command line: --method, else the old spellings (--engine, --scheme),
    else a deck's [engine] table (its scheme, pymunk-report by default), else `reference`."""
    if args.scheme and args.engine != "pymunk" and not table:
        raise InputError("--scheme is an engine option; add --engine pymunk (or give --method)")
    old = None
    if args.engine == "reference":
        old = reference
    elif args.engine == "pymunk" or table:
        scheme = args.scheme or table_scheme or "report"
        if scheme not in ENGINE_METHODS:
            raise InputError(f"[engine] scheme = {shown(scheme)} is unknown; valid: {', '.join(ENGINE_METHODS)}")
        old = ENGINE_METHODS[scheme]
    if args.method and args.engine and old != args.method:
        raise InputError(f"--method {args.method} and --engine {args.engine}"
                         f"{' --scheme ' + args.scheme if args.scheme else ''} disagree; give --method alone")
    return args.method or old or reference
