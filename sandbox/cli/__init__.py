"""The ``crash-sandbox`` command line: one module per subcommand.

Only the subcommand being run is imported and given its arguments, so that
``crash-sandbox --help`` and ``crash-sandbox side --help`` start quickly; the
heavy libraries (matplotlib, pygame, scipy, pymunk) are imported inside the
commands that use them.  Every invalid input ends the run before anything is
written, with a one-line message on stderr and exit status 2 (see
`sandbox.cli.common`).
"""

from __future__ import annotations

import importlib
import sys
import warnings

from sandbox.cli.common import EXIT_INPUT, EXIT_INTERRUPTED, Parser, brief, warner

COMMANDS = {
    "side": "side impact (Part III, Appendix A by default)",
    "springs": "masses and nonlinear springs (Part II, RMN12)",
    "frame": "limit analysis of planar frames (Part I)",
    "sandbox": "a planar crash of your own: vehicles, walls, poles, occupants (a scene file)",
    "play": "a crash in a window: play, pause, step, scrub; move a scene's vehicles and run again",
    "study": "the report's studies (Table III-3, Figs. III-10 to III-19)",
    "sweep": "parameter sweeps and Monte Carlo studies of the side impact",
    "fit": "calibrate deck parameters to targets (side impact or springs)",
}
"""Subcommand: one-line help.  Each is the module sandbox.cli.<name>."""


def build_parser(command: str | None = None) -> Parser:
    """The parser, with the full arguments of `command` (the others as names only)."""
    parser = Parser(prog="crash-sandbox",
                    description="The three programs of CAL report YB-2684-V-5 (1969) as a 2-D crash sandbox.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)
    for name, summary in COMMANDS.items():
        if name != command:
            sub.add_parser(name, help=summary, add_help=False)
            continue
        module = importlib.import_module(f"sandbox.cli.{name}")
        p = sub.add_parser(name, help=summary, **module.PARSER)
        module.add_arguments(p)
        p.set_defaults(run=module.run, parser=p)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(command if command in COMMANDS else None)
    args, extra = parser.parse_known_args(argv)
    if extra:
        args.parser.error(f"unrecognized arguments: {' '.join(extra)}")
    from reference.core import InputError

    warn = warner(args.command)
    warnings.showwarning = lambda message, category, *_, **__: warn(message)
    try:
        return args.run(args)
    except InputError as exc:
        sys.stderr.write(f"crash-sandbox {args.command}: error: {brief(str(exc))}\n")
        return EXIT_INPUT
    except KeyboardInterrupt:
        sys.stderr.write(f"crash-sandbox {args.command}: interrupted; nothing was written\n")
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
