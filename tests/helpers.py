"""Helpers for the tests: reading the report's transcribed tables in tests/data."""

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
