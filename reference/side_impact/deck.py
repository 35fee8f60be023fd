"""The side-impact deck: the 32 inputs of program CTDV as validated data.

A deck is the content of the report's data file CTDVF1: one value per line,
in the READ order of CTDVIN (lines 140-720), optionally followed by the four
identification numbers (clock time, day, month, year) and, for a file written
by CTDV04/CTDVCH, the revision time.  Every field carries its line number
1-32, its unit, the report's description (CTDVAR 210-750), the equation
symbol of Table III-1 and a valid range.  Units are the report's: s, in, lb,
deg, mph, lb/in, lb/deg, lb-s^2-in.

`Deck` is one scenario (floats); `DeckBatch` is N scenarios (a (32, N)
array).  Both validate once, when they are made, through `validate`, so an
invalid deck cannot exist.  A fault raises `DeckError`, whose one-line
message names the parameter, its line, its value, its unit and the valid
range.

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from reference.core import DeckError, num, parse_toml, shown, spelled_nonfinite, to_number
from reference.side_impact.fields import (
    APPENDIX_A_VALUES,
    FIELDS,
    INDEX,
    N_FIELDS,
    NAMES,
)
from reference.side_impact.rules import validate


def _default(name: str):
    """A Deck field: its Appendix A value, and its `Field` spec as metadata."""
    return dataclasses.field(default=APPENDIX_A_VALUES[name], metadata={"spec": FIELDS[INDEX[name]]})


@dataclass(frozen=True)
class Deck:
    """One side-impact scenario: the 32 CTDVF1 values by name, in report units.

    Defaults are the Appendix A deck; each field's line, unit, report
    description and valid range are in `FIELDS`.  Making a Deck validates it.
    """

    stop_time: float = _default("stop_time")
    calc_period: float = _default("calc_period")
    print_period: float = _default("print_period")
    striking_yaw: float = _default("striking_yaw")
    struck_cg_to_front_axle: float = _default("struck_cg_to_front_axle")
    struck_cg_to_rear_axle: float = _default("struck_cg_to_rear_axle")
    struck_half_width: float = _default("struck_half_width")
    striking_cg_to_front: float = _default("striking_cg_to_front")
    restraint_stiffness: float = _default("restraint_stiffness")
    struck_weight: float = _default("struck_weight")
    struck_yaw_inertia: float = _default("struck_yaw_inertia")
    striking_weight: float = _default("striking_weight")
    striking_yaw_inertia: float = _default("striking_yaw_inertia")
    occupant_weight: float = _default("occupant_weight")
    struck_speed: float = _default("struck_speed")
    striking_speed: float = _default("striking_speed")
    occupant_x: float = _default("occupant_x")
    occupant_y: float = _default("occupant_y")
    strike_point_x: float = _default("strike_point_x")
    struck_crush_stiffness: float = _default("struck_crush_stiffness")
    struck_crush_limit: float = _default("struck_crush_limit")
    striking_crush_stiffness: float = _default("striking_crush_stiffness")
    striking_crush_limit: float = _default("striking_crush_limit")
    side_stiffness: float = _default("side_stiffness")
    side_force_limit: float = _default("side_force_limit")
    tire_stiffness: float = _default("tire_stiffness")
    tire_force_limit: float = _default("tire_force_limit")
    compartment_rear: float = _default("compartment_rear")
    compartment_front: float = _default("compartment_front")
    compartment_left: float = _default("compartment_left")
    compartment_right: float = _default("compartment_right")
    restraint_force_limit: float = _default("restraint_force_limit")
    identification: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for name in NAMES:
            object.__setattr__(self, name, coerce_value(name, getattr(self, name)))
        ident = self.identification
        if not isinstance(ident, (list, tuple)) or len(ident) not in ID_LENGTHS:
            raise DeckError(
                f"identification = {ident!r}: valid is a list of 0, 4 (time, day, month, year) "
                "or 5 (and revision time) numbers"
            )
        object.__setattr__(self, "identification", tuple(coerce_ident(x) for x in ident))
        validate(self.as_array())

    def as_array(self) -> np.ndarray:
        """The 32 values as a (32, 1) float64 array in line order."""
        return np.array([[getattr(self, name)] for name in NAMES], dtype=np.float64)

    def as_dict(self) -> dict[str, float]:
        """The 32 values by name, in line order."""
        return {name: getattr(self, name) for name in NAMES}

    def with_changes(self, changes: Mapping[str | int, object]) -> Deck:
        """A copy with values changed by line number or by name, as CTDV04 allowed."""
        return Deck.from_mapping(changes, base=self)

    @classmethod
    def from_array(cls, values: Sequence[float], identification: Sequence[float] = ()) -> Deck:
        """A deck from its 32 values in line order."""
        values = [float(v) for v in values]
        if len(values) != N_FIELDS:
            raise DeckError(f"a deck has {N_FIELDS} values, got {len(values)}")
        return cls(**dict(zip(NAMES, values)), identification=tuple(identification))

    @classmethod
    def from_mapping(cls, data: Mapping[str | int, object], base: Deck | None = None) -> Deck:
        """A deck from names or line numbers to values, over `base` (default Appendix A).

        The key ``identification`` may hold the 4 or 5 identification numbers;
        any other unknown key is an error.
        """
        base = APPENDIX_A if base is None else base
        changes = {str(k): v for k, v in data.items()}
        ident = changes.pop("identification", base.identification)
        values = base.as_dict()
        for key, value in changes.items():
            name = resolve_key(key)
            values[name] = coerce_value(name, value)
        return cls(**values, identification=ident)

    @classmethod
    def from_toml(cls, text: str, source: str = "deck") -> Deck:
        """A deck from TOML text of ``name = value`` pairs; fields not given keep Appendix A's."""
        return cls.from_toml_data(parse_toml(text, source), source)

    @classmethod
    def from_toml_data(cls, data: Mapping[str, object], source: str = "deck") -> Deck:
        """A deck from parsed TOML: flat ``name = value`` pairs, no tables; every value a TOML
        number (a string such as "600" is refused: the deck's types are numbers)."""
        for key, value in data.items():
            if isinstance(value, dict):
                raise DeckError(f"{source}: unexpected table [{key}]; a deck is flat name = value pairs")
            if key == "identification":
                continue
            name = resolve_key(key)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                field = FIELDS[INDEX[name]]
                raise DeckError(f"{source}: {field.label()} = {shown(value)} is not a TOML number; "
                                f"valid range {field.range_text()}")
        return cls.from_mapping(data)

    @classmethod
    def from_ctdvf1(cls, text: str, source: str = "deck") -> Deck:
        """A deck from the report's data file layout (CTDVF1, read by CTDVIN 140-780).

        One number per line in READ order: the 32 values, then optionally the
        four identification numbers (time, day, month, year) and CTDVCH's
        revision time.  Trailing blank lines are ignored; every other line
        holds exactly one number.
        """
        lines = text.splitlines()
        while lines and not lines[-1].strip():
            lines.pop()
        numbers = []
        for lineno, raw in enumerate(lines, start=1):
            item = raw.strip()
            what = FIELDS[lineno - 1].name if lineno <= N_FIELDS else "identification"
            try:
                if len(item.split()) != 1:
                    raise ValueError
                numbers.append(float(item))
            except ValueError:
                raise DeckError(
                    f"{source} line {lineno} ({what}) = {shown(item)} is not one number; "
                    "a CTDVF1 file holds one number per line"
                ) from None
            if not math.isfinite(numbers[-1]) and not spelled_nonfinite(item):
                raise DeckError(f"{source} line {lineno} ({what}) = {shown(item)} is too large for a number")
        if len(numbers) - N_FIELDS not in ID_LENGTHS:
            raise DeckError(
                f"{source}: {len(numbers)} values; a CTDVF1 file holds {N_FIELDS} values, "
                "then optionally 4 identification numbers (or 5 with a revision time)"
            )
        return cls.from_array(numbers[:N_FIELDS], identification=numbers[N_FIELDS:])

    def to_toml(self) -> str:
        """The deck as TOML, one commented line per field."""
        out = []
        if self.identification:
            out.append("identification = [" + ", ".join(num(x) for x in self.identification) + "]")
        for f in FIELDS:
            value = repr(getattr(self, f.name))
            out.append(f"{f.name:<25} = {value:<10} # line {f.line:2d} [{f.unit}] {f.text}")
        return "\n".join(out) + "\n"

    def to_ctdvf1(self) -> str:
        """The deck in the CTDVF1 layout: one value per line, then the identification."""
        return "\n".join(num(v) for v in (*self.as_array()[:, 0], *self.identification)) + "\n"


