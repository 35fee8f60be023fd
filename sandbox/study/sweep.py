"""Parameter sweeps and Monte Carlo studies, at scale.

A study is a base case -- a side-impact deck (`SideStudy`) or a sandbox
scene (`sandbox.study.scenes.SceneStudy`) -- and, for some of its inputs,
one value per run: a full-factorial grid (``KEY=v1,v2,...`` or
``KEY=start:stop:step``) or seeded random samples (``KEY=uniform(a,b)`` or
``KEY=normal(m,s)``).  Runs go in batches -- in process, or on a Dask
cluster -- and every run keeps its row: a run that breaks the case's rules
is reported with the reason, not dropped.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import math
import re
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from reference.core import DeckError, num
from reference.side_impact import DeckBatch, simulate
from reference.side_impact.deck import Deck, column_values, resolve_key
from reference.side_impact.fields import FIELDS, INDEX
from reference.side_impact.modes import DEFAULT_MODE
from reference.side_impact.result import SUMMARY_KEYS
from reference.side_impact.rules import invalid_runs
from reference.side_impact.runner import step_counts

BATCH = 100_000
"""Runs handed to the solver (or to one Dask task) at a time."""
MAX_RUNS = 10_000_000
"""The most runs one study may have: its inputs and outputs alone take about 2 GiB of
memory and its CSV 2.5 GB."""
MAX_SCENARIO_STEPS = 1e10
"""The most integration steps of all runs together (about 20 minutes on 2 cores)."""
MAX_SWEEP_SECONDS = 3600.0
"""The longest a study that runs its cases one at a time (sandbox scenes) may be estimated
to take [s], unless told to go on (``--yes``): the estimate times its second run (the
first, cold, pays the imports)."""


@dataclass(frozen=True)
class Distribution:
    """A seeded random draw for one field: uniform(a, b) or normal(m, s)."""

    kind: str
    a: float
    b: float

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if self.kind == "uniform":
            return rng.uniform(self.a, self.b, n)
        return rng.normal(self.a, self.b, n)


def number_of(text: str, spec: str) -> float:
    """A number of a --grid or --sample spec (`spec` is the option and its value)."""
    try:
        value = float(text)
    except ValueError:
        raise DeckError(f"{spec}: {text.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise DeckError(f"{spec}: {text.strip()!r} is not a finite number")
    return value


def parse_grid(spec: str, study: Study | None = None) -> tuple[str, np.ndarray]:
    """``KEY=v1,v2,...`` or ``KEY=start:stop:step`` (stop included when on the grid); KEY as
    the `study` names its inputs (default: the side impact's deck fields)."""
    key, sep, text = spec.partition("=")
    if not sep:
        raise DeckError(f"--grid {spec!r}: expected KEY=v1,v2,... or KEY=start:stop:step")
    name = (study or SIDE_KEYS).resolve(key)
    text = text.strip()
    if not text:
        raise DeckError(f"--grid {spec!r}: the grid of {name} is empty")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise DeckError(f"--grid {spec!r}: a range is start:stop:step")
        start, stop, step = (number_of(p, f"--grid {spec!r}") for p in parts)
        if step == 0:
            raise DeckError(f"--grid {spec!r}: the step of a range must not be 0")
        if (stop - start) / step < 0:
            raise DeckError(f"--grid {spec!r}: the range from {num(start)} to {num(stop)} by "
                            f"{num(step)} is empty")
        count = math.floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1
        if count > MAX_RUNS:
            raise DeckError(f"--grid {spec!r}: {count:.3g} values; valid: at most {MAX_RUNS:.0e} runs "
                            "in a study")
        return name, start + step * np.arange(count)
    values = [number_of(v, f"--grid {spec!r}") for v in text.split(",") if v.strip()]
    if not values:
        raise DeckError(f"--grid {spec!r}: the grid of {name} is empty")
    return name, np.array(values)


def parse_sample(spec: str, study: Study | None = None) -> tuple[str, Distribution]:
    """``KEY=uniform(a,b)`` or ``KEY=normal(m,s)``; a uniform range must lie in the input's
    valid range (a normal draw outside it is reported as an invalid run)."""
    study = study or SIDE_KEYS
    key, sep, text = spec.partition("=")
    m = re.fullmatch(r"\s*(uniform|normal)\s*\(\s*([^,]+),\s*([^)]+)\)\s*", text) if sep else None
    if not m:
        raise DeckError(f"--sample {spec!r}: expected KEY=uniform(a,b) or KEY=normal(mean,sd)")
    name = study.resolve(key)
    kind, a, b = m.group(1), number_of(m.group(2), f"--sample {spec!r}"), number_of(m.group(3), f"--sample {spec!r}")
    if kind == "uniform":
        if not a < b:
            raise DeckError(f"--sample {spec!r}: uniform(a, b) needs a < b")
        study.check_bounds(name, a, b, f"--sample {spec!r}")
    elif not b > 0:
        raise DeckError(f"--sample {spec!r}: normal(mean, sd) needs sd > 0")
    return name, Distribution(kind, a, b)


def _once(names: Sequence[str], option: str) -> None:
    twice = [name for k, name in enumerate(names) if name in names[:k]]
    if twice:
        raise DeckError(f"{twice[0]} is given twice to {option}")


def check_size(axes: Sequence[tuple[str, np.ndarray]], n_samples: int | None, steps: int) -> int:
    """The number of runs of a study (the grid's points times the draws), refused in one
    line beyond `MAX_RUNS` runs or `MAX_SCENARIO_STEPS` steps of `steps` each."""
    runs = math.prod(len(values) for _, values in axes) * (n_samples or 1)
    spelled = " x ".join([*(f"{len(v)} ({name})" for name, v in axes),
                          *([f"{n_samples} draws"] if n_samples else [])])
    if runs > MAX_RUNS:
        raise DeckError(f"the study has {spelled} = {runs:.3g} runs; valid: at most {MAX_RUNS:.0e} runs")
    if runs * steps > MAX_SCENARIO_STEPS:
        raise DeckError(f"the study has {runs:.3g} runs of {steps} steps = {runs * steps:.3g} steps; valid: "
                        f"at most {MAX_SCENARIO_STEPS:.0e} steps (fewer runs, or a longer calc_period)")
    return runs


def grid_runs(axes: Sequence[tuple[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The full factorial of the axes, in run order (the first axis varies slowest)."""
    names = [name for name, _ in axes]
    _once(names, "--grid")
    if not names:
        return {}
    combos = np.array(list(itertools.product(*(values for _, values in axes)))).T
    return {name: combos[k] for k, name in enumerate(names)}


def crossed(grid: dict[str, np.ndarray], samples: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Every grid point with every sampled run (the same draws at each point), grid slowest."""
    if not grid or not samples:
        return {**grid, **samples}
    _once([*grid, *samples], "--grid and --sample")
    n_grid, n_samples = len(next(iter(grid.values()))), len(next(iter(samples.values())))
    return {**{k: np.repeat(v, n_samples) for k, v in grid.items()},
            **{k: np.tile(v, n_grid) for k, v in samples.items()}}


def sample_runs(dists: Sequence[tuple[str, Distribution]], n: int, seed: int) -> dict[str, np.ndarray]:
    """n seeded draws of each field, in the order given (reproducible for a seed)."""
    if n < 1:
        raise DeckError(f"-n {n}: the number of samples must be >= 1")
    if seed < 0:
        raise DeckError(f"--seed {seed}: valid: a whole number >= 0")
    _once([name for name, _ in dists], "--sample")
    rng = np.random.default_rng(seed)
    return {name: dist.draw(rng, n) for name, dist in dists}


class Study(Protocol):
    """What a sweep runs: a base case whose named inputs vary, run by batches of varied
    columns (one Dask task each, so picklable), giving named outputs."""

    keys: tuple[str, ...]
    """The outputs, in the CSV's order."""
    steps: int
    """Integration steps of the base case."""
    title: str
    serial: bool
    """Whether its runs go one at a time (a run's time then tells the study's)."""

    def resolve(self, key: str) -> str: ...
    def check_bounds(self, name: str, a: float, b: float, spec: str) -> None: ...
    def check_ranges(self, varied: dict[str, np.ndarray]) -> None: ...
    def invalid(self, varied: dict[str, np.ndarray]) -> dict[int, str]: ...
    def run_values(self, varied: dict[str, np.ndarray]) -> dict[str, np.ndarray]: ...


@dataclass(frozen=True)
class SideStudy:
    """The side impact: a base deck in a law set, its fields varied by deck name."""

    base: Deck = Deck()
    mode: str = DEFAULT_MODE
    keys = SUMMARY_KEYS
    title = "side impact"
    serial = False

    @property
    def steps(self) -> int:
        return int(step_counts(self.base.as_array())[0][0])

    @staticmethod
    def resolve(key: str) -> str:
        return resolve_key(key)

    @staticmethod
    def check_bounds(name: str, a: float, b: float, spec: str) -> None:
        field = FIELDS[INDEX[name]]
        if not field.contains(np.array([a, b])).all():
            raise DeckError(f"{spec}: uniform({num(a)}, {num(b)}) {field.unit} reaches outside "
                            f"{field.label()}'s valid range {field.range_text()}")

    @staticmethod
    def check_ranges(varied: dict[str, np.ndarray]) -> None:
        """DeckError if a varied value lies outside its field's valid range (the first such
        value, and how many there are); runs that break rules between fields (a time step
        too coarse for a stiffness, say) are left to `invalid`, which reports them."""
        for name, column in varied.items():
            field = FIELDS[INDEX[name]]
            bad = ~field.contains(column)
            if bad.any():
                first = column[np.argmax(bad)]
                raise DeckError(f"{field.label()} = {num(first)} {field.unit} is out of range in "
                                f"{int(bad.sum())} of {len(column)} runs; valid range {field.range_text()} "
                                "(--keep-invalid runs them and reports those runs as invalid)")

    def invalid(self, varied: dict[str, np.ndarray]) -> dict[int, str]:
        return invalid_runs(column_values(self.base, varied))

    def run_values(self, varied: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The summary of a batch of valid runs; a Dask task ships only the varied columns,
        not the whole batch of decks."""
        return simulate(DeckBatch.from_columns(self.base, varied), mode=self.mode,
                        record="summary").summary_columns()


SIDE_KEYS = SideStudy()
"""The side impact's inputs, for parsing keys."""


def check_ranges(varied: dict[str, np.ndarray], study: Study | None = None) -> None:
    """`Study.check_ranges` of `study` (default: the side impact)."""
    (study or SIDE_KEYS).check_ranges(varied)


@dataclass(frozen=True)
class SweepResult:
    """Every run of a study: its inputs, its outputs (NaN if invalid) and its status."""

    inputs: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    invalid: dict[int, str]

    def __len__(self) -> int:
        return len(next(iter(self.inputs.values())))


def run(base: Deck | Study, varied: dict[str, np.ndarray], *, mode: str = DEFAULT_MODE, batch: int = BATCH,
        scheduler: str | None = None, progress: Callable[[int, int], None] | None = None,
        limit_s: float | None = None) -> SweepResult:
    """Run a study: `base` (a side-impact deck run in `mode`, or any `Study`) with the `varied`
    inputs (name -> one value per run), in batches of at most `batch` runs, in process or on
    the Dask `scheduler` (``local:N`` or an address).  A serial study estimated from its second
    run to take longer than `limit_s` [s] is refused (`DeckError`) before the rest run."""
    study = SideStudy(base, mode) if isinstance(base, Deck) else base
    n = len(next(iter(varied.values())))
    invalid = study.invalid(varied)
    ok = np.setdiff1d(np.arange(n), np.fromiter(invalid, dtype=int, count=len(invalid)))
    outputs = {key: np.full(n, np.nan) for key in study.keys}
    done = len(invalid)

    def keep(idx, out):
        nonlocal done
        for key in study.keys:
            outputs[key][idx] = out[key]
        done += len(idx)
        if progress:
            progress(done, n)

    if limit_s is not None and study.serial and len(ok) > 2:
        first = _in_process(study, varied, ok[:2], 1)
        keep(*next(first))
        start = time.perf_counter()  # the second run, warm, is timed
        keep(*next(first))
        _check_estimate(time.perf_counter() - start, len(ok), _workers(scheduler), limit_s)
        ok = ok[2:]
    runner = _dask_runner(scheduler) if scheduler else _in_process
    for idx, out in runner(study, varied, ok, batch):
        keep(idx, out)
    if progress and not len(ok):
        progress(n, n)
    return SweepResult(dict(varied), outputs, invalid)


def _workers(scheduler: str | None) -> int:
    """Processes the runs share: 1 in process or on a cluster of unknown size, N on local:N."""
    text = (scheduler or "").partition("local:")[2].strip()
    return int(text) if text.isdigit() and int(text) > 0 else 1


def _check_estimate(run_s: float, runs: int, workers: int, limit_s: float) -> None:
    estimate = run_s * runs / workers
    if estimate > limit_s:
        raise DeckError(f"the sweep's {runs} runs take about {_duration(estimate)} ({num(round(run_s, 3))} s "
                        f"a run, timed on the second, {workers} worker{'s' * (workers > 1)}); valid: an estimate of at most "
                        f"{_duration(limit_s)}: fewer runs or a shorter stop, or --yes to run it anyway")


def _duration(seconds: float) -> str:
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def _run_values(study: Study, varied: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return study.run_values(varied)


def _in_process(study, varied, ok, batch):
    for k in range(0, len(ok), batch):
        idx = ok[k:k + batch]
        yield idx, _run_values(study, {name: column[idx] for name, column in varied.items()})


def _dask_runner(scheduler: str):
    """Batches on a Dask cluster: ``local:N`` starts N worker processes, else an address.
    Each worker thread gets about two tasks, none larger than the batch."""
    try:
        import dask
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise DeckError("--scheduler needs Dask: pip install 'crash-sandbox[dask]'") from None
    workers = None
    if scheduler.startswith("local:"):
        text = scheduler.split(":", 1)[1]
        workers = int(text) if text.strip().isdigit() else 0
        if workers < 1:
            raise DeckError(f"--scheduler {scheduler!r}: local:N needs a whole number N >= 1 of workers")

    def runner(study, varied, ok, batch):
        cluster = None
        if workers:
            # Dask's nannies set MALLOC_TRIM_THRESHOLD_ in their workers, which fixes glibc's
            # mmap threshold at 128 KiB: every batch-sized temporary is then mapped and
            # unmapped afresh, and the solver runs 4x slower.  Our workers go without it.
            environ = {k: v for k, v in dask.config.get("distributed.nanny.pre-spawn-environ").items()
                       if k != "MALLOC_TRIM_THRESHOLD_"}
            with dask.config.set({"distributed.nanny.pre-spawn-environ": environ}), _workers_ignore_ctrl_c():
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout=5)
            except (OSError, TimeoutError, ValueError) as exc:
                raise DeckError(f"--scheduler {scheduler!r}: cannot reach a Dask scheduler there "
                                f"({type(exc).__name__}); give an address like tcp://host:8786 "
                                "or local:N") from None
        futures = []
        try:
            threads = max(sum(client.nthreads().values()), 1)
            size = max(1, min(batch, math.ceil(len(ok) / (2 * threads))))
            parts = [ok[k:k + size] for k in range(0, len(ok), size)]
            futures.append(client.scatter(study, broadcast=True))
            futures += [client.submit(_run_values, futures[0], {k: c[idx] for k, c in varied.items()},
                                      pure=False) for idx in parts]
            for idx, future in zip(parts, futures[1:]):
                yield idx, future.result()
        finally:
            # let go of the scattered study and what is left before the workers go: removing a
            # worker that holds scattered data the client still wants is logged as an error
            client.cancel(futures)
            client.close()
            if cluster is not None:
                cluster.close()

    return runner


@contextlib.contextmanager
def _workers_ignore_ctrl_c():
    """Start worker processes with Ctrl-C ignored (they inherit it): on a terminal Ctrl-C
    reaches the whole process group, and only this process should answer it, with one
    line, closing the cluster; the workers would each print a traceback.  A Ctrl-C while
    the local cluster starts (a few seconds) is therefore lost: the next one is answered.
    (Blocking it instead keeps it pending, but the workers then take it.)"""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def sweep_csv(result: SweepResult, rows: int = 20_000) -> Iterator[str]:
    """The CSV in pieces of `rows` runs, one row per run in run order: run, the varied inputs
    by name, status (``ok`` or ``invalid: reason``), then the outputs (empty where a run is
    invalid or a quantity undefined, e.g. no separation before the stop time)."""
    names, keys = list(result.inputs), list(result.outputs)
    yield ",".join(["run", *names, "status", *keys]) + "\n"
    blank = ",".join([""] * len(keys))
    for a in range(0, len(result), rows):
        b = min(a + rows, len(result))
        ins = [[repr(v) for v in result.inputs[name][a:b].tolist()] for name in names]
        outs = [["" if math.isnan(v) else repr(v) for v in result.outputs[key][a:b].tolist()]
                for key in keys]
        lines = []
        for i, *cells in zip(range(a, b), *ins, *outs):
            inputs, outputs = cells[:len(names)], cells[len(names):]
            reason = result.invalid.get(i)
            if reason is None:
                lines.append(",".join([str(i), *inputs, "ok", *outputs]))
            else:
                status = '"invalid: ' + reason.replace('"', "'") + '"'
                lines.append(",".join([str(i), *inputs, status, blank]))
        yield "\n".join(lines) + "\n"


def require_pyarrow():
    """pyarrow and pyarrow.parquet; a one-line error naming the extra if it is not installed."""
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError:
        raise DeckError("--parquet needs pyarrow: pip install 'crash-sandbox[parquet]'") from None
    return pyarrow, pyarrow.parquet


def sweep_parquet(result: SweepResult) -> bytes:
    """The table of `sweep_csv` as Parquet (pyarrow, the optional extra ``parquet``): run
    (int64), the varied inputs and the outputs (float64; null where the CSV is empty) and
    status (strings, dictionary-encoded), in the same columns and order."""
    pa, pq = require_pyarrow()
    n = len(result)
    labels = ["ok", *("invalid: " + reason.replace('"', "'") for reason in result.invalid.values())]
    codes = np.zeros(n, dtype=np.int32)
    codes[list(result.invalid)] = np.arange(1, len(labels), dtype=np.int32)
    status = pa.DictionaryArray.from_arrays(pa.array(codes), pa.array(labels, type=pa.string()))
    columns = {"run": pa.array(np.arange(n, dtype=np.int64)),
               **{name: pa.array(result.inputs[name]) for name in result.inputs},
               "status": status,
               **{key: pa.array(result.outputs[key], mask=np.isnan(result.outputs[key])) for key in result.outputs}}
    sink = pa.BufferOutputStream()
    pq.write_table(pa.table(columns), sink)
    return sink.getvalue().to_pybytes()


def summary_text(result: SweepResult, seconds: float) -> str:
    """How many runs, how fast, and the range of each output over the valid runs."""
    ok = len(result) - len(result.invalid)
    rate = f", {ok / seconds:.4g} runs/s" if seconds > 0 and ok else ""
    width = max(36, *(len(key) for key in result.outputs))
    lines = [f"{len(result)} runs ({ok} ok, {len(result.invalid)} invalid) in {seconds:.3g} s{rate}",
             f"varied: {', '.join(result.inputs)}", "",
             f"{'output':>{width}} {'min':>12} {'mean':>12} {'max':>12} {'undefined':>9}"]
    valid = np.ones(len(result), dtype=bool)
    valid[list(result.invalid)] = False
    for key in result.outputs:
        v = result.outputs[key][valid]
        finite = v[np.isfinite(v)]
        cells = [f"{x:>12.5g}" for x in (finite.min(), finite.mean(), finite.max())] if len(finite) \
            else [f"{'':>12}"] * 3
        lines.append(f"{key:>{width}} {' '.join(cells)} {len(v) - len(finite):>9}")
    return "\n".join(lines) + "\n"


def terminal_progress(stream=None) -> Callable[[int, int], None] | None:
    """A progress bar (tqdm) on stderr if it is a terminal, else None (no output at all)."""
    stream = stream or sys.stderr
    if not stream.isatty():
        return None
    from tqdm import tqdm

    bar = None

    def show(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(total=total, unit="runs", file=stream, dynamic_ncols=True, smoothing=0.1)
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return show
