"""The open sandbox against a real crash test: NHTSA 10146, a 2018 Toyota Camry into the rigid
load-cell barrier at 57.09 km/h (`tests/data/nhtsa_10146.tsv`, its provenance in its header).

The test gives what the model is checked against: the barrier's force on the car (the sum
of its load cells) and the car's acceleration (its rear seat crossmembers), so its delta-V,
its dynamic crush (the acceleration integrated twice from the impact speed), its rebound
and restitution, when the force ends; and the residual crush profile C1..C6 measured after
the test.  Two faces are made from the test and run into a rigid wall: the measured force
against the measured dynamic crush with the measured restitution, and Campbell's A, B
derived from the residual profile (CRASH3, with the usual no-damage speed).
"""

import math

import numpy as np
import pytest

from reference import units
from sandbox.world import Scene, simulate
from tests.helpers import read_tsv

MASS = 1719.0  # kg, test weight
SPEED = 57.09  # km/h
PROFILE = np.array([380.0, 466.0, 511.0, 518.0, 489.0, 370.0])  # mm, C1..C6
DAMAGE_WIDTH = 1260.0  # mm
G0 = units.G_STANDARD * units.M_PER_IN  # m/s^2


def measured():
    """The test's time, barrier force [N] and acceleration [m/s^2] from t = 0, and from them
    its velocity [m/s] and dynamic crush [m] (trapezoid integrals from the impact speed)."""
    t, force, accel = np.array([[row["time_s"], row["barrier_force_N"], row["accel_g"]]
                                for row in read_tsv("nhtsa_10146.tsv")], dtype=float).T
    keep = t >= 0.0
    t, force, accel = t[keep], force[keep], accel[keep] * G0
    dt = np.diff(t)
    v = SPEED / 3.6 + np.concatenate([[0.0], np.cumsum(0.5 * (accel[1:] + accel[:-1]) * dt)])
    x = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)])
    return t, force, v, x


def figures():
    """What the test measured: delta-V and rebound [km/h], restitution, largest dynamic crush
    [m] and when, peak force [N], when the force ends [s] (1 ms mean below 1 % of its peak)."""
    t, force, v, x = measured()
    lowest = int(np.argmin(v))
    peak = int(np.argmax(force))
    smooth = np.convolve(force, np.ones(10) / 10, mode="same")
    end = peak + int(np.argmax(smooth[peak:] < 0.01 * force[peak]))
    return {"delta_v": SPEED - v[lowest] * 3.6, "rebound": -v[lowest] * 3.6, "e": -v[lowest] / (SPEED / 3.6),
            "crush": float(x.max()), "crush_t": float(t[np.argmax(x)]), "peak": float(force[peak]),
            "end": float(t[end])}


def crash(face: str, *, width_m: float = 1.837, dt: float = 1e-4) -> dict:
    """The Camry (SI scene) at 57.09 km/h square into a rigid wall on `face`."""
    scene = Scene.from_toml(f"""
units = "SI"
[run]
dt = {dt}
stop = 0.3
print_period = {dt}
[[vehicle]]
name = "camry"
mass = {MASS}
length = 4.896
width = {width_m}
position = [0.0, 0.0]
speed = {SPEED}
crush.front = {face}
tires = {{ law = "none" }}
[[barrier]]
kind = "wall"
start = [2.448, -5.0]
end = [2.448, 5.0]
""")  # the front at the wall at t = 0, as the test's time
    result = simulate(scene)
    run = result.runs[0]
    (contact,) = run.contacts
    h = contact["history"]
    force = np.zeros(len(run.record["t"]))
    force[h["step"]] = h["force"]
    loaded = np.flatnonzero(force > 0.0)
    return {"summary": result.summary_dict(), "t": run.record["t"],
            "start": float(run.record["t"][loaded[0]]), "end": float(run.record["t"][loaded[-1]] + dt)}


