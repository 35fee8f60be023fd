"""Shared helpers: reading the report's transcribed tables in tests/data."""

import csv
from pathlib import Path

import pytest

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


@pytest.fixture(scope="session")
def appendix_a_tables():
    """The three Appendix A tables with the OCR readings of appendix_a_ocr.tsv applied.

    Returns {table: list of row dicts}, and each damaged cell's printed value
    under the key ``(table, time, column)`` of the second element.
    """
    tables = {t: read_tsv(f"appendix_a_{t}.tsv") for t in ("occupant", "struck", "striking")}
    damaged = {}
    for fix in read_tsv("appendix_a_ocr.tsv"):
        rows = [r for r in tables[fix["table"]] if r["time_s"] == fix["time_s"]]
        assert len(rows) == 1, fix
        column = "event_as_printed" if fix["column"] == "event" else fix["column"]
        assert rows[0][column] == fix["printed"], fix
        rows[0][column] = fix["reading"]
        damaged[(fix["table"], fix["time_s"], fix["column"])] = fix["printed"]
    return tables, damaged
