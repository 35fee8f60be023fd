"""``crash-sandbox sandbox``: a planar crash of your own, from a scene file."""

from __future__ import annotations

import argparse

from sandbox.cli.common import (
    EXIT_OK,
    EXIT_RUN_FAILED,
    add_outputs,
    add_severity,
    check_cfc,
    check_mme,
    check_steps,
    checked,
    gif_settings,
    lazy,
    number,
    ran,
    warner,
    with_severity,
    write_mme,
    write_run,
)

DESCRIPTION = """\
Run a scene of the open sandbox: vehicles (boxes with a crush law on each
face, tires), walls and poles, occupants on their restraints, in Pymunk with
the report's laws; to the stop time, or until every vehicle is at rest.

SCENE is a TOML file: title, units ("US" or "SI"), [run] dt stop
print_period, [[vehicle]] (name, weight or mass, length, width, position,
heading, speed, [vehicle.crush], [vehicle.tires] ...), [[occupant]],
[[barrier]] (kind = "wall" or "pole"), [contact].  The scenes in
scenarios/sandbox/ show every key; sandbox/world/scene.py documents them.
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", metavar="SCENE", help="scene file (TOML)")
    p.add_argument("--method", choices=("pymunk",), default="pymunk",
                   help="pymunk: Pymunk's semi-implicit Euler with the forces inside its step")
    p.add_argument("--dt", metavar="S", help="integration step [s] ([run] dt)")
    p.add_argument("--stop", metavar="S", help="stop time [s] ([run] stop)")
    p.add_argument("--print-period", metavar="S", help="CSV row period [s] ([run] print_period)")
    add_outputs(p, {"csv": "write one row per print period: every body's position, velocity, acceleration, "
                           "every contact's forces and crush",
                    "json": "write the summary: each vehicle's delta-V, crush, rest; occupants; contacts; "
                            "events; the scene",
                    "gif": "write an animation (top view, to scale) as GIF",
                    "png": "write the time histories as PNG",
                    "html": "write a self-contained HTML report: the animation, tables, plots, severity, the scene"},
                gif=("200", "0.1"), quiet="do not print the summary")
    add_severity(p)


def load(args):
    """The scene of the command line, with the run flags applied."""
    from sandbox.io.load import load_scene
    from sandbox.world.scene import RUN_LIMITS

    scene = load_scene(args.scene)
    given = [(name, f"--{name.replace('_', '-')}") for name in RUN_LIMITS if getattr(args, name) is not None]
    run = {name: number(getattr(args, name), flag, "s", f"(0, {RUN_LIMITS[name]:g}]") for name, flag in given}
    return scene.with_run(**run, flags=dict(given)) if run else scene


warn = warner("sandbox")


def run(args) -> int:
    from sandbox.world import simulate, summary_text
    from sandbox.world.runner import step_count

    scene = load(args)
    gif = gif_settings(args)
    check_steps(step_count(scene), dt=scene.dt, stop=scene.stop, names=("dt", "stop"), warn=warn)
    check_cfc(args, scene.dt, "--dt" if args.dt is not None else "[run] dt")
    if gif is not None:
        gif.check_size(scene.stop)
    targets, _ = checked(args, ("csv", "json", "gif", "png", "html"), inputs=[args.scene])
    check_mme(args)
    result = simulate(scene, method=args.method)
    if not ran("sandbox", result):
        return EXIT_RUN_FAILED
    result, mme = with_severity(args, result)
    from reference import units
    from reference.severity.summary import severity_text
    from sandbox.io.writers import csv_text, json_text

    table = result.severity(0)
    for line in result.warnings(0, table):
        warn(line)
    write_run(args, targets,
              printout=lambda: summary_text(result) + severity_text(units.in_system(table, scene.units)),
              tables={"csv": lambda: csv_text(result), "json": lambda: json_text(result)},
              png=lambda: lazy("sandbox.render.scene:scene_png")(result),
              gif=lambda: lazy("sandbox.render.scene:gif_bytes")(result, 0, gif),
              report=lambda png, animation: lazy("sandbox.render.report:sandbox_report")(
                  result, printout=summary_text(result), png=png, gif=animation, fps=gif.fps))
    write_mme(args, mme)
    return EXIT_OK
