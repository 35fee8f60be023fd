"""The report's number formats: how the 1969 BASIC programs printed numbers.

>>> basic_fixed(0.078, 3), basic_fixed(-0.001, 2), basic_fixed(17.456, 2)
('.078', '-.00', '17.46')
>>> basic_number(4000.0), basic_number(0.2), basic_number(0.0)
('4000.', '.2', '.0')

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

from __future__ import annotations


def _no_leading_zero(text: str) -> str:
    """BASIC drops the zero before the point: 0.078 -> .078, -0.00 -> -.00"""
    if text.startswith("0."):
        return text[1:]
    if text.startswith("-0."):
        return "-" + text[2:]
    return text


def basic_fixed(x: float, decimals: int) -> str:
    """A number rounded as the report's tables print it (.078, -.00, 17.46)."""
    return _no_leading_zero(f"{x:.{decimals}f}")


def basic_number(x: float) -> str:
    """A deck value as CTDVIR prints it: 4000., .2, -22., .0"""
    if x == 0:
        return ".0"
    if float(x).is_integer():
        return f"{int(x)}."
    return _no_leading_zero(f"{x:.6g}")


def number(value: float, spec: str = ".2f") -> str:
    """`value` formatted by `spec`, a value that rounds to zero written without a sign
    ("0.00", never "-0.00"): the printouts' and the drawings' numbers.

    >>> number(-0.001), number(-0.006), number(-1e-17, ">8.2f")
    ('0.00', '-0.01', '    0.00')
    """
    text = format(value, spec)
    return format(0.0, spec) if text.lstrip().startswith("-") and float(text) == 0.0 else text
