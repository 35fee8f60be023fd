"""Limit analysis of large frames to collapse: total time and hinges per second.

Multi-bay, multi-storey frames with fixed bases, a horizontal load at every
floor and a vertical load at every beam's mid-span (two members a beam),
from the 10-storey 3-bay frame of the issue (100 members) up; best of three.
Usage:  python benchmarks/bench_frames.py
"""

from __future__ import annotations

import time

from reference.frames import analyse
from reference.frames.builders import Section, multi_bay

SECTION = Section(29000.0, 20.0, 800.0, 4000.0)
COLUMNS = Section(29000.0, 30.0, 1500.0, 6000.0)


def main() -> None:
    print(f"{'frame':>18} {'members':>8} {'dofs':>6} {'hinges':>7} {'events':>7} {'seconds':>8} {'hinges/s':>9}")
    for bays, storeys in ((3, 10), (4, 15), (5, 20)):
        frame = multi_bay(bays, storeys, 240.0, 144.0, SECTION, columns=COLUMNS, horizontal=1.0, vertical=3.0)
        best = float("inf")
        for _ in range(3):
            t0 = time.perf_counter()
            result = analyse(frame)
            best = min(best, time.perf_counter() - t0)
        print(f"{f'{bays} bays x {storeys} storeys':>18} {len(frame.members):>8} {3 * len(frame.nodes):>6} "
              f"{len(result.hinges):>7} {len(result.events):>7} {best:>8.3f} {len(result.hinges) / best:>9.0f}")


if __name__ == "__main__":
    main()