def measured_curve_case() -> tuple[dict, dict]:
    """The test's figures and the sandbox's run on the measured face: the barrier force
    against the dynamic crush up to the largest crush, with the test's restitution."""
    m = figures()
    t, force, _, x = measured()
    upto = int(np.argmax(x)) + 1
    steps = np.unique(np.concatenate([[0], np.arange(1, upto, 5), [upto - 1]]))
    crush, load = x[steps], np.maximum(force[steps], 0.0)
    keep = np.concatenate([[True], np.diff(crush) > 0.0])
    load[0] = 0.0
    load[1] = max(load[1], 1.0)  # the curve's first segment must rise
    points = ", ".join(f"[{c:.6f}, {f:.1f}]" for c, f in zip(crush[keep], load[keep]))
    got = crash(f"{{ curve = [{points}], restitution = {m['e']:.4f}, crushable_depth = 1.5 }}")
    summary = got["summary"]
    # an SI scene's outputs are in km/h, N and m
    return m, {"delta_v": -summary["severity"]["collisions"][0]["delta_v_km_h"]["camry"]["longitudinal"],
               "peak": summary["contacts"][0]["peak_force_n"],
               "crush_t": summary["contacts"][0]["max_crush_s"],
               "crush": summary["vehicles"]["camry"]["max_crush_m"]["front"],
               "end": got["end"]}


def test_the_measured_curve_with_its_restitution():
    """The face: the barrier force against the dynamic crush up to the largest crush, and
    the test's restitution.  Measured: delta-V 66.6 km/h, peak force 731 kN; the sandbox's
    delta-V is (1 + e) v by the restitution rule, its peak the curve's.  The force ends
    earlier than the test's (its unloading is a straight line that returns e^2 of the energy;
    the test's falls steeply, then tails off), and the rigid body stops sooner than the
    crossmembers do, the barrier's force being some 15 % more than the crossmembers' mass
    times acceleration over the crush (the front decelerates first)."""
    m, got = measured_curve_case()
    assert m["delta_v"] == pytest.approx(66.6, abs=0.1) and m["e"] == pytest.approx(0.166, abs=0.001)
    assert got["delta_v"] == pytest.approx(m["delta_v"], rel=0.01)
    assert got["peak"] == pytest.approx(m["peak"], rel=0.01)
    assert got["crush_t"] == pytest.approx(m["crush_t"], rel=0.05)
    assert 0.85 * m["crush"] < got["crush"] < m["crush"]  # the barrier's force over the crossmembers' crush
    assert 0.7 * m["end"] < got["end"] < m["end"]  # a straight unloading line ends sooner


def campbell_case() -> tuple[dict, dict, float, float]:
    """CRASH3's A, B [N/m, N/m^2] from the test's profile, the sandbox's damage on that face,
    and the profile's average C [m]."""
    average = (PROFILE[0] / 2 + PROFILE[1:5].sum() + PROFILE[5] / 2) / 5 / 1000.0  # m, CRASH3's trapezoid
    v, b0, w = SPEED / 3.6, 8.0 / 3.6, DAMAGE_WIDTH / 1000.0
    b1 = (v - b0) / average
    a, b = MASS * b0 * b1 / w, MASS * b1 * b1 / w  # N/m, N/m^2
    got = crash(f"{{ A = {a:.6f}, B = {b:.6f}, crushable_depth = 1.5 }}", width_m=w)
    return {"A": a, "B": b, "w": w}, got, average, v


def test_campbell_coefficients_from_the_profile_give_it_back():
    """CRASH3 from the test: b0 = 8 km/h (no residual crush below), b1 = (v - b0) / C with C
    the profile's average, A = m b0 b1 / w, B = m b1^2 / w over the damaged width w.  On that
    face, the car into the wall leaves the residual crush C = 471.8 mm: the energy
    w (A C + B C^2/2 + A^2/2B) closes on the impact's kinetic energy exactly there."""
    face, got, average, v = campbell_case()
    a, b, w = face["A"], face["B"], face["w"]
    assert average * 1000 == pytest.approx(471.8, abs=0.05)
    damage = got["summary"]["vehicles"]["camry"]
    assert damage["residual_crush_m"]["front"] == pytest.approx(average, rel=2e-3)
    (contact,) = got["summary"]["contacts"]
    assert contact["residual_crush_m"][0] == pytest.approx(average, rel=2e-3)  # the contact's own
    assert damage["crush_profile_m"]["front"] == pytest.approx([damage["residual_crush_m"]["front"]] * 6, rel=1e-9)
    assert damage["max_crush_m"]["front"] == pytest.approx(average + a / b, rel=2e-3)
    energy = w * (a * average + b * average ** 2 / 2 + a * a / (2 * b))
    assert energy == pytest.approx(0.5 * MASS * v * v, rel=1e-9)
    assert math.isfinite(got["end"])
