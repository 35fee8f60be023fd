"""Files at the edge: inputs read safely (`load`), outputs checked and written atomically
(`safety`), and the result writers (`writers`)."""

from sandbox.io.load import (
    load_deck,
    load_frame,
    load_scene,
    load_side_input,
    load_spring_deck,
    read_text,
)
from sandbox.io.safety import (
    FORMAT_TAG,
    InputError,
    Output,
    Target,
    check_outputs,
    sniff_kind,
    to_stdout,
    write_atomic,
    write_outputs,
)
from sandbox.io.writers import csv_text, json_text

__all__ = ["FORMAT_TAG", "InputError", "Output", "Target", "check_outputs", "csv_text", "json_text", "load_deck",
           "load_frame", "load_scene", "load_side_input", "load_spring_deck", "read_text", "sniff_kind", "to_stdout",
           "write_atomic", "write_outputs"]
