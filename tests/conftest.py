"""Fixtures shared by the tests."""

import os

import pytest

from tests.helpers import read_tsv

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")


@pytest.fixture(scope="session")
def appendix_a_tables():
    """The three Appendix A tables with the OCR readings of appendix_a_ocr.tsv applied.

    Returns ({table: list of row dicts}, {(table, time, column): printed value}).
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
