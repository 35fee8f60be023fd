"""The channel-frequency-class filters of SAE J211-1 and ISO 6487 (CFC 60, 180, 600, 1000)."""

from __future__ import annotations

import math

import numpy as np

CFC_CLASSES = (60, 180, 600, 1000)
"""The channel frequency classes of SAE J211-1 (Table 1) and ISO 6487 [Hz]."""
DESIGN_FACTOR = 2.0775
"""Design frequency over CFC [-]: wd = 2 pi CFC 2.0775 (SAE J211-1, Appendix C)."""
PAD_TIME = 0.010
"""Length of the point-symmetric extension at each end [s] (ISO 6487, Annex A)."""
PAD_SAMPLES = 100
"""Fewest samples in the extension at each end (ISO 6487, Annex A)."""
START_SAMPLES = 10
"""Samples averaged to start each pass (ISO 6487, Annex A)."""
MIN_SAMPLES = 4
"""Fewest samples a record needs to be filtered."""


def largest_step(cfc: int) -> float:
    """The sampling interval a CFC `cfc` filter needs to stay below [s]: its design
    frequency below the Nyquist frequency (wd dt / 2 = pi / 2)."""
    return 1 / (2 * DESIGN_FACTOR * cfc)


def _coefficients(dt: float, cfc: int) -> tuple[float, float, float, float, float]:
    """(a0, a1, a2, b1, b2) of one pass (SAE J211-1, Appendix C)."""
    wd = 2 * math.pi * cfc * DESIGN_FACTOR
    wa = math.sin(wd * dt / 2) / math.cos(wd * dt / 2)
    root2 = math.sqrt(2.0)
    den = 1 + root2 * wa + wa * wa
    a0 = wa * wa / den
    return a0, 2 * a0, a0, -2 * (wa * wa - 1) / den, (-1 + root2 * wa - wa * wa) / den


def _pass(x: list[float], c: tuple[float, float, float, float, float]) -> list[float]:
    """One pass of the two-pole filter along `x`, started at the mean of its first samples."""
    a0, a1, a2, b1, b2 = c
    y = [0.0] * len(x)
    y[0] = y[1] = sum(x[:START_SAMPLES]) / START_SAMPLES
    for i in range(2, len(x)):
        y[i] = a0 * x[i] + a1 * x[i - 1] + a2 * x[i - 2] + b1 * y[i - 1] + b2 * y[i - 2]  # (C1)
    return y


def cfc_filter(x, dt: float, cfc: int) -> np.ndarray:
    """A record filtered to a channel frequency class: J211's Butterworth, forward then back.

    Parameters
    ----------
    x : array_like
        The record, 1-D, uniformly sampled [any unit].
    dt : float
        Sampling step T [s].
    cfc : int
        Channel frequency class, one of 60, 180, 600, 1000 [Hz].

    Returns
    -------
    ndarray
        The filtered record, same shape and unit as `x`.

    Raises
    ------
    ValueError
        A class other than the four; a step at or past the filter's limit,
        ``dt >= pi / wd`` (the design frequency 2.0775 CFC at or above the
        Nyquist frequency 1 / (2 dt)); a record of fewer than 4 samples.

    Notes
    -----
    SAE J211-1, Appendix C: with wd = 2 pi CFC 2.0775 and
    wa = sin(wd T/2) / cos(wd T/2), one pass is the recursion (C1)
    ``y[n] = a0 x[n] + a1 x[n-1] + a2 x[n-2] + b1 y[n-1] + b2 y[n-2]``,
    a0 = wa^2 / (1 + sqrt2 wa + wa^2), a1 = 2 a0, a2 = a0,
    b1 = -2 (wa^2 - 1) / (1 + sqrt2 wa + wa^2),
    b2 = (-1 + sqrt2 wa - wa^2) / (1 + sqrt2 wa + wa^2): the bilinear
    transform, prewarped at wd, of a two-pole Butterworth.  Run forward and
    then backward it is phaseless, with amplitude gain
    ``1 / (1 + (tan(pi f T) / wa)^4)``: -6 dB at f = 2.0775 CFC, -3 dB near
    5/3 CFC (F_H of J211's Table 1), -0.45 dB at f = CFC.  The constants are
    those of J211-1 as implemented in open code (pyavia's J211_4pole, Altair
    OpenMatrix's SAE 1995 filter); ISO 6487 writes wd = 2 pi CFC 25/12
    (0.28 % higher), which is not used here.

    Ends, following ISO 6487 Annex A as implemented in two open readings of
    it (pyisomme's "ISO-6487" method, OpenMatrix's ISO 6487 filter): the
    record is extended at each end by its point reflection about the end
    sample, x[-k] = 2 x[0] - x[k], over max(100 samples, 10 ms) but at most
    N - 1 samples; each pass starts with its first two outputs equal to the
    mean of its first 10 inputs; the extension is cut off at the end.  A
    constant passes unchanged; a signal is best filtered with 10 ms of
    record beyond the part of interest.  The recursion is J211's, sample by
    sample, in double precision.

    References
    ----------
    .. [1] SAE J211-1, "Instrumentation for Impact Test - Part 1: Electronic
       Instrumentation", SAE International, 1995 (rev. 2014), Appendix C.
    .. [2] ISO 6487:2015, "Road vehicles - Measurement techniques in impact
       tests - Instrumentation", Annex A.

    Examples
    --------
    >>> import numpy as np
    >>> dt = 1e-4
    >>> t = np.arange(2000) * dt
    >>> y = cfc_filter(np.sin(2 * np.pi * 50 * t), dt, 60)
    >>> round(float(np.max(np.abs(y[500:1500]))), 4)  # 50 Hz through CFC 60
    0.9748
    """
    if cfc not in CFC_CLASSES:
        raise ValueError(f"cfc = {cfc!r} is not a channel frequency class; valid: "
                         f"{', '.join(map(str, CFC_CLASSES))}")
    limit = largest_step(cfc)
    if not 0 < dt < limit:
        raise ValueError(f"a CFC {cfc} filter needs 0 < dt < {limit:.6g} s (design frequency "
                         f"{DESIGN_FACTOR * cfc:g} Hz below Nyquist), got dt = {dt:g} s")
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1 or x.size < MIN_SAMPLES:
        raise ValueError(f"x must be a 1-D record of at least {MIN_SAMPLES} samples, got shape {x.shape}")
    n = x.size
    pad = min(max(PAD_SAMPLES, round(PAD_TIME / dt)), n - 1)
    extended = np.concatenate((2 * x[0] - x[pad:0:-1], x, 2 * x[-1] - x[-2:-2 - pad:-1]))
    c = _coefficients(dt, cfc)
    forward = _pass(extended.tolist(), c)
    backward = _pass(forward[::-1], c)[::-1]
    return np.array(backward[pad:pad + n])
