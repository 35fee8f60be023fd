"""--html: one self-contained page per run, opened in a real browser (headless Chromium).

The browser tests need Debian's `chromium` and the `playwright` package (no browser
download: it drives the system Chromium); they skip elsewhere with the reason, and CI
installs both.  The page must load with no network request and no console error, its
player must advance, step and scrub, its sweep table must sort, a screenshot must show
something, and nothing may run off the right edge of a 1400 or an 800 px window.  The
static tests read the page as a client does: the sandbox's key results first, labels with
units and no JSON keys, numbers to 4 significant figures, the status in words.
"""

import base64
import html
import html.parser
import io
import json
import os
import re
import shutil

import imageio.v3 as iio
import numpy as np
import pytest

from tests.cli.test_bad_input import cli, refused
from tests.helpers import ROOT

PAGES = {
    "side": (["side"], ["Appendix A: side impact", "Validation", "Severity: vehicles", "STRUCK", "striking_speed",
                        "delta-V [mph]", "Energy audit"]),
    "springs": (["springs", ROOT / "scenarios" / "springs" / "problem5.toml"], ["RMN12", "Inputs", "rate"]),
    "frame": (["frame", ROOT / "scenarios" / "frames" / "bumper.toml"], ["collapse", "Inputs", "Mp"]),
    "sandbox": (["sandbox", ROOT / "scenarios" / "sandbox" / "t_bone.toml", "--stop", "0.5"],
                ["T-bone", "Key results", "Scale diagram", "Severity: occupants", "driver", "Contacts",
                 "friction_circle"]),
    "sweep": (["sweep", "--grid", "9=300,1200,4800", "--sample", "16=uniform(30,50)", "-n", "4"],
              ["sweep of 12 runs", "restraint_stiffness", "occupant_first_peak_lateral_g"]),
    "study": (["study", "table-iii-3"], ["Table III-3", "fig_iii_10_11_case_I"]),
}
NO_PLAYER = {"sweep", "study"}
JSON = {"side", "sandbox"}
"""The pages whose run also writes its JSON (the tests' truth for the page's numbers)."""


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    folder = tmp_path_factory.mktemp("html")
    out = {}
    for name, (args, _) in PAGES.items():
        path = folder / f"{name}.html"
        from sandbox.cli import main

        extra = ["--json", str(folder / f"{name}.json")] if name in JSON else []
        assert main([str(a) for a in args] + ["--quiet", "--html", str(path), *extra]) == 0, name
        out[name] = path
    return out


@pytest.mark.parametrize("name", PAGES)
def test_the_page_is_self_contained(pages, name):
    page = pages[name].read_text()
    assert page.startswith('<!doctype html><html lang="en"><head><meta name="generator" content="crash-sandbox">')
    assert "Content-Security-Policy" in page and "default-src 'none'" in page
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", page)
    for word in PAGES[name][1]:
        assert word in page, (name, word)


def test_html_refuses_to_overwrite_other_files(capsys, tmp_path):
    other = tmp_path / "notes.html"
    other.write_text("<html>mine</html>")
    refused(capsys, "side", "--quiet", "--html", other, words=["--html", str(other)])
    assert other.read_text() == "<html>mine</html>"
    page = tmp_path / "run.html"
    assert cli(capsys, "side", "--quiet", "--html", page)[0] == 0
    assert cli(capsys, "side", "--quiet", "--html", page)[0] == 0  # our own page: replaced
    assert oct(page.stat().st_mode & 0o777) == oct(0o666 & ~_umask())


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    reason = None
    if chromium is None:
        reason = "no chromium on PATH (Debian: apt-get install chromium)"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        reason = reason or "the playwright package is not installed (pip install playwright)"
    if reason:
        if os.environ.get("CI"):
            pytest.fail(f"CI must run the browser tests: {reason}")
        pytest.skip(reason)
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        yield b
        b.close()


