"""The sandbox's animation (`sandbox.render.scene.ScenePainter`) read back: a header that
holds any number of bodies, an event ticker that names them, a colour and a label for
each body where it is, and the compartment pushed in by a crushed side."""

import numpy as np
import pytest
from shapely.geometry import Polygon, box

from sandbox.io.load import load_scene
from sandbox.render.gif import BODY_COLOURS, indices, palette_surface
from sandbox.render.scene import INDEX, PALETTE, ScenePainter, _dents_at
from sandbox.render.settings import GifSettings
from sandbox.world import Scene, simulate
from tests.helpers import ROOT

SETTINGS = GifSettings(width=640, height=480, fps=50.0, speed=0.5)
NAMES = [f"car{k:02d}" for k in range(10)]


def _ten_cars():
    """Ten parked cars in two rows and a pole; the first rolls at 30 mph for 0.2 s."""
    cars = "".join(f'[[vehicle]]\nname = "{name}"\nweight = 3000\nlength = 180\nwidth = 70\n'
                   f'position = [{k * 200.0}, {(k % 2) * 90.0}]\nspeed = {30 if k == 0 else 0}\n'
                   for k, name in enumerate(NAMES))
    return Scene.from_toml('title = "ten cars"\n[run]\nstop = 0.2\n[[barrier]]\nkind = "pole"\n'
                           'center = [600.0, 200.0]\nradius = 8.0\n' + cars)


@pytest.fixture(scope="module")
def ten():
    return ScenePainter(simulate(_ten_cars()), 0, SETTINGS)


@pytest.fixture(scope="module")
def chain():
    return ScenePainter(simulate(load_scene(ROOT / "scenarios" / "sandbox" / "chain.toml")), 0, SETTINGS)


def _frame(painter, t):
    surface = palette_surface(painter.settings, painter.palette)
    painter.draw(surface, t)
    return indices(surface)


def test_the_header_wraps_for_ten_vehicles_and_the_drawing_starts_below_it(ten):
    """The user's report: with 10 cars the header was cut after the third."""
    lines = ten.header.lines(ten.readouts(0.0, 0, _dents_at(ten.result, 0, 0)))
    text = "\n".join(lines)
    assert all(f"{name}  " in text or f"{name} " in text for name in NAMES)
    assert all(ten.font.size(line)[0] <= SETTINGS.width - 16 for line in lines)
    assert len(lines) >= 4
    assert ten.view.top >= 4 + len(lines) * ten.font.get_linesize()
    frame = _frame(ten, 0.0)
    rows = np.nonzero((frame == INDEX["text"]).any(axis=1))[0]
    assert rows.max() > (len(lines) - 1) * ten.font.get_linesize()  # the last header line is drawn
    car_pixels = np.isin(frame, [INDEX[f"vehicle_{k}_fill"] for k in range(10)])
    assert not car_pixels[:ten.view.top].any()  # no car under the header


def test_every_vehicle_has_its_own_colour_and_a_label_beside_it(ten):
    """Ten distinct edge colours drawn, and each car's name in its colour just above it."""
    frame = _frame(ten, 0.0)
    r = ten.record
    for k, v in enumerate(ten.scene.vehicles):
        ink = INDEX[f"vehicle_{k}"]
        ys, xs = np.nonzero(frame == INDEX[f"vehicle_{k}_fill"])
        assert len(xs) > 200, v.name
        y0, x0, x1 = ys.min(), xs.min(), xs.max()
        above = frame[max(y0 - 4 - ten.font.get_linesize(), 0):y0 - 3, x0:x1 + 1]
        below = frame[ys.max() + 4:ys.max() + 4 + ten.font.get_linesize(), x0:x1 + 1]
        assert (above == ink).sum() + (below == ink).sum() > 20, v.name  # its label's letters
        centre = ten.view.screen((r[f"{v.name}.x"][0], r[f"{v.name}.y"][0]))[0]
        assert x0 <= centre[0] <= x1
    assert len({PALETTE[f"vehicle_{k}"] for k in range(20)}) == 20 == len(BODY_COLOURS)


