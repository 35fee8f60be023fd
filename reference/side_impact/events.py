"""The event logic of subroutines CTFORC, CT0CC and CTDVOU (Sec. 4.2).

Event codes, as CTDVIN 790-830 stores their labels in BB(1..5) and CTDVOU
prints BB(O6):

====  =====  =====================================================
code  label  meaning
====  =====  =====================================================
0            a step between print lines (recorded on request only)
1     OC     the occupant has struck a compartment wall
2     D      disengagement between vehicles commences
3     S      separation between vehicles is complete
4            a regular print line (no event)
5     R      reengagement between vehicles has begun
====  =====  =====================================================

The vehicle condition switch O5 rests in one of three states between steps
(1 engaged, 3 disengaged, 5 separated); within a step CTFORC moves it and
CTDVOU prints the event and settles it.  `vehicle_transition` is that pair
of subroutines as a table.  The occupant switch O4 flags OC once: the first
time the occupant is beyond a wall (CT0CC 310-360).

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

from __future__ import annotations

import numpy as np

STEP, OC, D, S, REGULAR, R = 0, 1, 2, 3, 4, 5
LABELS = {STEP: "", OC: "OC", D: "D", S: "S", REGULAR: "", R: "R"}
BODIES = {"OC": (3,), "D": (1, 2), "S": (1, 2), "R": (1, 2)}
"""The bodies each event's label concerns: 1 the struck vehicle, 2 the striking vehicle,
3 the occupant (the histories' suffixes)."""

ENGAGED, DISENGAGED, SEPARATED = 0, 1, 2
"""States of O5 between steps (listing values 1, 3, 5)."""

SEPARATION_MIN_TIME = 0.05
"""S is not flagged before t = 0.05 s [s] (CTFORC 240)."""

LOADING, HOLDING, UNLOADING, APART, APART_EARLY = range(5)
"""What CTFORC saw this step: penetration growing (line 280), equal to its
maximum (300), below it (310), none (250), none before 0.05 s (240)."""

_NEXT = np.array([
    # LOADING     HOLDING     UNLOADING   APART       APART_EARLY
    [ENGAGED,    ENGAGED,    DISENGAGED, SEPARATED,  ENGAGED],  # engaged
    [ENGAGED,    DISENGAGED, DISENGAGED, SEPARATED,  DISENGAGED],  # disengaged
    [ENGAGED,    SEPARATED,  SEPARATED,  SEPARATED,  SEPARATED],  # separated
], dtype=np.int8)
_EVENT = np.array([
    [0, 0, D, S, 0],  # engaged: CTFORC 320 (O5=2), 250 (O5=4)
    [R, 0, 0, S, 0],  # disengaged: CTFORC 360 (O5=6), 250
    [R, 0, 0, 0, 0],  # separated: CTFORC 360; 230 keeps O5 > 3
], dtype=np.int8)


def contact_condition(pen, pen_max_before):
    """What CTFORC 210-310 saw: LOADING, HOLDING, UNLOADING or APART (int8, (N,)).

    Parameters
    ----------
    pen : ndarray
        Total penetration this step [in].
    pen_max_before : ndarray
        Largest penetration before this step [in] (D5 on entry).
    """
    cond = (pen <= pen_max_before).astype(np.int8)  # LOADING 0, HOLDING 1 ...
    cond += pen < pen_max_before  # ... UNLOADING 2
    np.copyto(cond, APART, where=pen <= 0)
    return cond


_NEXT_FLAT = _NEXT.ravel()
_EVENT_FLAT = _EVENT.ravel()
_WIDTH = _NEXT.shape[1]


def vehicle_transition(state, condition, t):
    """New O5 state and the vehicle event (0, D, S or R) of a step at time `t` [s]."""
    early = (condition == APART) & (t < SEPARATION_MIN_TIME)
    cell = state * _WIDTH + condition + early.astype(np.int8)  # APART_EARLY = APART + 1
    return np.take(_NEXT_FLAT, cell), np.take(_EVENT_FLAT, cell)
