"""Throughput of the batch side-impact solver, in scenario-steps per second.

Runs Appendix-A-length scenarios (0.2 s at 1 ms: 200 steps each) with varied
restraint stiffness at batch sizes 1, 1e3 and 1e5, and a loop of single
runs, all in one process, and prints the rates and their ratios.  Usage:

    python benchmarks/bench_side_batch.py [--sizes 1 1000 100000] [--loop 200]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from reference.side_impact import APPENDIX_A, DeckBatch, simulate
from reference.side_impact.runner import single_loop, step_counts


def batch_of(n: int) -> DeckBatch:
    rng = np.random.default_rng(0)
    return DeckBatch.from_columns(APPENDIX_A, {"restraint_stiffness": rng.uniform(300, 4800, n)})


def timed(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 1000, 100000])
    ap.add_argument("--loop", type=int, default=200, help="single runs in the loop baseline")
    ap.add_argument("--record", default="summary", choices=["summary", "print"])
    args = ap.parse_args()
    steps = int(step_counts(APPENDIX_A.as_array())[0][0])
    decks = [batch_of(args.loop)[i] for i in range(args.loop)]
    loop_s = timed(lambda: single_loop(decks, record=args.record), 1)
    loop_rate = args.loop * steps / loop_s
    print(f"record={args.record}; {steps} steps per scenario")
    print(f"{'batch':>8} {'seconds':>9} {'scenario-steps/s':>17} {'vs loop':>8}")
    print(f"{'loop':>8} {loop_s:9.3f} {loop_rate:17.3e} {1.0:8.1f}   ({args.loop} single runs)")
    for n in args.sizes:
        batch = batch_of(n)
        s = timed(lambda: simulate(batch, record=args.record), 3)
        rate = n * steps / s
        print(f"{n:>8} {s:9.3f} {rate:17.3e} {rate / loop_rate:8.1f}")


if __name__ == "__main__":
    main()
