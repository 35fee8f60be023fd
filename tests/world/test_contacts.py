"""The open sandbox's contacts beyond the report's configuration, against closed forms.

Every expected number is worked out here from the mechanics (an energy balance over the
geometry of the swept area, by quadrature; momentum and restitution), not taken from the
sandbox: a pole and a wall on the report's law, a per-width face into a pole, no
pass-through at any speed, restitution into a wall and between two cars, the crush
profile of a full-width and an offset impact, one collision per pulse, rest against a
wall, and the dissipation of the tangential laws.
"""

import math

import numpy as np
import pytest
from scipy import integrate, optimize

from sandbox.world import Scene, simulate
from tests.world.test_closed_forms import MASS, MPH, WEIGHT


def car(name="car", *, speed=30.0, face="{ stiffness = 4000, limit = 1e9 }", x=0.0, y=0.0, heading=0.0,
        weight=WEIGHT, length=190.0, width=78.0, extra="", tires='{ law = "none" }', lateral=0.0) -> str:
    """A vehicle's table: every face on `face` (None: the report's production faces)."""
    faces = "".join(f"crush.{f} = {face}\n" for f in ("front", "rear", "left", "right")) if face else ""
    return f"""
[[vehicle]]
name = "{name}"
weight = {weight}
length = {length}
width = {width}
position = [{x}, {y}]
heading = {heading}
speed = {speed}
lateral_speed = {lateral}
{faces}tires = {tires}
{extra}
"""


def scene(body: str, *, dt=1e-4, stop=0.3, contact="") -> Scene:
    return Scene.from_toml(f"[run]\ndt = {dt}\nstop = {stop}\nprint_period = {dt}\n{body}\n{contact}")


def wall(x: float, y0=-1000.0, y1=1000.0) -> str:
    return f'[[barrier]]\nkind = "wall"\nstart = [{x}, {y0}]\nend = [{x}, {y1}]\n'


def pole(x: float, r: float, y=0.0) -> str:
    return f'[[barrier]]\nkind = "pole"\ncenter = [{x}, {y}]\nradius = {r}\n'


def pole_mean_depth(c: float, r: float) -> float:
    """Mean depth over its footprint of a pole of radius r whose centre is c past the face
    line: the mean of c + sqrt(r^2 - s^2) over |s| < sqrt(r^2 - c^2) for c < 0, over |s| < r
    once the centre is in (the strips it crossed stay crushed to its far side)."""
    half = r if c >= 0.0 else math.sqrt(max(r * r - c * c, 0.0))
    if half == 0.0:
        return 0.0
    return integrate.quad(lambda s: c + math.sqrt(r * r - s * s), -half, half)[0] / (2 * half)


def report_pole_case(k=4000.0, r=6.0, v=30.0 * MPH):
    """The report's linear face (k) into a pole of radius r at v: the closed form's pole
    centre past the face at the stop and the footprint's mean depth there, and the
    sandbox's (contact summary, how far its pole centre went past the face)."""
    result = simulate(scene(car() + pole(95.0 + r + 10.0, r)))
    (contact,) = result.summary_dict()["contacts"]

    def energy(c):
        return k * integrate.quad(lambda x: pole_mean_depth(x, r), -r, c, limit=200, points=[0.0])[0]

    c_end = optimize.brentq(lambda c: energy(c) - 0.5 * MASS * v * v, 0.0, 60.0, xtol=1e-10)
    past = result.runs[0].record["car.x"].max() + 95.0 - (95.0 + r + 10.0)
    return c_end, pole_mean_depth(c_end, r), contact, past


def test_report_face_into_a_pole_and_a_wall():
    """The report's linear face (k) acts on the mean crush over the strips the pole has
    crushed: m v^2/2 = k int mean(c) dc, with mean(c) the footprint's mean depth as the pole
    goes in -- within 0.25 % of the wall's v sqrt(m/k) for a 12 in pole, the difference
    being the pole's shallow start (the mean reaches pi r / 4 while the centre comes to the
    face: the pole has swept more than the mean shows).  The pole's depth past the face is
    where that balance closes."""
    k, v = 4000.0, 30.0 * MPH
    on_wall = simulate(scene(car() + wall(105.0))).summary_dict()["contacts"][0]
    assert on_wall["max_crush_in"] == pytest.approx(v * math.sqrt(MASS / k), rel=2e-4)
    c_end, expected, contact, past = report_pole_case(k, 6.0, v)
    assert contact["max_crush_in"] == pytest.approx(expected, rel=5e-4)
    assert contact["max_crush_in"] == pytest.approx(v * math.sqrt(MASS / k), rel=5e-3)
    assert past == pytest.approx(c_end, rel=1e-3)  # the pole's centre past the face


