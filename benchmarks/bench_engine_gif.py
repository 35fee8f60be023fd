"""The Pymunk engine against the reference, and GIF frames written per second.

Measured in one run, best of --repeat: the Appendix A run (200 steps) by the
scalar reference, by the engine's report and pymunk schemes, and by the
engine with physical walls; then Appendix A's animation at 640x480 (drawing
and encoding), and the whole default command line with --gif.  Usage:

    python benchmarks/bench_engine_gif.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

from reference.side_impact import APPENDIX_A, simulate
from sandbox.engine import EngineOptions
from sandbox.render.side import frames, gif_bytes
from sandbox.render.settings import GifSettings


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    ref = best(lambda: simulate(APPENDIX_A), args.repeat)
    print(f"{'Appendix A run':34} {'seconds':>9} {'vs reference':>13}")
    print(f"{'reference (numpy, batch of 1)':34} {ref:9.4f} {1.0:13.2f}")
    for label, method, options in (("engine, report scheme", "pymunk-report", None),
                                   ("engine, pymunk scheme", "pymunk", None),
                                   ("engine, report, walls contact", "pymunk-report", EngineOptions(walls="contact"))):
        s = best(lambda: simulate(APPENDIX_A, method=method, options=options), args.repeat)
        print(f"{label:34} {s:9.4f} {s / ref:13.2f}")
    result = simulate(APPENDIX_A, record="steps")
    settings = GifSettings()
    n = len(frames(result, 0, settings))
    draw = best(lambda: frames(result, 0, settings), args.repeat)
    whole = best(lambda: gif_bytes(result, 0, settings), args.repeat)
    print(f"\nGIF {settings.width}x{settings.height}, {n} frames:")
    print(f"  drawing only      {n / draw:8.0f} frames/s")
    print(f"  with encoding     {n / whole:8.0f} frames/s")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "sandbox", "side", "--quiet", "--gif", os.path.join(tmp, "a.gif")]
        s = best(lambda: subprocess.run(cmd, check=True), max(1, args.repeat // 2))
    print(f"\n'crash-sandbox side --gif' (whole process): {s:.2f} s")


if __name__ == "__main__":
    main()