ID_LENGTHS = (0, 4, 5)
"""Identification numbers after the 32 values: none, the four of CTDVAR 880
(time, day, month, year), or those and CTDVCH's revision time (CTDVCH 230)."""

assert tuple(f.name for f in dataclasses.fields(Deck) if "spec" in f.metadata) == NAMES


def resolve_key(key: str | int) -> str:
    """The field name for a key given as a line number 1-32 or a name (CTDV04)."""
    text = str(key).strip()
    if text.lstrip("+-").isdigit():
        line = int(text)
        if not 1 <= line <= N_FIELDS:
            raise DeckError(f"deck line {line} does not exist; valid lines are 1-{N_FIELDS}")
        return NAMES[line - 1]
    if text in INDEX:
        return text
    close = difflib.get_close_matches(text, NAMES, n=1)
    hint = f" (did you mean {close[0]}?)" if close else ""
    raise DeckError(
        f"unknown deck key {text!r}{hint}; valid keys are the line numbers 1-{N_FIELDS} "
        "and the names that crash-sandbox side --help lists"
    )


def coerce_value(name: str, value: object) -> float:
    """`value` as a float for deck field `name` (see `to_number`); not range-checked."""
    return to_number(value, FIELDS[INDEX[name]])


def coerce_ident(value: object) -> float:
    """One identification number."""
    try:
        number = float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None
    except OverflowError:
        number = None
    if number is None or not math.isfinite(number):
        raise DeckError(f"identification number {shown(value)} is not a finite number")
    return number