def test_the_first_step_of_a_contact_loads_along_its_law():
    """A stiff face (4e6 lb/in) reaching a wall after 20 in of travel: on the contact's first
    step its crush grew from nothing, so it takes the law's force k C -- no cap from a mean
    crush rate taken over the steps before the contact existed."""
    h = simulate(scene(car(face="{ stiffness = 4e6, limit = 1e9 }") + wall(115.0))).runs[0].contacts[0]["history"]
    assert h["force"][0] == pytest.approx(4e6 * h["crush"][0], rel=1e-9) and h["mode"][0] == 1


@pytest.mark.parametrize("strips", [20, 7])
def test_per_width_face_into_a_pole_balances_the_swept_area(strips):
    """A per-width linear face (Campbell: B per width, linear in the total deformation) into a
    pole: each strip of the face pushed to depth d(s) = c + sqrt(r^2 - s^2) has taken up
    B d(s)^2 / 2 per width, and the pole stops where B/2 int d(s)^2 ds = m v^2 / 2 -- the
    same for any number of strips, the strips' area being exact."""
    b, r, v = 300.0, 6.0, 30.0 * MPH
    body = car(face="{ A = 200, B = 300 }", extra=f"crush.strips = {strips}") + pole(95.0 + r + 5.0, r)
    result = simulate(scene(body))
    x = result.runs[0].record["car.x"]

    def energy(c):
        half = r if c >= 0.0 else math.sqrt(max(r * r - c * c, 0.0))
        return 0.5 * b * integrate.quad(lambda s: (c + math.sqrt(r * r - s * s)) ** 2, -half, half)[0]

    c_end = optimize.brentq(lambda c: energy(c) - 0.5 * MASS * v * v, -r + 1e-9, 80.0, xtol=1e-10)
    assert x.max() + 95.0 - (95.0 + r + 5.0) == pytest.approx(c_end, rel=2e-3)
    # the deepest strip: the pole's depth averaged over the strip's part it covers
    width = 78.0 / strips
    deepest = 0.0
    for k in range(strips):
        lo, hi = max(k * width - 39.0, -r), min((k + 1) * width - 39.0, r)
        if hi > lo:
            deepest = max(deepest, c_end + integrate.quad(lambda s: math.sqrt(r * r - s * s), lo, hi)[0] / (hi - lo))
    damage = result.summary_dict()["vehicles"]["car"]
    assert damage["max_crush_in"]["front"] == pytest.approx(deepest, rel=2e-3)


@pytest.mark.parametrize("case", ["wall at 150 mph", "pole at 100 mph sideways", "pole at 200 mph"])
def test_nothing_passes_a_barrier(case):
    """Past a face's crushable depth the structure bottoms out: the car stops with its CG on
    its own side, and says so."""
    if case == "wall at 150 mph":
        body, dt = car(speed=150.0, face="{ stiffness = 4000, limit = 120000 }") + wall(100.0), 2e-4
        reach = lambda r: 100.0 - r["car.x"].max()  # noqa: E731
    elif case == "pole at 200 mph":
        body, dt = car(speed=200.0, face="{ stiffness = 4000, limit = 120000 }") + pole(110.0, 6.0), 1e-4
        reach = lambda r: 104.0 - r["car.x"].max()  # noqa: E731
    else:
        body = car(speed=0.0, lateral=100.0, face="{ stiffness = 4000, limit = 60000 }") + pole(0.0, 6.0, y=50.0)
        dt = 2e-4
        reach = lambda r: 44.0 - r["car.y"].max()  # noqa: E731
    result = simulate(scene(body, dt=dt, stop=0.5))
    summary = result.summary_dict()
    assert reach(result.runs[0].record) > 5.0
    assert any(e["code"] == "bottomed out" for e in summary["events"])
    assert any("bottomed out" in w for w in summary["warnings"])
    assert abs(summary["severity"]["energy_audit"]["residual_fraction"]) < 0.01