def open_page(browser, path, width=1200):
    page = browser.new_page(viewport={"width": width, "height": 900})
    problems, requests = [], []
    page.on("console", lambda m: problems.append(m.text) if m.type in ("error", "warning") else None)
    page.on("pageerror", lambda e: problems.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(path.as_uri())
    page.wait_for_load_state("load")
    return page, problems, requests


@pytest.mark.parametrize("name", PAGES)
def test_the_page_in_a_browser(browser, pages, name):
    page, problems, requests = open_page(browser, pages[name])
    text = page.inner_text("body")
    for word in PAGES[name][1]:
        if not word.islower():  # keys of tables are shown; lower-case words may sit in data only
            assert word in text, (name, word)
    if name not in NO_PLAYER:
        player = page.locator(".player")
        assert player.get_attribute("data-frame") == "0"
        page.click(".player .play")
        page.wait_for_timeout(700)
        moved = int(player.get_attribute("data-frame"))
        assert moved > 0 and player.get_attribute("data-playing") == "1"
        page.click(".player .play")  # pause
        at = int(player.get_attribute("data-frame"))
        page.click(".player .next")
        assert int(player.get_attribute("data-frame")) == at + 1
        page.click(".player .back")
        page.click(".player .back")
        assert int(player.get_attribute("data-frame")) == at - 1
        page.locator(".player input").fill("3")
        assert int(player.get_attribute("data-frame")) == 3
        label = page.inner_text(".player .time")
        assert label.startswith(("t = ", "frame "))
    shot = iio.imread(io.BytesIO(page.screenshot()))
    assert shot.shape[:2] == (900, 1200)
    assert shot.std() > 10  # not blank
    assert not problems, problems
    assert [r for r in requests if not r.startswith(("data:", "file:"))] == []
    page.close()


def test_the_sweep_table_sorts(browser, pages):
    page, problems, _ = open_page(browser, pages["sweep"])
    table = page.locator("#runs table.sortable")
    first = lambda: table.locator("tbody tr").first.locator("td").first.inner_text()  # noqa: E731
    assert first() == "0"
    header = table.locator("th").first
    header.click()  # ascending: as it was
    header.click()  # descending
    assert first() == "11"
    column = table.locator('th[title="occupant_first_peak_lateral_g"]')
    assert column.inner_text() == "occupant first peak lateral [g]"
    column.click()
    cells = [float(c) for c in table.locator("tbody tr td:nth-child(%d)" % (
        1 + [h.get_attribute("title") for h in table.locator("th").all()].index("occupant_first_peak_lateral_g")
    )).all_inner_texts()]
    assert cells == sorted(cells)
    assert not problems
    np.testing.assert_array_less(0, len(cells))


WIDER = """() => {
  const scrolls = e => { for (let p = e.parentElement; p; p = p.parentElement) {
    if (['auto', 'scroll'].includes(getComputedStyle(p).overflowX)) return true; } return false; };
  const out = Array.from(document.body.querySelectorAll('*')).filter(
    e => e.getBoundingClientRect().right > innerWidth + 0.5 && !scrolls(e));
  return {page: document.documentElement.scrollWidth, window: innerWidth,
          out: out.slice(0, 5).map(e => e.tagName + ' ' + e.textContent.slice(0, 40))}; }"""
"""The page's width, the window's, and the elements whose right edge is beyond the window
outside any box that scrolls sideways."""


@pytest.mark.parametrize("width", [1400, 800])
@pytest.mark.parametrize("name", PAGES)
def test_nothing_runs_off_the_right_edge(browser, pages, name, width):
    page, problems, _ = open_page(browser, pages[name], width)
    seen = page.evaluate(WIDER)
    page.close()
    assert seen["window"] == width
    assert seen["page"] <= width, seen
    assert seen["out"] == [], seen
    assert not problems


class Page(html.parser.HTMLParser):
    """A report page as a reader sees it: each section's visible text, the labels of its
    tables (header cells and the left-hand label cells), its rows, its images."""

    def __init__(self, text: str):
        super().__init__()
        self.sections, self.labels, self.rows, self.images = {}, {}, {}, {}
        self._section, self._cell, self._hidden = None, None, 0
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "section":
            self._section = attrs["id"]
            for book in (self.sections, self.labels, self.rows, self.images):
                book[self._section] = "" if book is self.sections else []
        elif tag in ("script", "style"):
            self._hidden += 1
        elif self._section and tag == "tr":
            self.rows[self._section].append([])
        elif self._section and tag in ("th", "td"):
            self._cell = [tag == "th" or "k" in (attrs.get("class") or "").split(), ""]
        elif self._section and tag == "img" and attrs.get("src", "").startswith("data:image/png;base64,"):
            self.images[self._section].append(base64.b64decode(attrs["src"].split(",", 1)[1]))

    def handle_endtag(self, tag):
        if tag in ("script", "style"):
            self._hidden -= 1
        elif tag in ("th", "td") and self._cell is not None:
            label, text = self._cell
            if label:
                self.labels[self._section].append(text.strip())
            if self.rows[self._section]:
                self.rows[self._section][-1].append(text.strip())
            self._cell = None
        elif tag == "section":
            self._section = None

    def handle_data(self, data):
        if self._section and not self._hidden:
            self.sections[self._section] += data + " "
            if self._cell is not None:
                self._cell[1] += data


def _summary(pages, name):
    return json.loads(pages[name].with_suffix(".json").read_text())


def _keys(value):
    """Every key of nested JSON."""
    if isinstance(value, dict):
        return {k for k in value} | {k for v in value.values() for k in _keys(v)}
    if isinstance(value, list):
        return {k for v in value for k in _keys(v)}
    return set()


def test_the_sandbox_page_leads_with_the_key_results(pages):
    page = Page(pages["sandbox"].read_text())
    summary = _summary(pages, "sandbox")
    assert list(page.sections)[:2] == ["key-results", "scale-diagram"]
    first = page.sections["key-results"]
    for name, vehicle in summary["vehicles"].items():
        for part in ("magnitude", "longitudinal", "lateral"):
            value = vehicle["delta_v_mph"][part]
            assert f"{value:.4g}" in first, (name, part)  # 4 significant figures
            assert f"{value:.6g}" not in page.sections["key-results"], (name, part)  # not 6
        pdof = summary["severity"]["vehicles"][name]["pdof_deg"]
        assert f"{pdof:.4g}" in first
        crush = max(vehicle["max_crush_in"].items(), key=lambda kv: kv[1])
        assert f"{crush[1]:.4g} ({crush[0]})" in first
    for name, occupant in summary["occupants"].items():
        assert f"{occupant['peak_lateral_g']:.4g}" in first
    assert summary["status"] == 0  # --stop 0.5: the cars still slide
    assert "Ended normally at t = 0.5 s: the run reached its stop time." in first
    moving = [name for name, vehicle in summary["vehicles"].items() if not vehicle["at_rest"]]
    assert moving and all(f"Warning: {name} was still moving at the end of the run" in first for name in moving)
    assert [r for r in page.rows["key-results"] if r[:1] == ["vehicle"]]
    png = iio.imread(page.images["scale-diagram"][0])
    assert png.shape[0] > 400 and png.std() > 10


def test_no_key_of_the_summary_is_a_label(pages):
    page = Page(pages["sandbox"].read_text())
    keys = {k for k in _keys({k: v for k, v in _summary(pages, "sandbox").items() if k != "scene"}) if "_" in k}
    assert {"delta_v_mph", "max_crush_in", "crush_energy_ft_lb", "residual_fraction"} <= keys
    for section, labels in page.labels.items():
        if section != "inputs":  # the scene as its file spells it
            assert not keys & set(labels), section
    labels = {label for labels in page.labels.values() for label in labels}
    assert {"delta-V [mph]", "crush energy [ft·lb]", "max crush [in]: right", "peak force [lb]"} <= labels


@pytest.mark.parametrize("name", ["side", "sandbox"])
def test_the_status_is_said_in_words(pages, name):
    page = Page(pages[name].read_text())
    text = " ".join(page.sections.values())
    status = _summary(pages, name)["status"]
    assert status == 0 and re.search(r"Ended normally( at t = [0-9.]+ s)?: the run reached its stop time\.", text)
    assert f"status {status}" not in text
    assert not [r for s in page.rows.values() for r in s if r[:1] == ["status"]]


@pytest.mark.parametrize("status, words", [
    (0, "Ended normally at t = 2.5 s: the run reached its stop time."),
    (1, "Ended normally at t = 2.5 s: every vehicle came to rest."),
    (-1, "The run failed at t = 2.5 s: The state became non-finite (NaN or inf) before the stop time. Its numbers "
         "are not to be trusted.")])
def test_every_status_is_said_in_words(status, words):
    from reference.core.result import STATUS_MESSAGES
    from sandbox.render.report import outcome

    said = outcome({"status": status, "message": STATUS_MESSAGES[status], "end_s": 2.5})
    assert re.sub("<[^>]+>", "", said) == words
    assert ("failed" in said) == (status < 0)


def test_the_side_page_gives_the_occupant_note_once(pages):
    note = _summary(pages, "side")["severity"]["occupants"]["occupant"]["clip_3ms_g_note"]
    assert pages["side"].read_text().count(html.escape(note, quote=True)) == 1


@pytest.mark.parametrize("key, label", [
    ("delta_v_mph", "delta-V [mph]"), ("max_crush_in", "max crush [in]"),
    ("crush_energy_ft_lb", "crush energy [ft·lb]"), ("peak_force_lb", "peak force [lb]"),
    ("pulse_duration_s", "pulse duration [s]"), ("pdof_deg", "PDOF [deg]"), ("peak_accel_g", "peak acceleration [g]"),
    ("thiv_km_h", "THIV [km/h]"), ("oiv_m_s", "OIV [m/s]"),
    ("yaw_rate_change_deg_s", "yaw rate change [deg/s]"), ("max_crush_s", "time of max crush [s]"),
    # the SI spellings of an SI scene's summary: shown in their own units, not converted
    ("delta_v_km_h", "delta-V [km/h]"), ("max_crush_m", "max crush [m]"), ("max_crush_mm", "max crush [mm]"),
    ("peak_force_n", "peak force [N]"), ("peak_force_kn", "peak force [kN]"), ("crush_energy_j", "crush energy [J]"),
    ("weight_kg", "weight [kg]"), ("peak_accel_m_s2", "peak acceleration [m/s²]"),
    ("rest_position_m", "rest position [m]"),
    ("asi", "ASI"), ("residual_fraction", "residual fraction"), ("at_rest", "at rest"),
    ("struck.delta_v_long_mph", "struck: delta-V longitudinal [mph]"), ("car.rest_x_in", "car: rest x [in]")])
def test_a_label_says_the_unit_its_key_ends_in(key, label):
    from sandbox.render.html import label as labelled

    assert labelled(key) == label


@pytest.mark.parametrize("value, shown", [
    (15.839329895942011, "15.84"), (-5.561816994954532, "-5.562"), (140314.90683229815, "140300"),
    (48397.993309542755, "48400"), (9999.6, "10000"), (0.0765, "0.0765"), (1.0e-7, "1.000e-07"), (-0.0005349379143691867, "-0.0005349"), (0.0, "0"),
    (75.0, "75"), (None, "-"), (float("nan"), "-"), (True, "yes"), (3, "3")])
def test_a_number_shows_four_significant_figures(value, shown):
    from sandbox.render.html import number

    assert number(value) == shown


def test_inputs_show_every_digit_and_nested_tables_as_rows():
    from sandbox.render import html as page

    inputs = page.data({"vehicle": [{"name": "struck", "weight": 3312.75, "tires": {"law": "friction_circle",
                                                                                       "mu": 0.8}},
                                    {"name": "striking", "weight": 3800.0, "tires": {"law": "none"}}]},
                       as_given=True)
    cells = Page(f'<section id="inputs">{inputs}</section>').rows["inputs"]
    assert ["", "struck", "striking"] in cells
    assert ["weight", "3312.75", "3800"] in cells  # as given, not to 4 figures
    assert ["tires: law", "friction_circle", "none"] in cells and ["tires: mu", "0.8", "-"] in cells
    assert "{" not in re.sub("<[^>]+>", "", inputs)  # no dict printed raw


def test_the_point_of_impact_is_where_the_car_meets_the_wall_or_the_pole():
    """A car square into a wall at x = 95 in (scenarios/sandbox/bumper_wall.toml): the point
    of impact is the middle of its crushed front, on the wall.  A car sliding sideways into
    a pole of 6 in radius at (10, -41.5) (pole_side.toml): on the pole's surface, to within
    1 in (the dent is drawn through the strips' centres, 9.1 in apart)."""
    from sandbox.io.load import load_scene
    from sandbox.render.diagram import impact_points
    from sandbox.world import simulate

    wall = simulate(load_scene(ROOT / "scenarios" / "sandbox" / "bumper_wall.toml"))
    (point,) = impact_points(wall)
    assert wall.summary_dict(0)["vehicles"]["car"]["max_crush_in"]["front"] > 0.1
    assert abs(point[0] - 95.0) < 1e-6
    assert abs(point[1]) < 1e-6  # square on: the middle of the front
    pole = simulate(load_scene(ROOT / "scenarios" / "sandbox" / "pole_side.toml"))
    first = impact_points(pole)[0]
    assert abs(np.hypot(*(first - (10.0, -41.5))) - 6.0) < 1.0
    assert abs(first[0] - 10.0) < 6.0 and first[1] > -41.5  # on the car's side of the pole


def test_the_key_results_put_every_warning_first(pages):
    """A face that bottomed out and an energy audit that does not close (as the summary's
    `warnings` words them) are said in the key results, above the vehicles' numbers."""
    from sandbox.render.report import key_results

    summary = _summary(pages, "sandbox")
    summary["warnings"] = ["striking front bottomed out at 0.0500 s: past its crushable depth the structure is rigid",
                           "energy audit: +3.1% of the initial kinetic energy is not accounted for by the laws"]
    summary["vehicles"]["struck"]["at_rest"] = True
    summary["vehicles"]["striking"]["at_rest"] = False
    panel = key_results(summary)
    said = re.findall(r'<p class="warning">(.*?)</p>', panel)
    assert said == [f"Warning: {w}" for w in summary["warnings"]] + [
        "Warning: striking was still moving at the end of the run: its rest position is where it was then"]
    assert panel.index('class="warning"') < panel.index("<h3>Vehicles</h3>")


def test_the_diagram_is_to_scale_in_the_scene_s_unit():
    """The same crash as a US and as an SI scene (tests/world/test_sandbox_cli.py): the SI
    diagram is the US one with every length times 0.0254 m/in, to the runs' agreement (1e-5),
    on axes of equal scale."""
    from sandbox.render.diagram import diagram
    from sandbox.world import simulate
    from tests.world.test_sandbox_cli import si_and_us

    us, si = (diagram(simulate(scene)) for scene in si_and_us())
    (a,), (b,) = us.axes, si.axes
    assert (a.get_xlabel(), b.get_xlabel()) == ("X [in]", "X [m]")
    assert a.get_aspect() == b.get_aspect() == 1.0
    paths = [[line for line in ax.lines if line.get_gid() == "path a"][0] for ax in (a, b)]
    for get in ("get_xdata", "get_ydata"):
        inches, metres = (getattr(p, get)() for p in paths)
        np.testing.assert_allclose(metres, inches * 0.0254, rtol=1e-5, atol=1e-6)
    points = [[line.get_xydata()[0] for line in ax.lines if line.get_gid() == "impact 1"][0] for ax in (a, b)]
    np.testing.assert_allclose(points[1], points[0] * 0.0254, rtol=1e-5, atol=1e-6)
