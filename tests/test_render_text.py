"""What every animation shares (`sandbox.render.gif`): the font, numbers as text, the
header's wrapped lines and the bodies' colours -- checked from outside: the font file's
own name table, glyph bitmaps, a colour difference computed here from the sRGB and
CIELAB definitions."""

import itertools

import numpy as np
import pytest

from sandbox.render import gif
from reference.core.formats import number
from sandbox.render.gif import BACKGROUND, BODY_COLOURS, FONT, font, pygame, wrap


def test_the_font_is_dejavu_shipped_with_its_licence():
    """A DejaVu face in the package (a clean install has no /usr/share/fonts), with the
    Bitstream Vera licence the DejaVu fonts are under."""
    assert FONT.is_file() and FONT.parent.parent == __import__("pathlib").Path(gif.__file__).parent
    assert font(480).name == "DejaVu Sans Mono"  # the face's own name table
    licence = (FONT.parent / "LICENSE").read_text()
    assert "Bitstream Vera" in licence and "DejaVu changes are in public domain" in licence


def _mask(f, text):
    picture = f.render(text, False, (0, 0, 0), (255, 255, 255))
    return pygame.surfarray.array3d(picture)[..., 0] < 128


@pytest.mark.parametrize("height", [120, 240, 480, 720, 1080])
def test_t_and_1_are_drawn_unlike(height):
    """The user's report: "t" drawn like "1" ("s1ruck").  At every frame size the two
    glyphs' bitmaps differ in at least a third of their ink, and "struck" is not "s1ruck"."""
    f = font(height)
    t, one = _mask(f, "t"), _mask(f, "1")
    assert t.shape == one.shape  # a monospaced face: one cell each
    assert (t ^ one).sum() >= (t | one).sum() / 3
    assert not np.array_equal(_mask(f, "struck"), _mask(f, "s1ruck"))


@pytest.mark.parametrize("value, spec, text", [
    (-0.001, ".2f", "0.00"), (-0.004, "6.2f", "  0.00"), (-0.0, ".2f", "0.00"), (-1e-9, ".3f", "0.000"),
    (-0.0, ".5g", "0"), (-0.006, ".2f", "-0.01"), (-3.14159, "6.2f", " -3.14"), (2.5e-7, ".4g", "2.5e-07"),
])
def test_a_value_that_rounds_to_zero_has_no_sign(value, spec, text):
    assert number(value, spec) == text


def test_the_header_wraps_every_item_onto_lines_that_fit():
    f = font(480)
    items = [f"car{k:02d}  13.4 mph crush 17.15 in" for k in range(10)]
    lines = wrap(items, f, 300)
    assert all(f.size(line)[0] <= 300 for line in lines)
    assert " ".join(lines).split() == " ".join(items).split()  # every item, in order, none lost
    assert all(sum(line.count(item) for line in lines) == 1 for item in items)  # none split
    assert len(lines) >= 10 * f.size(items[0])[0] // 300  # as many lines as they need
    long = "a title far longer than the frame is wide, so it has to be split at its spaces"
    assert all(f.size(line)[0] <= 200 for line in wrap([long], f, 200)) and " ".join(wrap([long], f, 200)) == long


def _lab(rgb):
    """CIELAB (D65) of sRGB colours (IEC 61966-2-1; CIE 15)."""
    c = np.asarray(rgb, dtype=float) / 255
    c = np.where(c > 0.04045, ((c + 0.055) / 1.055) ** 2.4, c / 12.92)
    xyz = c @ np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]).T
    xyz = xyz / (0.95047, 1.0, 1.08883)
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], axis=-1)


def test_twenty_body_colours_are_distinct_from_each_other_and_the_background():
    """Twenty bodies, twenty colours: CIE76 Delta-E of at least 15 between any two (about
    six just-noticeable differences of 2.3) and of 30 from the background."""
    lab = _lab(BODY_COLOURS)
    assert len(BODY_COLOURS) == 20
    for a, b in itertools.combinations(range(20), 2):
        assert np.linalg.norm(lab[a] - lab[b]) >= 15.0, (BODY_COLOURS[a], BODY_COLOURS[b])
    assert np.linalg.norm(lab - _lab(BACKGROUND), axis=1).min() >= 30.0


@pytest.mark.parametrize("module", ["side", "scene", "springs", "frames"])
def test_a_palette_has_no_colour_twice(module):
    """Text is drawn onto the 8-bit frames by colour: two entries of one colour would make
    one of them unreachable."""
    palette = __import__(f"sandbox.render.{module}", fromlist=["PALETTE"]).PALETTE
    assert len(set(palette.values())) == len(palette)
