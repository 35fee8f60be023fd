"""A lumped-mass, nonlinear-spring network (Part II, program RMN12) as validated data.

A deck holds the control data (step, stop time, print interval), the masses
(number, mass, initial displacement and velocity), the springs (number, the
two masses they join, rate, yield force, delay) and any external forces
(constant, like problem 3's ``E(2)=200``, or a time table).  Mass 0 is the
infinitely massive wall.  All input is in one consistent set of units of the
user's choosing, which the program never converts (Part II, Sec. 3).

Decks load from TOML (`SpringDeck.from_toml`) and from the report's own form,
the DATA statements of RMN12 exactly as printed, optionally with lines
``E(J)=value`` (`SpringDeck.from_data`).  Validation happens once, when a
deck is made; a fault raises `DeckError` with a one-line message.

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

from __future__ import annotations

import json
import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from reference.core import DeckError, num, parse_toml, shown, text_value


class StepWarning(UserWarning):
    """The step exceeds a tenth of the shortest natural period (the report's rule of thumb)."""


@dataclass(frozen=True)
class Mass:
    """One mass: its number J >= 1, mass M(J), initial displacement X(J) and velocity V(J)."""

    id: int
    mass: float
    x0: float = 0.0
    v0: float = 0.0


@dataclass(frozen=True)
class NetworkSpring:
    """Spring I of a network, between masses N(I,1) and N(I,2): rate K(I), yield G(I), delay C(I).

    Tension is positive; the deflection is X(N(I,2)) - X(N(I,1)).
    """

    id: int
    i: int
    j: int
    rate: float
    yield_force: float
    delay: float = 0.0


@dataclass(frozen=True)
class Force:
    """An external force on mass `mass`: constant `value`, or a table `value` at `time`
    interpolated linearly and held at its end values."""

    mass: int
    value: tuple[float, ...]
    time: tuple[float, ...] = ()

    def at(self, t: float) -> float:
        """The force at time t."""
        if not self.time:
            return self.value[0]
        return float(np.interp(t, self.time, self.value))


@dataclass(frozen=True)
class SpringDeck:
    """A network of masses and springs with its control data (RMN12 lines 40-320)."""

    dt: float
    t_stop: float
    print_every: int
    masses: tuple[Mass, ...]
    springs: tuple[NetworkSpring, ...]
    forces: tuple[Force, ...] = ()
    title: str = ""
    units: str = ""
    """Free text naming the deck's consistent units (the program converts none)."""
    warnings: tuple[str, ...] = field(default=(), compare=False)
    """What validation noticed without refusing the deck (a coarse step)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "masses", tuple(self.masses))
        object.__setattr__(self, "springs", tuple(self.springs))
        object.__setattr__(self, "forces", tuple(self.forces))
        object.__setattr__(self, "warnings", tuple(validate(self)))

    @property
    def n_masses(self) -> int:
        return len(self.masses)

    @property
    def n_springs(self) -> int:
        return len(self.springs)

    @property
    def has_wall(self) -> bool:
        """A spring touches mass 0 (RMN12 260-300); otherwise the network moves freely."""
        return any(0 in (s.i, s.j) for s in self.springs)

    def with_control(self, *, dt=None, t_stop=None, print_every=None, print_period=None) -> SpringDeck:
        """A copy with other control data: the step, the stop time and the print interval, as a
        number of steps (`print_every`, R2) or in time (`print_period`, a multiple of the step)."""
        if print_period is not None:
            if print_every is not None:
                raise DeckError(f"print_period = {num(print_period)} and print_every = {print_every} both set "
                                "the print interval; give one")
            step = self.dt if dt is None else dt
            every = print_period / step if step > 0 else math.nan
            if not (every >= 1 and abs(every - round(every)) <= 1e-9 * every):
                raise DeckError(f"print_period = {num(print_period)} is not a whole number of steps "
                                f"(dt = {num(step)}); valid: multiples of dt")
            print_every = int(round(every))
        return SpringDeck(
            dt=self.dt if dt is None else dt, t_stop=self.t_stop if t_stop is None else t_stop,
            print_every=self.print_every if print_every is None else print_every,
            masses=self.masses, springs=self.springs, forces=self.forces, title=self.title,
            units=self.units)

    # -- the report's form -------------------------------------------------------
    @classmethod
    def from_data(cls, text: str, source: str = "deck", title: str = "") -> SpringDeck:
        """A deck from RMN12's DATA statements, as the report prints them.

        Each line is ``[line number] DATA v1, v2, ...`` or an applied-force
        statement ``[line number] E(J) = value`` (also ``F(J)``; problem 3's
        ``1465 E(2) = 200.``).  The DATA values form one stream, read in
        RMN12's order (line 40: T, T2, R2, J1, I1; line 170: J, M, X, V per
        mass; line 250: I, N(I,1), N(I,2), K, G, C per spring).  A stream one
        value short lacks the last spring's delay, which is then zero (the
        report prints problem 5 so).
        """
        values: list[tuple[float, int]] = []
        forces: list[Force] = []
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line.upper().startswith(("REM", "#")):
                continue
            body = re.sub(r"^\d+\s*", "", line)
            m = re.fullmatch(r"[EF]\s*\(\s*(\d+)\s*\)\s*=\s*(\S+)", body, flags=re.I)
            if m:
                forces.append(Force(int(m.group(1)), (_number(m.group(2), source, lineno),)))
                continue
            m = re.fullmatch(r"DATA\s+(.*)", body, flags=re.I)
            if not m:
                raise DeckError(f"{source} line {lineno}: {line!r} is neither a DATA statement "
                                "nor E(J) = value")
            for item in m.group(1).split(","):
                values.append((_number(item, source, lineno), lineno))
        return cls._from_stream(values, forces, source, title)

    @classmethod
    def _from_stream(cls, values, forces, source, title) -> SpringDeck:
        def take(n, what):
            nonlocal pos
            if pos + n > len(values):
                raise DeckError(f"{source}: the DATA end within {what}; expected "
                                f"5 + 4 J1 + 6 I1 = {needed} values, found {len(values)}")
            chunk = [v for v, _ in values[pos:pos + n]]
            pos += n
            return chunk

        per_line = _values_per_line(values)
        if len(per_line) > 1 and per_line[0][1] < 5:
            raise DeckError(f"{source} line {per_line[0][0]}: the control statement has {per_line[0][1]} "
                            "values; it needs 5 (T, T2, R2, J1, I1)")
        if len(values) < 5:
            raise DeckError(f"{source}: {len(values)} DATA values; the control line needs 5 "
                            "(T, T2, R2, J1, I1)")
        dt, t_stop, every, n_masses, n_springs = (v for v, _ in values[:5])
        for name, v in (("number of masses J1", n_masses), ("number of springs I1", n_springs),
                        ("print interval R2", every)):
            if not float(v).is_integer() or v < 1:
                raise DeckError(f"{source}: {name} = {num(v)} must be a whole number >= 1")
        n_masses, n_springs = int(n_masses), int(n_springs)
        needed = 5 + 4 * n_masses + 6 * n_springs
        _check_statements(per_line, n_masses, n_springs, source)
        if len(values) == needed - 1:
            values = values + [(0.0, values[-1][1])]  # the last delay, omitted
        if len(values) > needed:
            extra_line = values[needed][1]
            raise DeckError(f"{source} line {extra_line}: {len(values)} DATA values, more than "
                            f"5 + 4 J1 + 6 I1 = {needed} for J1 = {n_masses}, I1 = {n_springs}")
        pos = 5
        masses = [take(4, f"mass {k + 1} (J, M(J), X(J), V(J))") for k in range(n_masses)]
        springs = [take(6, f"spring {k + 1} (I, N(I,1), N(I,2), K(I), G(I), C(I))")
                   for k in range(n_springs)]
        for what, rows, width in (("mass", masses, 1), ("spring", springs, 3)):
            for row in rows:
                for v in row[:width]:
                    if not float(v).is_integer():
                        raise DeckError(f"{source}: {what} number {num(v)} is not a whole number")
        return cls(
            dt=dt, t_stop=t_stop, print_every=int(every),
            masses=tuple(Mass(int(j), m, x, v) for j, m, x, v in masses),
            springs=tuple(NetworkSpring(int(i), int(a), int(b), k, g, c) for i, a, b, k, g, c in springs),
            forces=tuple(forces), title=title, units="as given (RMN12 converts none)")

    # -- TOML -------------------------------------------------------------------
    @classmethod
    def from_toml(cls, text: str, source: str = "deck") -> SpringDeck:
        """A deck from TOML: ``title``, ``units``, ``[control]`` (dt, t_stop, print_every),
        ``[[mass]]`` (id, mass, x0, v0), ``[[spring]]`` (id, from, to, rate, yield, delay)
        and ``[[force]]`` (mass, value, and time for a table)."""
        data = parse_toml(text, source)
        known = {"title", "units", "control", "mass", "spring", "force"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise DeckError(f"{source}: unknown key {unknown[0]!r}; valid: {', '.join(sorted(known))}")
        for table in ("mass", "spring", "force"):
            if not isinstance(data.get(table, []), list):
                raise DeckError(f"{source}: {table} must be an array of tables [[{table}]]")
        control = _table(data.get("control"), source, "[control]", {"dt", "t_stop", "print_every"},
                         required={"dt", "t_stop"}, whole={"print_every"})
        masses = [_table(m, source, f"[[mass]] {n + 1}", {"id", "mass", "x0", "v0"},
                         required={"id", "mass"}, whole={"id"}) for n, m in enumerate(data.get("mass", []))]
        springs = [_table(s, source, f"[[spring]] {n + 1}",
                          {"id", "from", "to", "rate", "yield", "delay"},
                          required={"id", "from", "to", "rate", "yield"}, whole={"id", "from", "to"})
                   for n, s in enumerate(data.get("spring", []))]
        forces = [_table(f, source, f"[[force]] {n + 1}", {"mass", "value", "time"},
                         required={"mass", "value"}, whole={"mass"}) for n, f in enumerate(data.get("force", []))]
        return cls(
            dt=control["dt"], t_stop=control["t_stop"], print_every=control.get("print_every", 1),
            masses=tuple(Mass(m["id"], m["mass"], m.get("x0", 0.0), m.get("v0", 0.0)) for m in masses),
            springs=tuple(NetworkSpring(s["id"], s["from"], s["to"], s["rate"], s["yield"], s.get("delay", 0.0))
                          for s in springs),
            forces=tuple(_force(f, source) for f in forces),
            title=text_value(data.get("title", ""), "title", source),
            units=text_value(data.get("units", ""), "units", source))

    def to_toml(self) -> str:
        """The deck as TOML."""
        out = [f"title = {json.dumps(self.title)}", f"units = {json.dumps(self.units)}",
               "", "[control]", f"dt = {self.dt!r}", f"t_stop = {self.t_stop!r}",
               f"print_every = {self.print_every}"]
        for m in self.masses:
            out += ["", "[[mass]]", f"id = {m.id}", f"mass = {m.mass!r}", f"x0 = {m.x0!r}", f"v0 = {m.v0!r}"]
        for s in self.springs:
            out += ["", "[[spring]]", f"id = {s.id}", f"from = {s.i}", f"to = {s.j}",
                    f"rate = {s.rate!r}", f"yield = {s.yield_force!r}", f"delay = {s.delay!r}"]
        for f in self.forces:
            out += ["", "[[force]]", f"mass = {f.mass}"]
            out += ([f"time = {list(f.time)!r}", f"value = {list(f.value)!r}"] if f.time
                    else [f"value = {f.value[0]!r}"])
        return "\n".join(out) + "\n"


def _values_per_line(values: Sequence[tuple[float, int]]) -> list[tuple[int, int]]:
    """(line number, how many DATA values) of each DATA line, in order."""
    out: list[tuple[int, int]] = []
    for _, line in values:
        if out and out[-1][0] == line:
            out[-1] = (line, out[-1][1] + 1)
        else:
            out.append((line, 1))
    return out


def _check_statements(per_line, n_masses: int, n_springs: int, source: str) -> None:
    """Where the DATA lines hold one statement each, as the report prints them, name the
    first line whose statement is short or long (the last spring may omit its delay)."""
    records = ([("the control statement", "T, T2, R2, J1, I1")]
               + [(f"mass {k + 1}", "J, M(J), X(J), V(J)") for k in range(n_masses)]
               + [(f"spring {k + 1}", "I, N(I,1), N(I,2), K(I), G(I), C(I)") for k in range(n_springs)])
    if len(per_line) != len(records):
        return  # several statements on a line: the stream alone tells
    for k, ((line, count), (what, fields)) in enumerate(zip(per_line, records)):
        size = len(fields.split(", "))
        last_delay = k == len(records) - 1 and what.startswith("spring") and count == size - 1
        if count != size and not last_delay:
            raise DeckError(f"{source} line {line}: {what} has {count} values; it needs {size} ({fields})")


def _number(text: str, source: str, lineno: int) -> float:
    try:
        value = float(text.strip())
    except ValueError:
        raise DeckError(f"{source} line {lineno}: {text.strip()!r} is not a number") from None
    return value


def _table(data, source, where, allowed, required, whole=frozenset()) -> dict:
    """A TOML table of a spring deck, its keys and types checked: numbers, and TOML integers
    for the keys in `whole` (numbers of things or of steps)."""
    if not isinstance(data, Mapping):
        raise DeckError(f"{source}: {where} is missing or not a table")
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise DeckError(f"{source}: {where}: unknown key {unknown[0]!r}; valid: {', '.join(sorted(allowed))}")
    missing = sorted(required - set(data))
    if missing:
        raise DeckError(f"{source}: {where}: {missing[0]!r} is missing")
    for key, value in data.items():
        values = value if isinstance(value, list) else [value]
        integer = key in whole
        for v in values:
            if isinstance(v, bool) or not isinstance(v, int if integer else (int, float)):
                raise DeckError(f"{source}: {where}: {key} = {shown(value)} is not a "
                                f"{'whole number (TOML integer)' if integer else 'TOML number'}")
        if isinstance(value, list) and key not in ("value", "time"):
            raise DeckError(f"{source}: {where}: {key} = {shown(value)} is a list; valid: one number")
        if any(not math.isfinite(float(v)) for v in values):
            raise DeckError(f"{source}: {where}: {key} = {shown(value)} is not a finite number")
    return dict(data)



def _force(f: dict, source: str) -> Force:
    value = f["value"]
    if "time" in f:
        time = f["time"]
        if not isinstance(time, list) or not isinstance(value, list) or len(time) != len(value) or not time:
            raise DeckError(f"{source}: [[force]] on mass {f['mass']}: time and value must be lists "
                            "of the same length")
        return Force(f["mass"], tuple(float(v) for v in value), tuple(float(t) for t in time))
    if isinstance(value, list):
        raise DeckError(f"{source}: [[force]] on mass {f['mass']}: a list of values needs a time list")
    return Force(f["mass"], (float(value),))


MAGNITUDE = 1e15
"""The largest magnitude of a mass, rate, displacement, velocity or delay [deck units]; a
mass is at least 1/MAGNITUDE.  Within these the products the scheme forms stay far from
float64's limits."""
YIELD_MAX = 1e30
"""The largest yield force or applied force [deck units] (1e30: a spring that never yields,
as `reference.frames.crush` writes one)."""