def test_two_fronts_bottom_out_together():
    """Two like cars head-on at 80 mph each: the two fronts share the crush equally and reach
    their crushable depth on the same strips; each face says it bottomed out, and the cars'
    CGs stay apart."""
    face = "{ stiffness = 4000, limit = 120000 }"
    body = car("one", speed=80.0, face=face) + car("two", speed=80.0, x=200.0, heading=180.0, face=face)
    result = simulate(scene(body, stop=0.2))
    bottomed = {e["bodies"][0] for e in result.summary_dict()["events"] if e["code"] == "bottomed out"}
    assert bottomed == {"one", "two"}
    r = result.runs[0].record
    assert (r["two.x"] - r["one.x"]).min() > 0.0


@pytest.mark.parametrize("face", ["{ stiffness = 4000, limit = 1e9, restitution = 0.3 }",
                                  "{ stiffness = 4000, limit = 30000, restitution = 0.3 }",
                                  "{ curve = [[0, 0], [2, 30000], [10, 45000], [30, 50000]], restitution = 0.3 }",
                                  "{ A = 300, B = 90, restitution = 0.3 }"])
def test_restitution_against_a_wall(face):
    """Any face of restitution e into a rigid wall leaves at e times its speed (the energy
    rule: unloading returns e^2 of what the face took up); a linear face keeps the residual
    crush C_max (1 - e^2)."""
    e, v = 0.3, 30.0 * MPH
    result = simulate(scene(car(face=face) + wall(105.0), stop=0.4))
    r = result.runs[0].record
    assert r["car.vx"][-1] == pytest.approx(-e * v, rel=0.01)
    summary = result.summary_dict()
    (collision,) = summary["severity"]["collisions"]
    assert collision["delta_v_mph"]["car"]["longitudinal"] == pytest.approx(-(1 + e) * 30.0, rel=0.01)
    assert collision["end_s"] is not None
    if "limit = 1e9" in face:
        front = summary["vehicles"]["car"]
        assert front["residual_crush_in"]["front"] == pytest.approx(front["max_crush_in"]["front"] * (1 - e * e),
                                                                    rel=2e-3)


@pytest.mark.parametrize("e1, e2", [(0.2, 0.2), (0.0, 0.5)])
def test_restitution_of_two_cars_head_on(e1, e2):
    """Two linear faces in series (k1, k2), restitution e1, e2: unloading returns e1^2 W1 +
    e2^2 W2 of W = W1 + W2, W_i = F^2 / 2 k_i, so e^2 = (e1^2 / k1 + e2^2 / k2) / (1/k1 +
    1/k2); each car's delta-V is (1 + e) m_other v_rel / (m1 + m2)."""
    k1, k2, w1, w2 = 4000.0, 6000.0, 3000.0, 4500.0
    body = (car("one", speed=30.0, weight=w1, face=f"{{ stiffness = {k1}, limit = 1e9, restitution = {e1} }}")
            + car("two", speed=20.0, x=300.0, heading=180.0, weight=w2,
                  face=f"{{ stiffness = {k2}, limit = 1e9, restitution = {e2} }}"))
    summary = simulate(scene(body, stop=0.5)).summary_dict()
    e = math.sqrt((e1 ** 2 / k1 + e2 ** 2 / k2) / (1 / k1 + 1 / k2))
    (collision,) = summary["severity"]["collisions"]
    for name, other in (("one", w2), ("two", w1)):
        expected = (1 + e) * other * 50.0 / (w1 + w2)
        assert collision["delta_v_mph"][name]["magnitude"] == pytest.approx(expected, rel=0.01)


