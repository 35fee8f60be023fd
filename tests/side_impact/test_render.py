"""Off-screen GIF animations and the report-style plots, read back and checked."""

import io

import imageio.v3 as iio
import numpy as np
import pytest

from reference.side_impact import APPENDIX_A, DeckError, simulate
from sandbox.render.side import INDEX, SideImpactScene, frames, gif_bytes
from sandbox.render.plots import side_impact_png
from sandbox.render.settings import GifSettings

SHORT = APPENDIX_A.with_changes({"stop_time": 0.1})
SETTINGS = GifSettings(width=320, height=240, fps=200, speed=0.25)  # 21 frames of 20 ms


@pytest.fixture(scope="module")
def gif():
    data = gif_bytes(simulate(SHORT, record="steps"), 0, SETTINGS)
    return data, iio.imread(data, index=None, extension=".gif", plugin="pillow", mode="P")


def test_gif_frames_duration_and_size(gif):
    data, stack = gif
    assert data[:6] == b"GIF89a"
    assert stack.shape == (21, 240, 320)  # t = 0, 5 ms, ... 100 ms
    meta = iio.immeta(data, index=0, extension=".gif", plugin="pillow")
    assert meta["duration"] == 20 and meta["loop"] == 0


def test_gif_frames_are_the_palette_frames_drawn(gif):
    """Written as palette frames: read back index for index, nothing re-quantised."""
    _, stack = gif
    np.testing.assert_array_equal(stack, frames(simulate(SHORT, record="steps"), 0, SETTINGS))


def _centroid(frame, ink):
    ys, xs = np.nonzero(frame == INDEX[ink])
    return np.array([xs.mean(), ys.mean()]), len(xs)


def test_the_cars_and_the_occupant_move(gif):
    _, stack = gif
    first, last = stack[0], stack[-1]
    for ink in ("striking_fill", "struck_fill", "occupant"):
        assert _centroid(first, ink)[1] > 0 and _centroid(last, ink)[1] > 0, ink
    # the striking car drives up the screen (-Y) into the struck car, which is pushed up too
    assert _centroid(last, "striking_fill")[0][1] < _centroid(first, "striking_fill")[0][1] - 5
    assert _centroid(last, "struck_fill")[0][1] < _centroid(first, "struck_fill")[0][1] - 1
    # the dent: the struck car's filled area shrinks by the crush
    assert _centroid(last, "struck_fill")[1] < _centroid(first, "struck_fill")[1]
    assert (first != last).sum() > 1000


def test_event_label_appears_when_it_happens(gif):
    _, stack = gif
    ink = INDEX["event"]
    has_label = [(f == ink).any() for f in stack]
    # D happens at .078 s: frames up to 75 ms have no label, from 80 ms on they do
    assert not any(has_label[:16]) and all(has_label[16:])


def test_gif_is_deterministic_and_engine_results_animate_alike():
    ref = gif_bytes(simulate(SHORT, record="steps"), 0, SETTINGS)
    assert ref == gif_bytes(simulate(SHORT, record="steps"), 0, SETTINGS)
    assert ref == gif_bytes(simulate(SHORT, method="pymunk-report", record="steps"), 0, SETTINGS)


@pytest.mark.parametrize("kwargs, words", [
    ({"fps": 0}, ["gif_fps = 0 frames/s", "(0, 100000]"]),
    ({"width": 50}, ["gif_width = 50 px", "[160, 4096] px"]),
    ({"speed": -1}, ["gif_speed = -1"]),
    ({"fps": 500, "speed": 1}, ["gif frame duration", "2 ms", "[20, 655350] ms"]),
])
def test_bad_gif_settings(kwargs, words):
    with pytest.raises(DeckError) as info:
        GifSettings(**kwargs)
    for word in words:
        assert word in str(info.value)


def test_plot_is_a_png_with_the_curves():
    r = simulate(APPENDIX_A, record="steps")
    png = side_impact_png([("1200 lb/in", r, 0)], title="Appendix A")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    image = iio.imread(io.BytesIO(png), extension=".png")
    assert image.shape[0] > 600 and image.shape[1] > 600
    # the first curve colour (matplotlib C0, #1f77b4) is drawn
    assert (np.abs(image[..., :3].astype(int) - (31, 119, 180)).sum(axis=-1) < 30).sum() > 200


def test_the_ticker_names_the_bodies_of_each_event():
    """Each event line names the bodies the report's event concerns: OC the occupant (its
    compartment wall), D, S and R the two vehicles (Sec. 4.2)."""
    scene = SideImpactScene(simulate(APPENDIX_A, record="steps"), 0, SETTINGS)
    codes = [code for _, code in scene.events]
    assert {"OC", "D"} <= set(codes)
    for (t, code), line in zip(scene.events, scene.ticker):
        assert line.startswith(f"{t:.3f} s  {code}  ")
        assert line.endswith("occupant" if code == "OC" else "struck car / striking car")


def test_the_struck_side_crushed_past_the_compartment_pushes_it_in():
    """Appendix A: the occupant 22 in left of vehicle 1's CG, the compartment's right limit
    48 in from it (y = 26 in), the side at y = 39 in: 13 in between.  A dent of 10 in
    leaves the compartment as given; one of 20 in at the occupant's station moves its
    right edge to 39 - 20 = 19 in (the dent's flat part, +-39 in about x = 12 in, spans the
    compartment, x = 0 .. 24 in)."""
    scene = SideImpactScene(simulate(SHORT, record="steps"), 0, SETTINGS)
    for crush, edge in ((0.0, 26.0), (10.0, 26.0), (20.0, 19.0)):
        room = scene.compartment_outline(scene.struck_outline(crush, 12.0))
        assert room[:, 1].max() == pytest.approx(edge) and room[:, 1].min() == pytest.approx(-26.0)
        assert room[:, 0].min() == pytest.approx(0.0) and room[:, 0].max() == pytest.approx(24.0)


def test_each_body_is_labelled_beside_it(gif):
    """The struck car's name in its colour just above it, the striking car's beside it."""
    _, stack = gif
    frame = stack[0]
    ys, xs = np.nonzero(frame == INDEX["struck_fill"])
    line = SideImpactScene(simulate(SHORT, record="steps"), 0, SETTINGS).font.get_linesize()
    above = frame[ys.min() - 3 - line:ys.min() - 3, xs.min():xs.max() + 1]
    assert (above == INDEX["struck"]).sum() > 20
    ys, xs = np.nonzero(frame == INDEX["striking_fill"])
    beside = frame[ys.min():ys.max() + 1, xs.max() + 3:]
    assert (beside == INDEX["striking"]).sum() > 20
