"""The bumper of Part I, head-on and 15 deg oblique, against Table I-1; then crashed.

    python scenarios/frames/bumper_study.py [--out DIR] [--speed MPH]

1. Analyses scenarios/frames/bumper.toml (an ASSUMED idealisation: the Mod. 2
   bumper's geometry, Fig. I-2, is lost) head-on and with the load turned 15
   degrees, and prints Table I-1's quantities beside the report's: stiffness,
   first hinge, collapse, rise time for a 3600 lb vehicle -- the quarter
   period (pi/2) sqrt(m/k) of the car on the initial stiffness, which gives
   the report's own .010 and .009 s from its stiffnesses -- and the ratios that
   can be compared across different structures (collapse / first hinge,
   oblique / head-on).
2. Writes each case's JSON, curve (CSV), picture (PNG, Figs. I-3 to I-5),
   animation (GIF) and crush characteristic (TOML, lb and in).
3. Crashes a 3600 lb car into a rigid barrier on the head-on characteristic
   with the spring program (RMN12): the bumper becomes parallel elasto-plastic
   springs from the wall to the car.  Prints the peak force, the crush, the
   time to peak and the rebound speed.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from reference import units
from reference.frames import analyse
from reference.frames.crush import CrushCurve
from reference.springs import Mass, SpringDeck, simulate
from reference.springs.printout import report_text
from sandbox.io import check_outputs, csv_text, json_text, load_frame, write_atomic
from sandbox.render.frames import frame_gif, frame_png

HERE = Path(__file__).parent
VEHICLE_LB = 3600.0
REPORT = {"head-on": (2730.0, 60.1, 72.2, 0.010), "oblique": (3440.0, 60.1, 77.5, 0.009)}
"""Table I-1: stiffness [kip/ft], first hinge [kip], collapse [kip], rise time [s]."""


def rise_time(stiffness_lb_in: float, weight_lb: float = VEHICLE_LB) -> float:
    """A quarter period of the car's mass on the bumper's initial stiffness [s]."""
    return math.pi / 2 * math.sqrt(units.mass_from_weight(weight_lb) / stiffness_lb_in)


def table(out: Path) -> dict[str, CrushCurve]:
    frame = load_frame(HERE / "bumper.toml")
    lb, inch = units.force_length_scales(frame.units)
    curves = {}
    print(f"{'':22}{'head-on':>20}{'oblique (15 deg)':>24}")
    print(f"{'':22}{'ours':>10}{'report':>10}{'ours':>12}{'report':>12}")
    rows = {}
    for case, angle in (("head-on", 0.0), ("oblique", 15.0)):
        result = analyse(frame.rotated(angle))
        k = result.initial_stiffness * lb / inch  # lb/in
        rows[case] = (k * 12 / 1000, result.first_hinge_load_factor * result.load_scale * lb / 1000,
                      result.collapse_load_factor * result.load_scale * lb / 1000, rise_time(k))
        paths = {kind: out / f"bumper_{case}.{kind}" for kind in ("json", "csv", "png", "gif")}
        paths["crush"] = out / f"bumper_{case}.crush.toml"
        check_outputs([(kind, path, kind) for kind, path in paths.items()])
        write_atomic(paths["json"], json_text(result))
        write_atomic(paths["csv"], csv_text(result))
        write_atomic(paths["png"], frame_png(result, title=f"{frame.title}: {case}"))
        write_atomic(paths["gif"], frame_gif(result))
        curves[case] = CrushCurve.from_result(result)
        write_atomic(paths["crush"], curves[case].to_toml())
    names = ("stiffness (kip/ft)", "first hinge (kip)", "collapse (kip)", "rise time (s)")
    for n, name in enumerate(names):
        ours_h, ours_o = rows["head-on"][n], rows["oblique"][n]
        print(f"{name:22}{ours_h:>10.4g}{REPORT['head-on'][n]:>10.4g}{ours_o:>12.4g}{REPORT['oblique'][n]:>12.4g}")
    for label, f in (("collapse / first hinge", lambda r: r[2] / r[1]),):
        print(f"{label:22}{f(rows['head-on']):>10.3f}{f(REPORT['head-on']):>10.3f}"
              f"{f(rows['oblique']):>12.3f}{f(REPORT['oblique']):>12.3f}")
    print(f"{'oblique / head-on collapse':34}{rows['oblique'][2] / rows['head-on'][2]:>8.3f}"
          f"{REPORT['oblique'][2] / REPORT['head-on'][2]:>10.3f}")
    return curves


def crash(curve: CrushCurve, out: Path, speed_mph: float) -> None:
    mass = units.mass_from_weight(VEHICLE_LB)
    k, _ = curve.bilinear()
    period = 2 * math.pi * math.sqrt(mass / k)
    deck = SpringDeck(dt=period / 200, t_stop=0.05, print_every=20, units="lb-s^2/in, lb, in, s",
                      title=f"{VEHICLE_LB:g} lb car into a rigid barrier at {speed_mph:g} mph on the bumper",
                      masses=(Mass(1, mass, 0.0, -units.in_s_from_mph(speed_mph)),),
                      springs=curve.springs(0, 1))
    result = simulate(deck, record="steps")
    paths = {"txt": out / "bumper_crash.txt", "json": out / "bumper_crash.json"}
    check_outputs([("txt", paths["txt"], "text"), ("json", paths["json"], "json")])
    write_atomic(paths["txt"], report_text(result.every(deck.print_every)))
    write_atomic(paths["json"], json_text(result))
    total = -result.force[0].sum(axis=1)  # compression, lb
    peak = total.argmax()
    print(f"\ncrash at {speed_mph:g} mph: peak force {total[peak] / 1000:.1f} kip at {result.t[peak]:.4f} s, "
          f"crush {-result.x[0, :, 0].min():.3f} in, rebound {units.mph_from_in_s(result.v[0, -1, 0]):.2f} mph "
          f"(quarter period on the initial stiffness: {rise_time(k):.4f} s)")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out") / "frames")
    ap.add_argument("--speed", type=float, default=5.0, help="impact speed [mph] (5)")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    curves = table(args.out)
    crash(curves["head-on"], args.out, args.speed)


if __name__ == "__main__":
    main()