def _check(condition: bool, message: str) -> None:
    if not condition:
        raise DeckError(message)


def validate(deck: SpringDeck) -> list[str]:
    """Check a deck; raise DeckError on the first fault, return warnings (coarse step)."""
    finite = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)  # noqa: E731
    _check(finite(deck.dt) and 0 < deck.dt <= MAGNITUDE,
           f"dt = {deck.dt!r} is out of range; valid range (0, {MAGNITUDE:g}] (deck time unit; the "
           "step T, line 40)")
    _check(finite(deck.t_stop) and deck.dt <= deck.t_stop <= MAGNITUDE,
           f"t_stop = {deck.t_stop!r} is out of range; valid range [dt = {num(deck.dt)}, {MAGNITUDE:g}] "
           "(deck time unit; the stop time T2, line 40)")
    _check(isinstance(deck.print_every, int) and not isinstance(deck.print_every, bool)
           and deck.print_every >= 1,
           f"print_every = {deck.print_every!r} is out of range; valid: a whole number of steps >= 1 "
           "(R2, line 40)")
    _check(len(deck.masses) >= 1, "a network needs at least one mass (J1 >= 1, RMN12 line 40)")
    _check(len(deck.springs) >= 1, "a network needs at least one spring (I1 >= 1, RMN12 line 40)")
    ids = [m.id for m in deck.masses]
    _check(sorted(ids) == list(range(1, len(ids) + 1)),
           f"mass numbers {sorted(ids)} must be 1 to {len(ids)}, each once (0 is the wall; RMN12 160)")
    for m in deck.masses:
        _check(finite(m.mass) and 1 / MAGNITUDE <= m.mass <= MAGNITUDE,
               f"mass {m.id}: mass = {m.mass!r} is out of range; valid range [{1 / MAGNITUDE:g}, "
               f"{MAGNITUDE:g}] (deck units)")
        for name in ("x0", "v0"):
            value = getattr(m, name)
            _check(finite(value) and abs(value) <= MAGNITUDE,
                   f"mass {m.id}: {name} = {value!r} is out of range; valid range [-{MAGNITUDE:g}, "
                   f"{MAGNITUDE:g}] (deck units)")
    sids = [s.id for s in deck.springs]
    _check(sorted(sids) == list(range(1, len(sids) + 1)),
           f"spring numbers {sorted(sids)} must be 1 to {len(sids)}, each once (RMN12 230)")
    valid_masses = f"0 (the wall) and 1-{len(ids)}" if len(ids) > 1 else "0 (the wall) and 1"
    for s in deck.springs:
        for end in (s.i, s.j):
            _check(isinstance(end, int) and 0 <= end <= len(ids),
                   f"spring {s.id}: mass {end!r} does not exist; valid masses are {valid_masses}")
        _check(s.i != s.j, f"spring {s.id}: it joins mass {s.i} to itself")
        _check(finite(s.rate) and 0 < s.rate <= MAGNITUDE,
               f"spring {s.id}: rate = {s.rate!r} is out of range; valid range (0, {MAGNITUDE:g}] "
               "(force per displacement; RMN12 500 divides the yield by it)")
        _check(finite(s.yield_force) and 0 < s.yield_force <= YIELD_MAX,
               f"spring {s.id}: yield = {s.yield_force!r} is out of range; valid range (0, {YIELD_MAX:g}] "
               "(force; a very large value makes it elastic)")
        _check(finite(s.delay) and 0 <= s.delay <= MAGNITUDE,
               f"spring {s.id}: delay = {s.delay!r} is out of range; valid range [0, {MAGNITUDE:g}] "
               "(displacement)")
    for f in deck.forces:
        _check(isinstance(f.mass, int) and 1 <= f.mass <= len(ids),
               f"force on mass {f.mass!r}: no such mass; valid masses are 1-{len(ids)}")
        _check(all(math.isfinite(v) and abs(v) <= YIELD_MAX for v in f.value),
               f"force on mass {f.mass}: a value is out of range; valid range [-{YIELD_MAX:g}, "
               f"{YIELD_MAX:g}] (force)")
        _check(all(math.isfinite(t) and abs(t) <= MAGNITUDE for t in f.time),
               f"force on mass {f.mass}: a time is out of range; valid range [-{MAGNITUDE:g}, "
               f"{MAGNITUDE:g}] (deck time unit)")
        _check(list(f.time) == sorted(f.time), f"force on mass {f.mass}: its times must increase")
    omega = natural_frequencies(deck).max(initial=0.0)
    out = []
    if omega > 0:
        _check(deck.dt * omega < 2.0,
               f"dt = {num(deck.dt)} s is an unstable step for this network; valid range "
               f"(0, {num(2.0 / omega)}) s (the scheme needs dt < 2/w_max, w_max = {num(omega)} rad/s "
               "with every spring engaged)")
        period = 2 * math.pi / omega
        if deck.dt > period / 10:
            out.append(f"dt = {num(deck.dt)} s exceeds a tenth of the shortest natural period "
                       f"{num(period)} s (the report's rule of thumb, Part II Sec. 6); expect large errors")
    for message in out:
        warnings.warn(message, StepWarning, stacklevel=3)
    return out


def stiffness_matrix(deck: SpringDeck, rates: Sequence[float] | None = None) -> np.ndarray:
    """The (J1, J1) stiffness matrix of the springs at their elastic rates."""
    n = deck.n_masses
    K = np.zeros((n + 1, n + 1))
    for s, k in zip(deck.springs, rates if rates is not None else [s.rate for s in deck.springs]):
        K[s.i, s.i] += k
        K[s.j, s.j] += k
        K[s.i, s.j] -= k
        K[s.j, s.i] -= k
    return K[1:, 1:]


def natural_frequencies(deck: SpringDeck) -> np.ndarray:
    """Circular natural frequencies [rad/s] with every spring engaged at its rate."""
    m = np.array([mass.mass for mass in deck.masses])
    scaled = stiffness_matrix(deck) / np.sqrt(np.outer(m, m))
    return np.sqrt(np.clip(np.linalg.eigvalsh(scaled), 0.0, None))
