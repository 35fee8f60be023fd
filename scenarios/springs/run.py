"""The five sample problems of Part II: printout, CSV, JSON, plot and animation each.

    python scenarios/springs/run.py                    # all, into out/springs/
    python scenarios/springs/run.py problem5 --out DIR

Each problem writes NAME.txt (the Fig. II-8 printout), NAME.csv, NAME.json,
NAME.png (time histories with the exact solution where the network is
linear, and force-deflection loops, as Figs. II-7 to II-17) and NAME.gif.
Problem 5 runs to 0.25 s, past the deck's 0.14 s, so that the cars separate
and the coefficient of restitution is in the JSON.
"""

from __future__ import annotations

from pathlib import Path

from reference.springs import simulate
from reference.springs.printout import report_text
from sandbox.io import check_outputs, csv_text, json_text, load_spring_deck, write_atomic
from sandbox.io.scripts import run_named
from sandbox.render.settings import GifSettings
from sandbox.render.springs import gif_bytes, springs_png

HERE = Path(__file__).parent
PROBLEMS = {
    "problem1": {}, "problem2": {}, "problem3": {}, "problem4_elastic": {},
    "problem4_plastic": {}, "problem4_bottoming": {}, "problem5": {"t_stop": 0.25},
}
"""name: control changes."""
ANIMATION = {"problem1": 100.0, "problem3": 100.0, "problem5": 100.0}
"""Frames per simulated second where the default (10, for runs of 1-2 s) is too coarse."""


def run(name: str, out: Path) -> None:
    deck = load_spring_deck(HERE / f"{name}.toml")
    if PROBLEMS[name]:
        deck = deck.with_control(**PROBLEMS[name])
    paths = {kind: out / f"{name}.{kind}" for kind in ("txt", "csv", "json", "png", "gif")}
    check_outputs([(kind, path, "text" if kind == "txt" else kind) for kind, path in paths.items()])
    result = simulate(deck, record="steps")
    printed = result.every(deck.print_every)
    fps = ANIMATION.get(name, 10.0)
    write_atomic(paths["txt"], report_text(printed))
    write_atomic(paths["csv"], csv_text(printed))
    write_atomic(paths["json"], json_text(result))
    write_atomic(paths["png"], springs_png(result))
    write_atomic(paths["gif"], gif_bytes(result, 0, GifSettings(fps=fps, speed=min(1.0, 25.0 / fps))))
    spring = result.summary_dict()["springs"]
    print(f"{name}: peak force {[s['peak_force'] for s in spring]}, separation "
          f"{[s['separation_time'] for s in spring]}")


def main(argv=None) -> None:
    run_named(__doc__.splitlines()[0], list(PROBLEMS), run, Path("out") / "springs", "problem", argv)


if __name__ == "__main__":
    main()
