"""Calibration: fit model parameters to target quantities, as Demonstration Problem 5 did.

The report matched an experiment by running the program again and again by
hand (Part II, problem 5).  `calibrate` does it with scipy's bounded
least-squares (trust-region reflective): the parameters are searched in
log space within their bounds, each residual is relative to its target
(``(computed - target) / scale``), and the Jacobian is taken by forward
differences evaluated as ONE batch of n + 1 runs through the vectorised
solvers.  The result reports the fitted values, the residuals, the
sensitivities (d ln output / d ln parameter) and standard errors from the
Jacobian at the optimum.

`fit_side` and `fit_springs` bind it to the two programs: parameters are
deck fields (side impact) or ``rate_I``, ``yield_I``, ``delay_I``,
``mass_J``, ``v0_J`` (springs); targets are summary values
(``struck_max_pen_in``; ``peak_force_1``, ``restitution_1``,
``peak_acceleration_2``, ...) or a time history read from a CSV of the
program's own columns (``occupant_ay_g``; ``x_1``, ``a_2``, ...).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import differential_evolution, least_squares

from reference.side_impact import DeckBatch, simulate
from reference.core import DeckError, Field, num
from reference.core.result import json_number
from reference.side_impact.deck import Deck, resolve_key
from reference.side_impact.fields import FIELDS, INDEX
from reference.side_impact.printout import TABLE_COLUMNS, table_columns
from reference.side_impact.result import SUMMARY_KEYS
from reference.springs import SpringBatch, SpringDeck
from reference.springs import simulate as simulate_springs
from sandbox.io.load import read_text


@dataclass(frozen=True)
class Parameter:
    """A parameter to fit: its name, bounds and starting value (positive; searched in log)."""

    name: str
    lo: float
    hi: float
    start: float

    def check(self, label: str | None = None, unit: str = "", field: Field | None = None) -> None:
        """One-line DeckError unless 0 < lo <= start <= hi, all finite (the search is in log
        space) and, for a deck field, inside the field's valid range.  `label` and `unit`
        name the parameter in the message."""
        label = label or self.name
        given = f"--param {label} = {num(self.lo)}:{num(self.hi)}:{num(self.start)} {unit}".rstrip()
        if not all(map(math.isfinite, (self.lo, self.hi, self.start))):
            raise DeckError(f"{given}: the bounds must be finite numbers")
        if not 0 < self.lo:
            raise DeckError(f"{given}: lo must be > 0 (the fit searches in log space); valid: "
                            f"0 < lo <= start <= hi" + (f" within {field.range_text()}" if field else ""))
        if not self.lo <= self.start <= self.hi:
            raise DeckError(f"{given}: valid: lo <= start <= hi")
        if field is not None and not field.contains(np.array([self.lo, self.hi])).all():
            raise DeckError(f"{given}: reaches outside the field's valid range {field.range_text()}")

    @classmethod
    def parse(cls, spec: str) -> Parameter:
        """``NAME=lo:hi`` (start at the geometric mean) or ``NAME=lo:hi:start``."""
        name, sep, text = spec.partition("=")
        parts = text.split(":") if sep else []
        try:
            numbers = [float(p) for p in parts]
        except ValueError:
            numbers = []
        if len(numbers) not in (2, 3):
            raise DeckError(f"--param {spec!r}: expected NAME=lo:hi or NAME=lo:hi:start")
        lo, hi = numbers[:2]
        start = numbers[2] if len(numbers) == 3 else math.sqrt(lo * hi) if 0 < lo < hi < math.inf else lo
        return cls(name.strip(), lo, hi, start)


@dataclass(frozen=True)
class Target:
    """A quantity to match: a summary key with a value, or a time history (times, values)
    of an output column.  `scale` divides the residual (default: |value|, or the history's
    largest magnitude)."""

    key: str
    value: float | np.ndarray
    times: np.ndarray | None = None
    scale: float | None = None

    @classmethod
    def parse(cls, spec: str) -> Target:
        """``KEY=VALUE``."""
        key, _, text = spec.partition("=")
        try:
            value = float(text)
        except ValueError:
            raise DeckError(f"--target {spec!r}: expected KEY=VALUE with a number") from None
        if not math.isfinite(value):
            raise DeckError(f"--target {spec!r}: the value must be a finite number")
        return cls(key.strip(), value)

    @classmethod
    def history(cls, path: str | Path, column: str) -> Target:
        """A time history: column `column` against ``time_s`` of a CSV file."""
        text = read_text(path, "--history file")
        rows = list(csv.DictReader(io.StringIO(text, newline="")))
        if not rows or "time_s" not in rows[0] or column not in rows[0]:
            raise DeckError(f"--history {path}:{column}: the CSV needs columns time_s and {column}")
        try:
            t = np.array([float(r["time_s"]) for r in rows])
            v = np.array([float(r[column]) for r in rows])
        except (TypeError, ValueError):
            raise DeckError(f"--history {path}:{column}: a value is not a number") from None
        if not (np.isfinite(t).all() and np.isfinite(v).all()):
            raise DeckError(f"--history {path}:{column}: every time and value must be a finite number")
        if (np.diff(t) <= 0).any():
            raise DeckError(f"--history {path}:{column}: the times must increase")
        return cls(column, v, times=t)

    def scale_of(self) -> float:
        if self.scale is not None:
            return self.scale
        return float(np.abs(self.value).max()) or 1.0


@dataclass(frozen=True)
class FitResult:
    """Fitted values, residuals (relative), sensitivities and standard errors."""

    names: tuple[str, ...]
    values: np.ndarray
    start: np.ndarray
    """Where the least squares started (after the global search, if any)."""
    residuals: np.ndarray
    computed: np.ndarray
    targets: np.ndarray
    labels: tuple[str, ...]
    sensitivity: np.ndarray
    """d ln(output) / d ln(parameter) at the optimum, (n_targets, n_params)."""
    std_error: np.ndarray
    """Standard error of each parameter (from J^T J and the residual variance)."""
    cost: float
    evaluations: int
    success: bool
    message: str

    def as_dict(self) -> dict:
        """JSON-ready: an undetermined standard error is null with a note beside it."""
        def error(e):
            if np.isfinite(e):
                return {"std_error": float(e)}
            return {"std_error": None, "std_error_note": "not determined by the targets (a null "
                    "direction of the Jacobian touches this parameter)"}

        return {
            "parameters": {n: {"value": float(v), "start": float(s), **error(e)}
                           for n, v, s, e in zip(self.names, self.values, self.start, self.std_error)},
            "targets": [{"key": k, "target": float(t), "computed": json_number(c),
                         "relative_residual": json_number(r)}
                        for k, t, c, r in zip(self.labels, self.targets, self.computed, self.residuals)],
            "sensitivity": {n: dict(zip(self.labels, map(json_number, self.sensitivity[:, j])))
                            for j, n in enumerate(self.names)},
            "cost": self.cost, "evaluations": self.evaluations, "success": self.success,
            "message": self.message,
        }

    def report(self) -> str:
        lines = [f"{'parameter':>28} {'fitted':>14} {'std error':>12} {'start':>14}"]
        for n, v, e, s in zip(self.names, self.values, self.std_error, self.start):
            lines.append(f"{n:>28} {v:>14.6g} {e:>12.3g} {s:>14.6g}")
        lines += ["", f"{'target':>36} {'target':>12} {'computed':>12} {'residual':>9}"]
        for k, t, c, r in zip(self.labels, self.targets, self.computed, self.residuals):
            lines.append(f"{k:>36} {t:>12.5g} {c:>12.5g} {r:>+9.2%}")
        lines.append(f"\n{self.message} ({self.evaluations} evaluations)")
        return "\n".join(lines) + "\n"


def calibrate(evaluate: Callable[[np.ndarray], np.ndarray], parameters: Sequence[Parameter],
              targets: np.ndarray, scales: np.ndarray, labels: Sequence[str], *,
              max_evaluations: int = 200, search: str = "local", seed: int = 1,
              generations: int = 60) -> FitResult:
    """Least squares in log parameters: `evaluate` maps (m, n) parameter sets to (m, k)
    outputs in one batch; residuals are (output - targets) / scales.

    ``search="local"`` starts from the parameters' start values.  ``search="global"``
    first searches the whole box by differential evolution (scipy; seeded, each
    generation's population one batch of runs), for objectives with several minima -- a
    time history of an oscillation matched out of phase, or which car's crush limit
    governs -- and starts the least squares from its best.
    """
    for p in parameters:
        p.check()
    names = tuple(p.name for p in parameters)
    lo = np.log([p.lo for p in parameters])
    hi = np.log([p.hi for p in parameters])
    x0 = np.log([p.start for p in parameters])
    count = [0]

    def residual(x):
        count[0] += 1
        return _finite((evaluate(np.exp(x)[None])[0] - targets) / scales)

    if search == "global":
        def cost(X: np.ndarray) -> np.ndarray:  # X: (n parameters, population)
            count[0] += X.shape[1]
            return (_finite((evaluate(np.exp(X.T)) - targets) / scales) ** 2).sum(axis=1)

        best = differential_evolution(cost, list(zip(lo, hi)), vectorized=True, updating="deferred",
                                      popsize=15, maxiter=generations, seed=seed, tol=1e-10,
                                      polish=False)
        x0 = best.x
    elif search != "local":
        raise ValueError(f"search must be 'local' or 'global', not {search!r}")
    start = (evaluate(np.exp(np.clip(x0, lo, hi))[None])[0] - targets) / scales
    undefined = [label for label, r in zip(labels, start) if not np.isfinite(r)]
    if undefined:
        raise DeckError(f"target {undefined[0]} is undefined at the starting parameters (e.g. no "
                        "separation before the stop time); run longer or start elsewhere")

    def differences(x):
        """Outputs at x and at a forward step in each log parameter (one batch), and the steps.
        The step is 1 % of the log range: wide enough to step over the stairs that discrete
        events (a step sooner or later) put into the outputs, narrow for a smooth model."""
        step = 1e-2 * np.maximum(hi - lo, 1e-3)
        points = np.vstack([x, x + np.diag(step)])
        points[1:] = np.where(points[1:] > hi, x - np.diag(step), points[1:])  # backward at hi
        count[0] += len(points)
        return evaluate(np.exp(points)), (points[1:] - points[0]).sum(axis=1)

    def jacobian(x):
        out, h = differences(x)
        r = _finite((out - targets) / scales)
        return ((r[1:] - r[0]) / h[:, None]).T

    fit = least_squares(residual, np.clip(x0, lo, hi), jac=jacobian, bounds=(lo, hi), method="trf",
                        x_scale=1.0, max_nfev=max_evaluations)
    values = np.exp(fit.x)
    out, h = differences(fit.x)
    computed = out[0]
    J = fit.jac
    dof = max(len(targets) - len(names), 1)
    variance = 2 * fit.cost / dof
    std = _standard_errors(J, variance) * values  # d param = param d ln param
    sensitivity = _log_sensitivity(out, h)
    return FitResult(names, values, np.exp(x0), (computed - targets) / scales, computed, targets,
                     tuple(labels), sensitivity, std, float(fit.cost), count[0], bool(fit.success),
                     fit.message)


def _log_sensitivity(out: np.ndarray, h: np.ndarray) -> np.ndarray:
    """d ln(output) / d ln(parameter), (n_targets, n_params), from outputs at a point and at
    steps h in each log parameter: a difference of logarithms (exact for a power law) where
    the output keeps its sign, else relative to the output at the point; NaN where undefined."""
    base, stepped = out[0], out[1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        same = (np.sign(stepped) == np.sign(base)) & (base != 0)
        logs = (np.log(np.abs(stepped)) - np.log(np.abs(base))) / h[:, None]
        rel = (stepped - base) / (base * h[:, None])
        return np.where(same, logs, rel).T


def _standard_errors(J: np.ndarray, variance: float) -> np.ndarray:
    """Standard errors of the log parameters from the Jacobian: the pseudo-inverse of J^T J,
    and inf for a parameter the targets do not determine (a null direction of J touches it)."""
    _, s, Vt = np.linalg.svd(J)
    s = np.r_[s, np.zeros(len(Vt) - len(s))]  # fewer targets than parameters: null directions
    rank = s > s.max(initial=0.0) * 1e-8
    cov = (Vt[rank].T / s[rank] ** 2) @ Vt[rank] * variance
    null = np.abs(Vt[~rank]).max(axis=0, initial=0.0) > 1e-6
    return np.where(null, np.inf, np.sqrt(np.clip(np.diag(cov), 0, None)))


def _finite(residuals: np.ndarray) -> np.ndarray:
    """An output that became undefined (no separation, say) counts as a large miss."""
    return np.where(np.isfinite(residuals), residuals, UNDEFINED)


UNDEFINED = 1e3
"""The relative residual of an output that the model does not define at some parameters."""


# -- the side impact ---------------------------------------------------------------
def _side_outputs(result, summary: dict[str, np.ndarray], i: int, targets: Sequence[Target]) -> list[float]:
    """Run i's values of the targets, from the batch's `summary` columns and print rows."""
    out: list[float] = []
    cols = None
    for t in targets:
        if t.times is None:
            out.append(float(summary[t.key][i]))
        else:
            cols = cols or table_columns(result, i)
            out.extend(np.interp(t.times, cols["time_s"], cols[t.key]).tolist())
    return out


def _check_targets(targets: Sequence[Target], summary: Sequence[str], columns: Sequence[str]) -> None:
    for t in targets:
        valid = columns if t.times is not None else summary
        if t.key not in valid:
            raise DeckError(f"target {t.key!r} is unknown; valid: {', '.join(valid)}")


def _flatten(targets: Sequence[Target]) -> tuple[np.ndarray, np.ndarray, list[str]]:
    values, scales, labels = [], [], []
    for t in targets:
        if t.times is None:
            values.append(t.value)
            scales.append(t.scale_of())
            labels.append(t.key)
        else:
            values.extend(np.asarray(t.value).tolist())
            scales.extend([t.scale_of()] * len(t.times))
            labels.extend(f"{t.key}@{time:g}" for time in t.times)
    return np.array(values, float), np.array(scales, float), labels


def fit_side(base: Deck, parameters: Sequence[Parameter], targets: Sequence[Target], *,
             mode: str = "as_run", max_evaluations: int = 200, search: str = "local") -> FitResult:
    """Fit deck fields (names or line numbers) of the side impact to targets."""
    names = [resolve_key(p.name) for p in parameters]
    parameters = [Parameter(n, p.lo, p.hi, p.start) for n, p in zip(names, parameters)]
    for p in parameters:
        field = FIELDS[INDEX[p.name]]
        p.check(field.label(), field.unit, field)
    _check_targets(targets, SUMMARY_KEYS, [c for c in TABLE_COLUMNS if c != "event"])
    history = any(t.times is not None for t in targets)
    values, scales, labels = _flatten(targets)

    def evaluate(P: np.ndarray) -> np.ndarray:
        decks = DeckBatch.from_columns(base, {name: P[:, j] for j, name in enumerate(names)})
        result = simulate(decks, mode=mode, record="print" if history else "summary")
        summary = result.summary_columns()
        return np.array([_side_outputs(result, summary, i, targets) for i in range(len(P))])

    return calibrate(evaluate, parameters, values, scales, labels, max_evaluations=max_evaluations,
                     search=search)


# -- the spring program --------------------------------------------------------------
SPRING_PARAMETERS = {"rate": "rate", "yield": "yield_force", "delay": "delay", "mass": "mass", "v0": "v0"}
"""``kind_index`` parameter names of a spring fit and the SpringBatch field each sets."""


def _spring_parameter(name: str, deck: SpringDeck) -> tuple[str, int]:
    kind, _, index = name.partition("_")
    if kind not in SPRING_PARAMETERS or not index.isdigit():
        raise DeckError(f"parameter {name!r} is unknown; valid: rate_I, yield_I, delay_I (spring I), "
                        "mass_J, v0_J (mass J)")
    k = int(index)
    limit = deck.n_springs if kind in ("rate", "yield", "delay") else deck.n_masses
    if not 1 <= k <= limit:
        raise DeckError(f"parameter {name!r}: no such {'spring' if limit == deck.n_springs else 'mass'} "
                        f"(1-{limit})")
    return SPRING_PARAMETERS[kind], k - 1


def _spring_outputs(result, i: int, targets: Sequence[Target]) -> list[float]:
    out: list[float] = []
    for t in targets:
        kind, _, index = t.key.rpartition("_")
        k = int(index) - 1
        if t.times is None:
            out.append(float(result.summary[kind][i, k]))
        else:
            series = {"x": result.x, "v": result.v, "a": result.a, "force": result.force,
                      "xrel": result.xrel}[kind][i, :, k]
            out.extend(np.interp(t.times, result.t, series).tolist())
    return out


def fit_springs(deck: SpringDeck, parameters: Sequence[Parameter], targets: Sequence[Target], *,
                max_evaluations: int = 200, search: str = "local") -> FitResult:
    """Fit spring and mass parameters of an RMN12 network to targets: summary values
    ``peak_force_I``, ``max_deflection_I``, ``permanent_deflection_I``, ``separation_time_I``,
    ``restitution_I``, ``peak_acceleration_J``, or histories of ``x_J``, ``v_J``, ``a_J``,
    ``force_I``, ``xrel_I``."""
    where = [_spring_parameter(p.name, deck) for p in parameters]
    for p in parameters:
        p.check(unit="(deck units)")
    summary = [f"{k}_{s + 1}" for k in ("peak_force", "max_deflection", "permanent_deflection",
                                         "separation_time", "restitution") for s in range(deck.n_springs)]
    summary += [f"peak_acceleration_{j + 1}" for j in range(deck.n_masses)]
    columns = [f"{k}_{j + 1}" for k in ("x", "v", "a") for j in range(deck.n_masses)]
    columns += [f"{k}_{s + 1}" for k in ("force", "xrel") for s in range(deck.n_springs)]
    _check_targets(targets, summary, columns)
    history = any(t.times is not None for t in targets)
    values, scales, labels = _flatten(targets)
    base = SpringBatch(deck)

    def evaluate(P: np.ndarray) -> np.ndarray:
        params = {name: np.repeat(value.T, len(P), axis=0) for name, value in base.params.items()}
        for j, (field, k) in enumerate(where):
            params[field][:, k] = P[:, j]
        batch = SpringBatch(deck, len(P), **params)
        batch.constant_force = np.repeat(base.constant_force, len(P), axis=1)
        result = simulate_springs(batch, record="steps" if history else "summary")
        return np.array([_spring_outputs(result, i, targets) for i in range(len(P))])

    return calibrate(evaluate, parameters, values, scales, labels, max_evaluations=max_evaluations,
                     search=search)
