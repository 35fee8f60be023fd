"""Sampled records and moving windows over them, shared by the severity metrics.

A record is a 1-D history against its sample times, read as the
piecewise-linear interpolant of its samples: the reading under which the
trapezoid rule is exact.  A window [s, s + w] starts at a sample and may end
between two samples; its average is the interpolant's mean over the window,
its minimum the interpolant's minimum.  Where w is a whole number of steps
the average is the trapezoid rule over those steps.

The three-samples rule.  A window of length w at step dt starting at a
sample has the samples s + dt, s + 2 dt, ... strictly inside it: w/dt - 1 of
them when w is a whole number of steps, floor(w/dt) otherwise.  A windowed
metric needs at least three inside, so that the window sees the signal
between its ends: dt <= w / 4 for a whole window (a 3 ms clip needs a step
of 0.75 ms or less; at 1 ms it holds two samples inside and is undefined).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

MIN_SAMPLES = 3
"""Fewest samples a window must hold strictly inside (the three-samples rule above)."""
STEP_TOLERANCE = 1e-6
"""Largest departure of a step from the mean step, as a fraction of it, in a uniform record."""
_WHOLE = 1e-9
"""A ratio w / dt within this of a whole number counts as whole (rounding of sample times)."""


class MetricUndefined(ValueError):
    """The record does not define the metric asked for (coarse or uneven step, no impact, ...).

    The message is one line: why, and what would do (the step, the record length).
    """


class MovingAverage(NamedTuple):
    """Averages of a record over the windows [start, start + width]."""

    start: np.ndarray
    """Start of each window [s]: the samples from which a whole window fits in the record."""
    mean: np.ndarray
    """Mean of the interpolated record over each window [the record's unit]."""


def into_frame(x, y, angle):
    """Ground components (x, y) into the frame turned by `angle` [rad]: a vehicle's
    (forward, lateral) from its heading, e.g. of a velocity or an acceleration."""
    c, s = np.cos(angle), np.sin(angle)
    return x * c + y * s, y * c - x * s


def columns(t, **named) -> tuple[np.ndarray, ...]:
    """`t` and each named column as float arrays, every column of the shape of `t`."""
    t = np.asarray(t, dtype=np.float64)
    out = [t]
    for name, values in named.items():
        values = np.asarray(values, dtype=np.float64)
        if values.shape != t.shape:
            raise ValueError(f"{name} must have the shape of t {t.shape}, got {values.shape}")
        out.append(values)
    return tuple(out)


def integral(t: np.ndarray, a: np.ndarray) -> float:
    """Trapezoid integral of `a` over `t` [unit of a times s]."""
    return float(np.sum((a[1:] + a[:-1]) * np.diff(t)) / 2)


def cumulative(t: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Running trapezoid integral of `a` over `t`, 0 at t[0], same length as `t`."""
    return np.concatenate(([0.0], np.cumsum((a[1:] + a[:-1]) * np.diff(t)) / 2))


def travel(t: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocity and position of a point starting from rest at 0 under the interpolated `a`.

    Exact for the piecewise-linear acceleration: over a step h the velocity
    gains h (a0 + a1) / 2 and the position h v0 + h^2 (2 a0 + a1) / 6.
    """
    h = np.diff(t)
    v = cumulative(t, a)
    x = np.concatenate(([0.0], np.cumsum(h * v[:-1] + h * h * (2 * a[:-1] + a[1:]) / 6)))
    return v, x


def uniform_step(t, what: str) -> float:
    """The uniform time step [s] of the sample times `t`; MetricUndefined (for `what`) if uneven."""
    t = np.asarray(t, dtype=np.float64)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t must be a 1-D array of at least 2 sample times, got shape {t.shape}")
    steps = np.diff(t)
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not dt > 0 or np.max(np.abs(steps - dt)) > STEP_TOLERANCE * dt:
        raise MetricUndefined(f"{what} needs a uniform time step: the steps of t range from "
                              f"{steps.min():g} to {steps.max():g} s")
    return float(dt)


def window_steps(dt: float, width: float, what: str) -> tuple[int, float]:
    """(n, frac): a window of `width` [s] spans n whole steps of `dt` [s] and frac of the next.

    Raises MetricUndefined when the window holds fewer than three samples strictly inside.
    """
    ratio = width / dt
    whole = math.floor(ratio + _WHOLE)
    frac = ratio - whole
    inside = whole if frac > _WHOLE else whole - 1
    if inside < MIN_SAMPLES:
        raise MetricUndefined(f"{what} needs at least {MIN_SAMPLES} samples inside its {width * 1e3:g} ms "
                              f"window, {max(inside, 0)} at dt = {dt:g} s: dt <= {width / (MIN_SAMPLES + 1):g} s "
                              "would do")
    return whole, (frac if frac > _WHOLE else 0.0)


def window_count(size: int, dt: float, whole: int, frac: float, what: str) -> int:
    """How many windows of whole + frac steps start at a sample of a record of `size` samples."""
    count = size - whole - (1 if frac else 0)
    if count < 1:
        raise MetricUndefined(f"{what} needs a record at least {(whole + frac) * dt * 1e3:g} ms "
                              f"long, got {(size - 1) * dt * 1e3:g} ms")
    return count


def window_means(a: np.ndarray, dt: float, whole: int, frac: float, count: int) -> np.ndarray:
    """Mean of the interpolant of `a` over the first `count` windows of whole + frac steps."""
    cum = np.concatenate(([0.0], np.cumsum((a[1:] + a[:-1]) * (dt / 2))))
    end = cum[whole:whole + count].copy()
    if frac:
        lo = a[whole:whole + count]
        hi = a[whole + 1:whole + 1 + count]
        end += dt * (lo * frac + (hi - lo) * (frac * frac / 2))  # integral of the last part step
    return (end - cum[:count]) / ((whole + frac) * dt)


def window_minima(a: np.ndarray, whole: int, frac: float, count: int) -> np.ndarray:
    """Minimum of the interpolant of `a` over the first `count` windows of whole + frac steps."""
    minima = np.lib.stride_tricks.sliding_window_view(a, whole + 1)[:count].min(axis=1)
    if frac:
        lo = a[whole:whole + count]
        minima = np.minimum(minima, lo + frac * (a[whole + 1:whole + 1 + count] - lo))
    return minima


def moving_average(t, a, width: float) -> MovingAverage:
    """Moving average of a uniformly sampled record over windows of `width`.

    Parameters
    ----------
    t : array_like
        Sample times, uniform step [s].
    a : array_like
        The record, same length as `t` [any unit].
    width : float
        Window length [s]; it need not be a whole number of steps.

    Returns
    -------
    MovingAverage
        The start of each window [s] and the interpolated record's mean over it.

    Raises
    ------
    MetricUndefined
        Uneven step, fewer than three samples in a window, or a record shorter
        than one window.

    Notes
    -----
    The mean over [s, s + w] of the piecewise-linear interpolant; for w a
    whole number n of steps it is the trapezoid rule over those n steps
    (n + 1 samples).  This is the "10 ms average" of NCHRP Report 350
    (ORA) and EN 1317-1 (PHD) and the 50 ms average of the ASI.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(9) * 0.0005
    >>> moving_average(t, np.arange(9.0), 0.002).mean
    array([2., 3., 4., 5., 6.])
    """
    t, a = columns(t, a=a)
    dt = uniform_step(t, "a moving average")
    whole, frac = window_steps(dt, width, "a moving average")
    count = window_count(a.size, dt, whole, frac, "a moving average")
    return MovingAverage(t[:count], window_means(a, dt, whole, frac, count))
