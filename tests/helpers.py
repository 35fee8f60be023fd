"""Helpers for the tests: reading the report's transcribed tables in tests/data, and inputs
more than one test file writes."""

import csv
from pathlib import Path

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).parent.parent


def read_tsv(name: str) -> list[dict[str, str]]:
    """Rows of a tests/data TSV file (comment lines start with #)."""
    with open(DATA / name, newline="", encoding="utf-8") as fh:
        lines = [line for line in fh if not line.startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def decimals(cell: str) -> int:
    """Decimals printed in a cell such as '-.00' or '17.2'."""
    return len(cell.split(".")[1]) if "." in cell else 0


# A two-member fixed-fixed beam loaded at its middle node: the smallest valid frame.
MINIMAL_FRAME = """units = "kip-in"
[[node]]
id = 1
x = 0.0
y = 0.0
[[node]]
id = 2
x = 100.0
y = 0.0
[[node]]
id = 3
x = 200.0
y = 0.0
[[member]]
id = 1
i = 1
j = 2
E = 29000.0
A = 10.0
I = 100.0
Mp = 1000.0
[[member]]
id = 2
i = 2
j = 3
E = 29000.0
A = 10.0
I = 100.0
Mp = 1000.0
[[support]]
node = 1
fix = ["x", "y", "rz"]
[[support]]
node = 3
fix = ["x", "y", "rz"]
[[load]]
node = 2
fx = 0.0
fy = -1.0
mz = 0.0
[control]
node = 2
dof = "y"
"""


def locked_wheels_toml(mu: float, speed: float, dt: float, heading: float = 0.0) -> str:
    """A 3700 lb car braking on four locked wheels (friction `mu`) from `speed` [mph] on
    `heading` [deg], alone: a scene whose closed form is v^2/(2 mu g) to rest."""
    return f"""
[run]
dt = {dt}
stop = 10
[[vehicle]]
name = "car"
weight = 3700
length = 190
width = 78
position = [0.0, 0.0]
heading = {heading}
speed = {speed}
tires = {{ law = "friction_circle", cornering_stiffness = 250, mu = {mu}, braking = 1.0 }}
"""