def test_the_crush_profile_under_a_full_width_wall_and_an_offset_one():
    """Square into a wall the whole front: C1..C6 all the crush, over the full width; into a
    wall across 40 % of the front (the car's left 40 %): the damage is that 40 %, centred
    0.3 w left of the front's centre (towards C1), nothing outside it."""
    full = simulate(scene(car(speed=20.0) + wall(100.0))).summary_dict()["vehicles"]["car"]
    depth = full["max_crush_in"]["front"]
    assert full["crush_profile_in"]["front"] == pytest.approx([depth] * 6, rel=1e-9)
    assert full["damage_width_in"]["front"] == pytest.approx(78.0)
    assert full["damage_offset_in"]["front"] == pytest.approx(0.0, abs=1e-9)
    left = -39.0 + 0.4 * 78.0  # the wall covers y < left (the car's left is -y)
    # an offset impact turns a car, not this one; 21 strips put the wall's end inside a strip
    steady = car(speed=20.0, extra="yaw_inertia = 1e9\ncrush.strips = 21")
    result = simulate(scene(steady + wall(100.0, -1000.0, left)))
    offset = result.summary_dict()["vehicles"]["car"]
    assert offset["damage_width_in"]["front"] == pytest.approx(0.4 * 78.0, rel=1e-4)
    assert offset["damage_offset_in"]["front"] == pytest.approx(-0.3 * 78.0, rel=1e-4)
    profile = offset["crush_profile_in"]["front"]
    assert max(profile) - min(profile) < 0.02 * max(profile)  # level across the damage
    residual = result.runs[0].damage[0]["front"].residual
    starts = np.arange(21) * 78.0 / 21
    assert (residual[starts > 0.4 * 78.0] == 0.0).all() and (residual[starts < 0.4 * 78.0] > 0.0).all()


@pytest.mark.parametrize("side, sign", [("right", 1.0), ("left", -1.0)])
def test_a_side_profile_runs_from_rear_to_front(side, sign):
    """C1..C6 of a side run from its rear end to its front (NASS, CISS): a car sliding
    sideways into a wall, turned 4 deg so that its front meets the wall first (and kept so),
    is crushed deeper towards C6; into a pole 50 in ahead of its CG, the damage is centred
    50 in ahead of the side's centre (towards C6)."""
    turned = car(speed=0.0, lateral=sign * 10.0, heading=sign * 4.0, face="{ stiffness = 1500, limit = 1e9 }",
                 extra="yaw_inertia = 1e9")  # held from turning flat against the wall
    along_x = f'[[barrier]]\nkind = "wall"\nstart = [-500.0, {sign * 50.0}]\nend = [500.0, {sign * 50.0}]\n'
    damage = simulate(scene(turned + along_x, stop=0.2)).summary_dict()["vehicles"]["car"]
    profile = damage["crush_profile_in"][side]
    assert np.all(np.diff(profile) > 0.0), profile
    square = car(speed=0.0, lateral=sign * 20.0, face="{ stiffness = 1500, limit = 1e9 }")
    damage = simulate(scene(square + pole(50.0, 6.0, sign * 50.0), stop=0.2)).summary_dict()["vehicles"]["car"]
    assert damage["damage_offset_in"][side] == pytest.approx(50.0, abs=1.0)


def test_one_collision_per_pulse_then_pushing():
    """A car at 40 mph into a stopped, braked one, unbraked itself: the impact (plastic) ends
    at the common velocity, delta-V m2 v / (m1 + m2) for the first car; it then pushes the
    other -- a collision of its own -- until both stop, at rest against each other."""
    w1, w2 = 3800.0, 3200.0
    body = (car("first", speed=40.0, weight=w1, face="{ stiffness = 4000, limit = 120000 }",
                tires='{ law = "friction_circle", mu = 0.8, braking = 0.0 }')
            + car("second", speed=0.0, x=250.0, weight=w2, face="{ stiffness = 4000, limit = 120000 }",
                  tires='{ law = "friction_circle", mu = 0.8, braking = 0.6 }'))
    result = simulate(scene(body, dt=5e-4, stop=6.0))
    summary = result.summary_dict()
    first, *after = summary["severity"]["collisions"]
    assert first["delta_v_mph"]["first"]["magnitude"] == pytest.approx(w2 * 40.0 / (w1 + w2), rel=0.02)
    assert first["delta_v_mph"]["second"]["magnitude"] == pytest.approx(w1 * 40.0 / (w1 + w2), rel=0.02)
    assert after, "the first car goes on pushing"
    assert first["kind"] == "impact" and after[0]["kind"] == "push" and after[0]["start_s"] == first["end_s"]
    assert first["start_s"] < summary["contacts"][0]["max_crush_s"] <= first["end_s"]
    assert [e["code"] for e in summary["events"]].count("max crush") == 1, "a push has no crush peak of its own"
    assert summary["vehicles"]["first"]["delta_v_mph"]["magnitude"] == pytest.approx(
        first["delta_v_mph"]["first"]["magnitude"], rel=0.02)
    assert summary["status"] == 1 and all(v["at_rest"] for v in summary["vehicles"].values())


