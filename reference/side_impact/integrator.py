"""The integration scheme of subroutine CTVDYN (errata page of the report).

For every coordinate with a positive mass (CTVDYN 160-260)::

    a_new = F / M                       # 190
    dv    = (a_new + a_old) * dt / 2    # 150, 200
    S    += (V + dv / 2) * dt           # 210
    V    += dv                          # 220
    A     = a_new                       # 240

F is the force computed at the end of the previous step, so the
acceleration held (and printed) at time t is F(t - dt) / M.  On an undamped
spring the scheme amplifies by 1 + (w dt)^2 / 2 per step (first order, not
energy conserving); that is what the 1969 program did, and what `as_run`
reproduces.
"""

from __future__ import annotations

import numpy as np


def ctvdyn_step(S, V, A, F, M, dt, *, scratch):
    """Advance positions, velocities and accelerations in place by one step.

    Parameters
    ----------
    S, V, A : ndarray, shape (3, 3, N)
        Positions, velocities, accelerations (updated in place).
    F : ndarray, shape (3, 3, N)
        Forces of the previous step [lb, lb-in].
    M : ndarray, shape (3, 3, N)
        Masses and moments of inertia; inf for a coordinate not integrated
        (the occupant's yaw, M(3,3) = 0 in the listing).
    dt : ndarray, shape (N,)
        Calculation period per scenario [s] (T2); 0 freezes a scenario.
    scratch : ndarray, shape (3, 3, 3, N)
        Work space, so that a step allocates nothing.
    """
    a_new, dv, ds = scratch
    np.divide(F, M, out=a_new)  # CTVDYN 190: V6 = F/M
    np.add(a_new, A, out=dv)
    dv *= dt / 2  # CTVDYN 150, 200: B = (V6 + A) * T2/2
    np.multiply(dv, 0.5, out=ds)
    ds += V
    ds *= dt
    S += ds  # CTVDYN 210: S = S + (V + 0.5 * B) * T2
    V += dv  # CTVDYN 220
    A[...] = a_new  # CTVDYN 240
