"""``crash-sandbox sweep``: parameter sweeps and Monte Carlo studies of the side impact."""

from __future__ import annotations

import argparse
import functools
import sys
import time

from reference.side_impact import APPENDIX_A, MODES
from reference.side_impact.modes import DEFAULT_MODE
from reference.side_impact.result import SUMMARY_KEYS
from sandbox.cli.common import (
    EXIT_OK,
    add_outputs,
    check_steps,
    checked,
    changed_deck,
    printout_wanted,
    warner,
)
from sandbox.io.safety import InputError, write_outputs

DESCRIPTION = """\
Run many side impacts or sandbox scenes: DECK (Appendix A if none), or a
SCENE (a sandbox scene file, with [[vehicle]] tables), with some inputs
varied -- decks through the vectorised reference solver in batches, scenes
one by one in Pymunk.

  --grid KEY=v1,v2,...  or  KEY=start:stop:step   (repeatable: the full factorial,
                                                   the first grid varying slowest)
  --sample KEY=uniform(a,b)  or  KEY=normal(mean,sd)  -n N  --seed S
                                                  (repeatable: N seeded draws each)

Both together cross every grid point with the same N draws.  For a deck, KEY
is a deck line number 1-32 or a name; for a scene a dotted path in the scene
file, e.g. vehicle.striking.speed, vehicle.car.crush.front.stiffness,
vehicle.car.position.x, occupant.driver.restraint.stiffness, barrier.1.radius
(in the scene's units).  A value outside its valid range is an error (with
--keep-invalid it becomes an invalid run); a run that breaks a rule between
fields (a time step too coarse for the stiffnesses, two cars placed
overlapping) is run as invalid: its CSV row says why, its outputs are empty.
A study has at most 10 million runs.  A scene sweep times its second run and
stops, in one line with the estimate, if the whole would take over an hour
(--yes runs it anyway).
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter,
          "epilog": "outputs of a deck (CSV columns and --plot keys): " + ", ".join(SUMMARY_KEYS)
          + "; of a scene: see sandbox/study/scenes.py (per vehicle <name>.delta_v_mph, .max_crush_in ...)"}


def add_arguments(p: argparse.ArgumentParser) -> None:
    from sandbox.study.sweep import BATCH, MAX_SWEEP_SECONDS

    p.add_argument("deck", nargs="?", metavar="DECK|SCENE",
                   help="deck file (TOML or CTDVF1) or sandbox scene (TOML); default Appendix A")
    p.add_argument("--grid", action="append", default=[], metavar="KEY=VALUES", help="grid of a field")
    p.add_argument("--sample", action="append", default=[], metavar="KEY=DIST", help="random field")
    p.add_argument("-n", type=int, metavar="N", help="number of random draws (with --sample)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed, >= 0 (default 0)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="change a value of the base deck or scene (as for side; a scene by dotted KEY)")
    p.add_argument("--mode", choices=tuple(MODES), help=f"law set of a deck (as for side; default {DEFAULT_MODE})")
    p.add_argument("--keep-invalid", action="store_true",
                   help="run values outside a field's valid range as invalid runs instead of stopping")
    p.add_argument("--plot", action="append", metavar="KEY", help="output to plot in --png (repeatable; "
                   "default occupant_first_peak_lateral_g, struck_max_pen_in)")
    p.add_argument("--scheduler", metavar="WHERE", help="run the batches on Dask: local:N (a local "
                   "cluster of N worker processes) or a scheduler address (tcp://host:8786)")
    p.add_argument("--yes", action="store_true",
                   help="run a sweep of scenes even where its first run says the whole takes over "
                        f"{MAX_SWEEP_SECONDS / 3600:g} h")
    p.add_argument("--batch", type=int, default=BATCH, metavar="N",
                   help=f"runs per batch or Dask task at most (default {BATCH})")
    add_outputs(p, {"csv": "write one row per run: inputs, status, outputs",
                    "parquet": "write the same table as Parquet (needs pyarrow: the extra [parquet])",
                    "png": "write the outputs against the inputs as PNG",
                    "html": "write a self-contained HTML report: the response plots, every run (sortable)"},
                quiet="do not print the summary")


def _study(args):
    """The side impact's study of the DECK (with --set) or a sandbox scene's."""
    from sandbox.io.load import is_scene, load_scene, load_side_input
    from sandbox.study import sweep

    if args.deck and is_scene(args.deck):
        from sandbox.study.scenes import SceneStudy

        if args.mode is not None:
            raise InputError(f"--mode {args.mode} is for decks; a scene's laws are in the scene")
        scene = load_scene(args.deck)
        base = SceneStudy(scene)
        changes = {}
        for item in args.set:
            key, sep, value = item.partition("=")
            if not sep:
                raise InputError(f"--set {item!r}: expected KEY=VALUE, KEY a dotted path such as vehicle.car.speed")
            name = base.resolve(key)
            if name in changes:
                raise InputError(f"--set {name} is given twice; give it once")
            changes[name] = sweep.number_of(value, f"--set {item!r}")
        return SceneStudy(base.scene(changes)) if changes else base
    deck = changed_deck(load_side_input(args.deck)[0] if args.deck else APPENDIX_A, args)
    return sweep.SideStudy(deck, args.mode or DEFAULT_MODE)


def run(args) -> int:
    from sandbox.study import sweep

    study = _study(args)
    axes = [sweep.parse_grid(spec, study) for spec in args.grid]
    if args.sample and args.n is None:
        raise InputError("--sample needs -n N, the number of draws")
    if not args.sample and args.n is not None:
        raise InputError(f"-n {args.n} needs --sample KEY=uniform(a,b) or KEY=normal(mean,sd)")
    if not axes and not args.sample:
        raise InputError("nothing to vary: give --grid KEY=VALUES or --sample KEY=DIST -n N")
    if args.batch < 1:
        raise InputError(f"--batch {args.batch}: needs at least 1 run per batch")
    dists = [sweep.parse_sample(spec, study) for spec in args.sample]
    steps = study.steps
    if isinstance(study, sweep.SideStudy):
        check_steps(steps, dt=study.base.calc_period, stop=study.base.stop_time, names=("calc_period", "stop_time"))
    sweep.check_size(axes, args.n if dists else None, steps)
    samples = sweep.sample_runs(dists, args.n, args.seed) if dists else {}
    varied = sweep.crossed(sweep.grid_runs(axes), samples)
    keys = args.plot or list(study.keys[:2] if not isinstance(study, sweep.SideStudy)
                             else ("occupant_first_peak_lateral_g", "struck_max_pen_in"))
    unknown = [k for k in keys if k not in study.keys]
    if unknown:
        raise InputError(f"--plot {unknown[0]!r} is unknown; valid: {', '.join(study.keys)}")
    if not args.keep_invalid:
        study.check_ranges(varied)
    targets, _ = checked(args, ("csv", "parquet", "png", "html"), inputs=[args.deck])
    if "parquet" in targets:
        sweep.require_pyarrow()
    start = time.perf_counter()
    result = sweep.run(study, varied, batch=args.batch, scheduler=args.scheduler,
                       progress=sweep.terminal_progress(), limit_s=None if args.yes else sweep.MAX_SWEEP_SECONDS)
    seconds = time.perf_counter() - start
    if result.invalid:
        first = next(iter(result.invalid.items()))
        warner("sweep")(f"{len(result.invalid)} of {len(result)} runs are invalid (run {first[0]}: {first[1]})")
    if printout_wanted(args, targets.values()):
        sys.stdout.write(sweep.summary_text(result, seconds))
    title = args.deck or "Appendix A"

    @functools.cache  # the HTML report embeds the same picture
    def png():
        from sandbox.render.study import sweep_png

        return sweep_png(result, keys, title=title)

    def html():
        from sandbox.render.report import sweep_report

        side = isinstance(study, sweep.SideStudy)
        return sweep_report(result, title=f"{title}: sweep", png=png(), summary=sweep.summary_text(result, seconds),
                            base=study.base.as_dict() if side else study.base.as_read,
                            program="side" if side else "sandbox", mode=study.mode if side else "pymunk")

    jobs = {"csv": lambda: sweep.sweep_csv(result), "parquet": lambda: sweep.sweep_parquet(result), "png": png,
            "html": html}
    write_outputs([(targets[k], jobs[k]) for k in targets])
    return EXIT_OK