def test_a_car_braking_against_a_wall_comes_to_rest():
    """Pressed against a wall by nothing but its own braking to a stop, a car is at rest."""
    body = car(speed=8.0, tires='{ law = "friction_circle", mu = 0.8, braking = 1.0 }') + wall(100.0)
    summary = simulate(scene(body, dt=5e-4, stop=5.0)).summary_dict()
    assert summary["status"] == 1 and summary["vehicles"]["car"]["at_rest"]
    assert summary["end_s"] < 1.0


@pytest.mark.parametrize("law", ["friction = 0.6", "side_stiffness = 6000\nside_limit = 120000"])
def test_a_spinning_car_grazing_a_wall_gains_no_energy(law):
    """A car at 40 mph, spinning at 200 deg/s, grazing a wall: the tangential law only takes
    energy, and the car leaves slower than it came."""
    along_x = '[[barrier]]\nkind = "wall"\nstart = [-500.0, 120.0]\nend = [1500.0, 120.0]\n'
    body = car(speed=40.0, heading=20.0, tires='{ law = "none" }', extra="yaw_rate = 200",
               face="{ stiffness = 4000, limit = 60000 }") + along_x
    result = simulate(scene(body, dt=5e-4, stop=1.5, contact=f"[contact]\n{law}"))
    audit = result.summary_dict()["severity"]["energy_audit"]
    assert audit["tangential_ft_lb"] >= 0.0 and audit["crush_ft_lb"] >= 0.0
    assert audit["final_kinetic_ft_lb"] < audit["initial_kinetic_ft_lb"]
    assert abs(audit["residual_fraction"]) < 0.01


def test_narrow_strips_against_wide_ones_all_take_the_crush():
    """A car's front (20 strips of 3.9 in) square into the middle of a stopped car's side
    (20 strips of 9.5 in), both faces the report's linear law k: the faces are springs in
    series (k / 2), so each face's crush is half of v sqrt(m_eff / (k / 2)) with m_eff = m / 2,
    i.e. v sqrt(m / k) / 2, the same across the front.  Each side strip passed its crush to
    one front strip only: the front's profile was [16.3, 6.8, 6.2, 5.7, 0, 5.8] in a T-bone."""
    k, v = 4000.0, 30.0 * MPH
    result = simulate(scene(car("striking", x=-200.0) + car("struck", speed=0.0, heading=90.0, x=0.0),
                            stop=0.2))
    vehicles = result.summary_dict()["vehicles"]
    expected = v * math.sqrt(MASS / k) / 2
    front = vehicles["striking"]["crush_profile_in"]["front"]
    side = vehicles["struck"]["crush_profile_in"]["right"]
    assert front == pytest.approx([expected] * 6, rel=0.01)
    assert side[1:5] == pytest.approx([expected] * 4, rel=0.01)


def test_an_occupant_ringing_on_an_undamped_restraint_is_warned():
    """A car into a wall, its occupant on the report's undamped restraint (k = 1000 lb/in):
    a spring-mass without damping keeps the amplitude the impact gave it, so the occupant is
    still far above 5 g a second later -- said in the warnings.  Critically damped
    (c = 2 sqrt(k m)) it is still within 0.3 s of the impact's end: no warning."""
    k, m = 1000.0, 150.0 / 386.4
    warnings = []
    for c in (0.0, 2 * math.sqrt(k * m)):
        body = car(speed=30.0, x=-200.0) + wall(0.0) + (
            '[[occupant]]\nvehicle = "car"\nposition = [0.0, 0.0]\nweight = 150\n'
            f"restraint = {{ stiffness = {k}, limit = 1e6, damping = {c} }}\n"
            "compartment = { rear = 6, front = 18, left = 10, right = 10 }\n")
        warnings.append([w for w in simulate(scene(body, dt=1e-4, stop=1.5)).summary_dict()["warnings"]
                         if "rings" in w])
    assert len(warnings[0]) == 1 and "occupant 'occupant'" in warnings[0][0], warnings
    assert warnings[1] == []
