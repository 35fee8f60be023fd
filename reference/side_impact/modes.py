"""Named law sets: the one place where a mode selects law variants.

``as_run``
    Reproduces the 1969 program (Appendix C listing) and its printed tables,
    quirks included: the crush force is never capped when G1 < G2 (CTDVIN
    600), and a yielded restraint is rigid-plastic with no elastic unloading
    (CT0CC 240-260).
``as_documented``
    Follows the report's text where it differs from the program: the crush
    force never exceeds min(G1, G2) (Sec. 3.3), and the restraint is
    elastic-perfectly-plastic (Sec. 3.6, Fig. III-7).

Both use the program's integration scheme (CTVDYN), kinematics, side force,
tire forces and event logic, which the text and the listing agree on.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from reference.side_impact import laws


@dataclass(frozen=True)
class LawSet:
    """The law variants one mode uses."""

    name: str
    crush_as_run: bool
    """Passed to `laws.crush_parameters`."""
    restraint_force: Callable
    """`laws.restraint_force_as_run` or `laws.restraint_force_elastic_plastic`."""


MODES: dict[str, LawSet] = {
    "as_run": LawSet("as_run", True, laws.restraint_force_as_run),
    "as_documented": LawSet("as_documented", False, laws.restraint_force_elastic_plastic),
}
DEFAULT_MODE = "as_run"


def law_set(mode: str) -> LawSet:
    """The law set of a mode by name; ValueError names the valid ones."""
    try:
        return MODES[mode]
    except KeyError:
        raise ValueError(f"mode = {mode!r} is unknown; valid modes: {', '.join(MODES)}") from None
