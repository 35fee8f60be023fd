"""A frame's load-deflection curve as a crush characteristic for the other two programs.

`CrushCurve` is the piecewise-linear force-deflection curve of a limit
analysis (force = load factor times the resultant reference force, against
the control deflection), in lb and in, ending on the collapse plateau.  It
becomes:

- RMN12 springs (`springs`): parallel elasto-perfectly-plastic springs whose
  sum is the curve for monotonic loading -- exact for a softening curve,
  which a frame's always is (every hinge lowers the stiffness): the spring
  for a breakpoint d_k has the rate the slope loses there and yields at d_k;
- a side-impact crush law (`bilinear`): the initial stiffness and the
  collapse force, the two numbers the Sec. 3.3 characteristic takes (deck
  lines 20-23).

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reference import units as unit_conversion
from reference.core import DeckError, num, parse_toml, shown
from reference.frames.analysis import FrameResult
from reference.springs.deck import NetworkSpring


@dataclass(frozen=True)
class CrushCurve:
    """Force [lb] against crush [in], piecewise linear from (0, 0); constant past the last point."""

    deflection: tuple[float, ...]
    force: tuple[float, ...]
    source: str = ""

    def __post_init__(self) -> None:
        where = f"{self.source}: " if self.source else ""
        for name, values in (("deflection", self.deflection), ("force", self.force)):
            for k, value in enumerate(values, start=1):
                if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
                    raise DeckError(f"{where}point {k}: {name} = {shown(value)} is not a number")
                if not math.isfinite(value):
                    raise DeckError(f"{where}point {k}: {name} = {value} is not finite")
        d, f = self.deflection, self.force
        if len(d) < 2 or len(d) != len(f) or d[0] != 0 or f[0] != 0:
            raise DeckError(f"{where}a crush curve needs two or more points, as many deflections as forces "
                            f"({len(d)} and {len(f)} given), starting at (0, 0)")
        for k in range(1, len(d)):
            if d[k] <= d[k - 1]:
                raise DeckError(f"{where}point {k + 1}: deflection = {num(d[k])} in does not increase (point {k}: "
                                f"{num(d[k - 1])} in); valid: deflections increasing from point to point")
            if f[k] < 0:
                raise DeckError(f"{where}point {k + 1}: force = {num(f[k])} lb is negative; valid: >= 0 lb")

    @classmethod
    def from_result(cls, result: FrameResult, plateau: float = 2.0) -> CrushCurve:
        """The analysis curve in lb and in, continued on the collapse plateau to `plateau`
        times the collapse deflection."""
        frame = result.frame
        if result.initial_stiffness is None:
            raise DeckError(f"no crush curve: {result.stiffness_note}")
        if not frame.units:
            raise DeckError("no crush curve: a crush curve is in lb and in, so the frame needs "
                            "units = \"FORCE-LENGTH\" (e.g. \"kip-in\")")
        lb, inch = unit_conversion.force_length_scales(frame.units)
        d = np.abs(result.curve[:, 0]) * inch
        f = result.curve[:, 1] * result.load_scale * lb
        keep = np.r_[True, np.diff(d) > 1e-12 * max(d.max(), 1e-300)]
        d, f = d[keep], f[keep]
        if result.collapse_load_factor is not None:
            d, f = np.r_[d, plateau * d[-1]], np.r_[f, f[-1]]
        return cls(tuple(d.tolist()), tuple(f.tolist()), source=frame.title)

    def slopes(self) -> np.ndarray:
        return np.diff(self.force) / np.diff(self.deflection)

    def at(self, crush) -> np.ndarray:
        """Force [lb] at crush [in] (held past the last point)."""
        return np.interp(crush, self.deflection, self.force)

    def bilinear(self) -> tuple[float, float]:
        """(stiffness [lb/in], limit [lb]) for the side impact's crush law (Sec. 3.3)."""
        return float(self.slopes()[0]), float(max(self.force))

    def springs(self, i: int, j: int, first_id: int = 1) -> tuple[NetworkSpring, ...]:
        """Parallel RMN12 springs from mass i to mass j whose sum is the curve when j moves
        towards i (compression); a last rising slope is an elastic spring (yield 1e30), a
        rising kink a delayed spring."""
        s = np.r_[self.slopes(), 0.0]  # constant past the last point
        out = []
        for k, d in enumerate(self.deflection[1:]):
            change = s[k] - s[k + 1]
            if change > 0:  # softening at d: elasto-plastic spring yielding there
                out.append(NetworkSpring(first_id + len(out), i, j, change, change * d))
            elif change < 0:  # stiffening at d: a spring that engages after a delay d
                out.append(NetworkSpring(first_id + len(out), i, j, -change, 1e30, d))
        return tuple(out)

    def to_toml(self) -> str:
        """The curve as TOML (a [crush] table in lb and in)."""
        return (f'[crush]\nsource = "{self.source}"\nunits = "lb-in"\n'
                f"deflection = {list(self.deflection)!r}\nforce = {list(self.force)!r}\n")

    @classmethod
    def from_toml(cls, text: str, source: str = "crush curve") -> CrushCurve:
        data = parse_toml(text, source).get("crush")
        if (not isinstance(data, dict) or data.get("units") != "lb-in"
                or not all(isinstance(data.get(k), list) for k in ("deflection", "force"))):
            raise DeckError(f"{source}: needs a [crush] table with units = \"lb-in\" and the arrays deflection "
                            "and force")
        curve = cls(tuple(data["deflection"]), tuple(data["force"]), source=source)
        return cls(curve.deflection, curve.force, source=str(data.get("source", "")))

