"""Input fields: a name, a unit, a valid range; and how numbers are read and shown.

>>> f = Field(9, "lb/in", "SPRING CON., OCC. RESTRAINT", "k5", 0.0, 1e7, name="restraint_stiffness")
>>> f.check("1200")
1200.0
>>> f.range_text()
'(0, 1e+07] lb/in'
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reference.core.errors import DeckError, InputError


@dataclass(frozen=True)
class Field:
    """One validated input: a numbered deck line (1-32 of CTDVF1), or with line None an
    option or a field of a scene."""

    line: int | None
    unit: str
    text: str
    symbol: str
    lo: float
    hi: float
    lo_open: bool = True
    hi_open: bool = False
    name: str = ""

    def range_text(self) -> str:
        """The valid range in interval notation, with the unit: ``(0, 1e+06] lb``."""
        left = "(" if self.lo_open else "["
        right = ")" if self.hi_open else "]"
        return f"{left}{num(self.lo)}, {num(self.hi)}{right} {self.unit}".rstrip()

    def contains(self, values: np.ndarray) -> np.ndarray:
        """Which of `values` lie in the valid range (NaN never does)."""
        above = values > self.lo if self.lo_open else values >= self.lo
        below = values < self.hi if self.hi_open else values <= self.hi
        return above & below

    def label(self) -> str:
        """``name (line 9)`` for a deck field, ``name`` for an option."""
        return self.name if self.line is None else f"{self.name} (line {self.line})"

    def check(self, value: object) -> float:
        """`value` as a float in the valid range; InputError (one line) otherwise."""
        number = to_number(value, self)
        if not self.contains(np.array(number)):
            what = "is out of range" if math.isfinite(number) else "is not a finite number"
            value_text = f"{num(number)} {self.unit}".rstrip()
            raise InputError(f"{self.label()} = {value_text} {what}; valid range {self.range_text()}")
        return number


def num(value: float) -> str:
    """A number as a person writes it: 0.2, 4000, 1e+06, inf, nan.

    >>> num(0.2), num(4000.0), num(1e6)
    ('0.2', '4000', '1e+06')
    """
    return f"{value:.6g}"


def shown(value: object, width: int = 24) -> str:
    """A value as a message shows it: its repr, shortened to `width` characters.

    >>> shown("1" * 30)
    "'1111111111111111111...' (32 characters)"
    """
    text = repr(value)
    return text if len(text) <= width else f"{text[:width - 4]}...{text[-1]} ({len(text)} characters)"


MAX_TEXT = 200
"""The longest title or other free text an input may give [characters]: it heads the
printouts, plots and animations."""


def text_value(value: object, key: str, source: str = "") -> str:
    """A free-text input (a title, the units' note) checked: a string of at most
    `MAX_TEXT` characters on one line; else a `DeckError` naming the input's `source` and
    `key`."""
    where = f"{source}: {key}" if source else key
    if not isinstance(value, str):
        raise DeckError(f"{where} = {shown(value)} is not a string")
    if len(value) > MAX_TEXT or "\n" in value or "\r" in value:
        start = repr(value[:20]) + ("..." if len(value) > 20 else "")
        raise DeckError(f"{where} = {start} is {len(value)} characters, {len(value.splitlines())} line(s); "
                        f"valid: one line of at most {MAX_TEXT} characters")
    return value


def spelled_nonfinite(text: str) -> bool:
    """Whether `text` spells inf, infinity or nan (signed, any case): a number that is non-finite
    as written, not one too large for a float (1e999)."""
    return text.strip().lstrip("+-").lower() in ("inf", "infinity", "nan")


def to_number(value: object, field: Field) -> float:
    """`value` as a float for `field`: a number, or a numeric string (from --set); bools are
    refused, and so is a number too large for a float (a 5000-digit string or integer),
    rather than read as infinity."""
    if not isinstance(value, bool) and isinstance(value, (int, float, str)):
        try:
            number = float(value)
        except ValueError:
            number = None
        except OverflowError:
            number = math.inf
        if number is not None:
            if math.isfinite(number) or (isinstance(value, str) and spelled_nonfinite(value)) \
                    or isinstance(value, float):
                return number
            raise InputError(f"{field.label()} = {shown(value)} is too large for a number; valid range "
                             f"{field.range_text()}")
    raise InputError(f"{field.label()} = {shown(value)} is not a number; valid range {field.range_text()}")