def column_values(base: Deck, columns: Mapping[str | int, object]) -> np.ndarray:
    """The (32, N) values of `base` repeated, with the fields in `columns` (names or line
    numbers) set from one-dimensional arrays that broadcast to a common length N; not
    validated (`DeckBatch` validates, `invalid_runs` reports)."""
    arrays = {resolve_key(k): np.atleast_1d(np.asarray(v, dtype=np.float64)) for k, v in columns.items()}
    shape = np.broadcast_shapes((1,), *(a.shape for a in arrays.values()))
    if len(shape) != 1:
        raise DeckError("deck batch columns must be one-dimensional")
    values = np.repeat(base.as_array(), shape[0], axis=1)
    for name, arr in arrays.items():
        values[INDEX[name]] = np.broadcast_to(arr, shape)
    return values


class DeckBatch:
    """N side-impact scenarios as a validated, read-only (32, N) float64 array.

    Made for sweeps: validation is vectorised (the error names the first
    invalid scenario), and ``batch[i]`` is scenario i as a `Deck`.  The
    identification numbers are the batch's (those of the first or base deck).
    """

    def __init__(self, values: np.ndarray, identification: Sequence[float] = ()):
        if len(identification) not in ID_LENGTHS:
            raise DeckError(f"identification has {len(identification)} numbers; valid: 0, 4 or 5")
        self.identification = tuple(coerce_ident(x) for x in identification)
        values = np.array(values, dtype=np.float64, order="C")  # rows: one field, contiguous
        if values.ndim != 2 or values.shape[0] != N_FIELDS or values.shape[1] < 1:
            raise DeckError(f"a deck batch is a ({N_FIELDS}, N) array with N >= 1, not {values.shape}")
        validate(values)
        values.setflags(write=False)
        self._values = values

    @classmethod
    def from_decks(cls, decks: Sequence[Deck]) -> DeckBatch:
        """A batch of the given decks, in order."""
        if not decks:
            raise DeckError("a deck batch needs at least one deck")
        return cls(np.concatenate([d.as_array() for d in decks], axis=1), decks[0].identification)

    @classmethod
    def from_columns(cls, base: Deck, columns: Mapping[str | int, object]) -> DeckBatch:
        """`base` repeated, with the fields in `columns` (names or line numbers) set from
        one-dimensional arrays that broadcast to a common length N."""
        return cls(column_values(base, columns), base.identification)

    def as_array(self) -> np.ndarray:
        """The (32, N) values (read-only)."""
        return self._values

    def __len__(self) -> int:
        return self._values.shape[1]

    def __getitem__(self, i: int) -> Deck:
        return Deck.from_array(self._values[:, i], self.identification)

    def column(self, key: str | int) -> np.ndarray:
        """One field across the batch, by name or line number."""
        return self._values[INDEX[resolve_key(key)]]


def as_batch(decks: Deck | DeckBatch | Sequence[Deck]) -> DeckBatch:
    """Any deck form a runner accepts, as a batch."""
    if isinstance(decks, DeckBatch):
        return decks
    if isinstance(decks, Deck):
        return DeckBatch(decks.as_array(), decks.identification)
    return DeckBatch.from_decks(list(decks))


def field_table() -> str:
    """The 32 fields as text: line, name, unit, valid range and Appendix A value."""
    rows = [f"{'line':>4}  {'name':<25} {'unit':<10} {'valid range':<24} Appendix A"]
    for f in FIELDS:
        rows.append(f"{f.line:>4}  {f.name:<25} {f.unit:<10} {f.range_text():<24} "
                    f"{num(getattr(APPENDIX_A, f.name))}")
    return "\n".join(rows)


APPENDIX_A = Deck(identification=(1300.0, 4.0, 8.0, 69.0))
"""The Appendix A deck ("First output sample", input data 1300 4 8 69).

Source: the input table of Appendix A, read in CTDVIN's READ order (the
table's Notes column is one line out of step).  Line 32 prints as 1000000.
there and as 10000000. in the CTDV04 dialogue of Appendix B; either value
keeps the restraint elastic throughout the run.
"""