def test_a_label_follows_its_body(chain):
    """The first car, rolling into the second: its label's pixels move with it."""
    def label_x(frame):
        ink = INDEX["vehicle_0"]
        ys, _ = np.nonzero(frame == INDEX["vehicle_0_fill"])
        box = frame[:ys.min() - 3]
        return np.nonzero(box == ink)[1].mean()
    r = chain.record
    t1 = 0.08  # before it touches the second (0.093 s): the same outline, moved
    k = chain.step(t1)
    moved = (r["first.x"][k] - r["first.x"][0]) * chain.view.scale  # [px]
    assert moved > 20
    assert label_x(_frame(chain, t1)) - label_x(_frame(chain, 0.0)) == pytest.approx(moved, abs=3)


def test_the_ticker_names_the_bodies_of_each_event(chain):
    """The user's report: "res1 4.924" -- an event without its bodies."""
    run = chain.run
    shown = [(t, code, bodies) for t, code, bodies in run.events if code != "max crush"]
    assert len(chain.ticker) == len(shown) >= 2
    for line, (t, code, bodies) in zip(chain.ticker, shown):
        assert code in line and f"{t:.3f} s" in line
        for body in bodies:
            assert body in line
    assert any("first" in line and "second" in line for line in chain.ticker)
    assert any("third" in line and "second" in line for line in chain.ticker)
    frame = _frame(chain, chain.t_end)
    assert (frame[:chain.view.top] == INDEX["event"]).sum() > 50


def test_a_side_crushed_past_the_compartment_pushes_it_in():
    """The T-bone's driver sits 18 in right of the struck car's CG, the compartment's right
    limit 12 in further: 6 in inside the side (half width 36 in).  A right side crushed
    10 in along its length leaves the side at 26 in, so the compartment's right edge
    moves from 30 in to 26 in; the car's outline and the compartment share that edge."""
    painter = ScenePainter(simulate(load_scene(ROOT / "scenarios" / "sandbox" / "t_bone.toml")
                                    .with_run(stop=0.001)), 0, SETTINGS)
    dents = _dents_at(painter.result, 0, 0)
    assert all(not d.any() for d in dents[0].values())
    outlines, rooms = painter.shapes(dents)
    assert rooms[0][:, 1].max() == pytest.approx(30.0)  # undented: the limits as given
    crushed = {0: {**dents[0], 1: np.full(len(dents[0][1]), 10.0)}, 1: dents[1]}
    outlines, rooms = painter.shapes(crushed)
    assert Polygon(outlines[0]).intersection(box(-10.0, -100.0, 20.0, 100.0)).bounds[3] == pytest.approx(26.0)
    assert rooms[0][:, 1].max() == pytest.approx(26.0)
    assert rooms[0][:, 1].min() == pytest.approx(18.0 - 30.0)  # the far wall stays
    assert rooms[0][:, 0].min() == pytest.approx(-10.0) and rooms[0][:, 0].max() == pytest.approx(20.0)


def test_the_t_bone_draws_the_intruded_compartment_inside_the_crushed_car():
    """The real run: the struck car's side is crushed more than the 6 in between it and
    the driver's compartment, so the compartment drawn is pushed in, and lies inside the
    car's drawn outline."""
    painter = ScenePainter(simulate(load_scene(ROOT / "scenarios" / "sandbox" / "t_bone.toml")
                                    .with_run(stop=0.3)), 0, SETTINGS)
    k = len(painter.record["t"]) - 1
    dents = _dents_at(painter.result, 0, k)
    assert dents[0][1].max() > 10.0  # the struck car's right side
    outlines, rooms = painter.shapes(dents)
    assert rooms[0][:, 1].max() < 30.0 - 1.0
    assert Polygon(outlines[0]).buffer(1e-6).contains(Polygon(rooms[0]))
    frame = _frame(painter, painter.t_end)
    assert (frame == INDEX["wall"]).sum() > 20  # drawn
