"""Side-impact scenarios: the report's tables, CSV, JSON, a plot and an animation each.

    python scenarios/side_impact.py                 # all, into out/side_impact/
    python scenarios/side_impact.py oblique --out DIR

Each scenario writes NAME.txt (the printout), NAME.csv, NAME.json, NAME.png
(Figs. III-10/11 style) and NAME.gif.  ``restraint_family`` also plots Case I
of Table III-3 for restraint stiffnesses of 300 to 4800 lb/in, as Figs.
III-10 and III-11 do.
"""

from __future__ import annotations

from pathlib import Path

from reference.side_impact import APPENDIX_A, DeckBatch, simulate
from reference.side_impact.printout import report_text
from sandbox.cli.common import ENGINE_METHODS
from sandbox.engine import EngineOptions
from sandbox.io import check_outputs, csv_text, json_text, load_side_input, write_atomic
from sandbox.io.scripts import run_named
from sandbox.render.side import gif_bytes
from sandbox.render.plots import side_impact_png

HERE = Path(__file__).parent

SCENARIOS = {
    "appendix_a": ("Appendix A", "appendix_a.toml", {}),
    "appendix_b": ("Appendix A with --set 32=4000: a restraint yielding at 4000 lb (Appendix B)",
                   "appendix_a.toml", {"32": 4000}),
    "moving_struck_car": ("The struck car moving at 40 mph (the report's dotted lines)",
                          "moving_struck_car.toml", {}),
    "oblique": ("Oblique: striking car at 30 deg, 30 in behind the CG", "oblique_30deg.toml", {}),
    "compartment_contact": ("Appendix A in the Pymunk engine with physical compartment walls "
                            "(restitution 0.2, friction 0.3)", "compartment_contact.toml", {}),
}
"""name: (title, deck file in scenarios/, changes by line or name).  A deck with an
[engine] table runs in the Pymunk engine."""
FAMILY = (300, 600, 1200, 2400, 4800)


def run_scenario(name: str, out: Path) -> None:
    title, deck_file, changes = SCENARIOS[name]
    deck, engine = load_side_input(HERE / deck_file)
    deck = deck.with_changes(changes)
    paths = {kind: out / f"{name}.{kind}" for kind in ("txt", "csv", "json", "png", "gif")}
    check_outputs([(kind, path, "text" if kind == "txt" else kind) for kind, path in paths.items()])
    if engine is None:
        result = simulate(deck, record="steps")
    else:
        options = {k: v for k, v in engine.items() if k != "scheme"}
        method = ENGINE_METHODS[engine.get("scheme", "report")]
        result = simulate(deck, method=method, options=EngineOptions(**options), record="steps")
    write_atomic(paths["txt"], report_text(result))
    write_atomic(paths["csv"], csv_text(result))
    write_atomic(paths["json"], json_text(result))
    write_atomic(paths["png"], side_impact_png([("", result, 0)], title=f"{title}\n({result.method})"))
    write_atomic(paths["gif"], gif_bytes(result))
    print(f"{name}: {title}; events {result.events()}")


def run_family(out: Path) -> None:
    """Case I of Table III-3: the Appendix A deck with the restraint stiffness varied."""
    batch = DeckBatch.from_columns(APPENDIX_A, {"restraint_stiffness": FAMILY})
    result = simulate(batch, record="steps")
    path = out / "restraint_family.png"
    check_outputs([("png", path, "png")])
    write_atomic(path, side_impact_png(
        [(f"{k:g} lb/in", result, i) for i, k in enumerate(FAMILY)],
        title="Production car into production car, restraint stiffness varied "
              "(Table III-3 Case I; Figs. III-10, III-11)"))
    peaks = result.summary_columns()["occupant_first_peak_lateral_g"]
    print("restraint_family: first occupant peak [g] " +
          ", ".join(f"{k:g} lb/in {p:.1f}" for k, p in zip(FAMILY, peaks)))


def main(argv=None) -> None:
    def one(name: str, out: Path) -> None:
        if name == "restraint_family":
            run_family(out)
        else:
            run_scenario(name, out)

    run_named(__doc__.splitlines()[0], [*SCENARIOS, "restraint_family"], one, Path("out") / "side_impact",
              argv=argv)


if __name__ == "__main__":
    main()
