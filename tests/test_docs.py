"""The documentation site builds with warnings as errors, and has what it promises.

One build (``python -m sphinx -W --keep-going -b html docs OUT``, about a minute on the
2-core machine) runs the gallery's scripts, computes the validation tables and
generates the API pages; the checks then read its pages.  Sphinx and its extensions
come with the test extra (``pip install '.[test]'``); without them the build is
skipped with the reason -- except in CI (``CI`` set), where a missing docs toolchain is
a failure, not a skip.

The site must work offline: no built page may load anything (a script, a stylesheet,
a font, an image, a frame) from the network, and its math must be typeset by the
MathJax copied into the build.  The pages are read for such URLs, and opened in
headless Chromium (the browser fixture of the HTML report's tests), which records
every request that is not a file.
"""

import importlib.util
import os
import re
import subprocess
import sys
from html.parser import HTMLParser

import pytest

from tests.cli.test_html import browser, open_page  # noqa: F401 -- browser is a fixture
from tests.helpers import ROOT

DOCS = ROOT / "docs"
TOOLCHAIN = ("sphinx", "sphinx_gallery", "numpydoc", "furo", "sphinx-mathjax-offline")


def test_getting_started_has_the_readmes_two_commands():
    """The getting-started page shows the README's set-up and test commands, exactly."""
    readme = (ROOT / "README.md").read_text()
    commands = [block.strip().splitlines()[0] for block in re.findall(r"```sh\n(.*?)```", readme, re.S)[:2]]
    assert commands[0].endswith("crash-sandbox side --csv appendix_a.csv --json appendix_a.json --gif appendix_a.gif")
    assert commands[1].endswith("pip install '.[test]' && pytest")
    page = (DOCS / "getting_started.rst").read_text()
    for command in commands:
        assert f"\n   {command}\n" in page, command


@pytest.fixture(scope="module")
def html(tmp_path_factory):
    missing = [name for name in TOOLCHAIN if importlib.util.find_spec(name) is None]
    if missing:
        reason = f"the docs toolchain is not installed ({', '.join(missing)}): pip install '.[docs]'"
        if os.environ.get("CI"):
            pytest.fail(reason + " -- the test extra installs it in CI")
        pytest.skip(reason)
    out = tmp_path_factory.mktemp("docs")
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy", "MPLBACKEND": "Agg",
           "PYTHONPATH": os.pathsep.join(p for p in (str(ROOT), os.environ.get("PYTHONPATH", "")) if p)}
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html", "-q", "-d", str(out / "doctrees"),
         str(DOCS), str(out / "html")],
        capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 0, f"sphinx failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-8000:]}"
    assert "WARNING" not in proc.stderr and "ERROR" not in proc.stderr, proc.stderr[-8000:]
    return out / "html"


def page(html, name):
    path = html / name
    assert path.is_file(), f"{name} was not built"
    return path.read_text(encoding="utf-8")


def test_index_links_every_part(html):
    text = page(html, "index.html")
    for target in ("getting_started.html", "guide/side_impact.html", "guide/springs.html", "guide/frames.html",
                   "guide/sandbox.html", "guide/severity.html", "guide/extending.html", "quirks.html",
                   "validation.html", "auto_examples/index.html", "api.html"):
        assert f'href="{target}' in text, target


def test_gallery_pages_show_their_figures_and_animations(html):
    """Each gallery script ran: its page embeds the PNG and GIF it wrote, and the files
    are in the build; nothing it wrote is left beside the sources."""
    scripts = sorted((DOCS / "examples").rglob("plot_*.py"))
    assert len(scripts) >= 12
    for script in scripts:
        name = f"auto_examples/{script.parent.name}/{script.stem}.html"
        text = page(html, name)
        images = re.findall(r'<img[^>]+src="([^"]+sphx_glr_[^"]+\.(?:png|gif))"', text)
        assert any(i.endswith(".png") for i in images), name
        for image in images:
            assert (html / "auto_examples" / script.parent.name / image).resolve().is_file(), image
        assert "Traceback" not in text, name
    animated = [s for s in scripts if s.parent.name == "sandbox"] + [
        DOCS / "examples" / "side_impact" / "plot_1_appendix_a.py", DOCS / "examples" / "springs" / "plot_problem5.py",
        DOCS / "examples" / "frames" / "plot_bumper.py"]
    assert len(animated) == 9 and all(s in scripts for s in animated)
    for script in animated:
        text = page(html, f"auto_examples/{script.parent.name}/{script.stem}.html")
        assert re.search(r'<img[^>]+src="[^"]+sphx_glr_[^"]+\.gif"', text), script
    assert not [p for p in (DOCS / "examples").rglob("*") if p.suffix in (".png", ".gif")]


def test_api_pages_come_from_the_docstrings(html):
    text = page(html, "api/reference.side_impact.runner.html")
    assert 'id="reference.side_impact.runner.simulate"' in text
    text = page(html, "api/sandbox.world.geometry.html")
    assert "Sutherland-Hodgman" in text and 'id="sandbox.world.geometry.contact"' in text
    assert "problematic" not in page(html, "api/reference.severity.occupant.html")  # no broken markup


def test_validation_tables_were_computed(html):
    text = page(html, "validation.html")
    for caption in ("Appendix A: every printed cell", "Table III-3, Case I", "Fig. II-8",
                    "checkout problems 1-3", "the limit analysis against closed forms",
                    "The open sandbox against the side-impact program", "bit-identical",
                    "contacts against closed forms and a real crash test", "NHTSA 10146"):
        assert caption in text, caption
    assert "552" in text  # the printed cells of Appendix A's three tables, all compared
    assert "generated-table" in text and "problematic" not in text


REMOTE = re.compile(r"\s*(?:https?:)?//", re.I)
CSS_URL = re.compile(r"""(?:url\(\s*["']?|@import\s+["'])\s*([^"')\s]+)""", re.I)
HYPERLINK_RELS = {"alternate", "author", "canonical", "help", "license", "next", "prev", "search", "index", "top",
                  "up", "copyright", "contents", "bookmark", "external", "nofollow", "noopener", "noreferrer"}
"""Link types of a <link> that names a page and loads nothing (HTML's hyperlink types and
Sphinx's navigation links); any other <link> (stylesheet, icon, preload, preconnect...) loads."""


class Loads(HTMLParser):
    """The URLs a page has the browser fetch: every src, srcset, poster, data and
    href but a hyperlink's (<a>, <area>, a navigational <link>), and the url()s and
    @imports of its <style> elements and style attributes."""

    def __init__(self):
        super().__init__()
        self.urls: list[str] = []
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        rels = set(dict(attrs).get("rel", "").lower().split())
        hyperlink = tag in ("a", "area") or (tag == "link" and rels and rels <= HYPERLINK_RELS)
        for name, value in attrs:
            if value is None:
                continue
            if name in ("src", "poster", "data", "background") or (name in ("href", "xlink:href") and not hyperlink):
                self.urls.append(value)
            elif name in ("srcset", "imagesrcset"):
                self.urls += [candidate.split()[0] for candidate in value.split(",") if candidate.strip()]
            elif name == "style":
                self.urls += CSS_URL.findall(value)
        self._in_style = tag == "style"

    def handle_endtag(self, tag):
        self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            self.urls += CSS_URL.findall(data)


def test_the_loads_parser_finds_each_kind_of_remote_load():
    """The static check below would see a page that loads from the network."""
    loads = Loads()
    loads.feed('''<link rel="stylesheet" href="https://cdn.example/a.css"><link rel="next" href="https://x/next">
        <script src="//cdn.example/b.js"></script><img srcset="c.png 1x, https://cdn.example/c.png 2x">
        <iframe src="https://example.org/frame"></iframe><a href="https://example.org/page">a hyperlink</a>
        <style>@font-face { src: url("https://fonts.example/d.woff2"); }</style><div style="background: url(//e/f.png)">
        <svg><image xlink:href="https://cdn.example/g.svg"/></svg>''')
    assert [u for u in loads.urls if REMOTE.match(u)] == [
        "https://cdn.example/a.css", "//cdn.example/b.js", "https://cdn.example/c.png", "https://example.org/frame",
        "https://fonts.example/d.woff2", "//e/f.png", "https://cdn.example/g.svg"]


def test_no_page_loads_anything_from_the_network(html):
    """Every built page and stylesheet: no script, stylesheet, font, image or frame from
    an http(s):// or protocol-relative URL (hyperlinks to other sites are fine)."""
    pages = sorted(html.rglob("*.html"))
    assert len(pages) > 100  # the guide, the gallery and the API pages
    remote = {}
    for path in pages:
        loads = Loads()
        loads.feed(path.read_text(encoding="utf-8"))
        remote[path.relative_to(html).as_posix()] = [url for url in loads.urls if REMOTE.match(url)]
    for path in html.rglob("*.css"):
        remote[path.relative_to(html).as_posix()] = [
            url for url in CSS_URL.findall(path.read_text(encoding="utf-8")) if REMOTE.match(url)]
    assert {name: urls for name, urls in remote.items() if urls} == {}
    assert "https://www.pymunk.org" in page(html, "index.html")  # the hyperlinks to other sites are still there


MATH_PAGES = ("guide/side_impact.html", "guide/springs.html", "guide/frames.html", "guide/sandbox.html",
              "guide/severity.html", "quirks.html", "validation.html")
OTHER_PAGES = ("index.html", "getting_started.html", "auto_examples/index.html",
               "auto_examples/sandbox/plot_2_scene_t_bone.html", "api/reference.side_impact.runner.html",
               "search.html")
TYPESET = """async () => {
    if (!window.MathJax || !MathJax.startup || !MathJax.startup.promise) return -1;
    await MathJax.startup.promise;
    return document.querySelectorAll("mjx-container").length;
}"""
"""The number of formulas MathJax typeset once it is done, or -1 where no MathJax ran."""


@pytest.mark.parametrize("name", MATH_PAGES + OTHER_PAGES)
def test_the_page_works_offline_in_a_browser(browser, html, name):  # noqa: F811 -- browser is the fixture
    """Opened from file:// URLs, a page requests nothing but files, raises no console
    error, and its math is typeset: each formula a MathJax container, none an error, no
    TeX left in the text."""
    tab, problems, requests = open_page(browser, html / name)
    typeset = tab.evaluate(TYPESET)
    tab.wait_for_load_state("networkidle")  # the fonts the typeset math asked for
    assert [r for r in requests if not r.startswith(("file:", "data:", "blob:"))] == []
    if name in MATH_PAGES:
        formulas = tab.locator(".math").count()
        assert formulas > 0 and typeset >= formulas, (formulas, typeset)
        assert tab.locator(".math:not(:has(mjx-container))").count() == 0
        assert tab.locator("mjx-merror").count() == 0  # no formula MathJax could not parse
        text = tab.inner_text("body")
        for tex in ("\\(", "\\)", "\\[", "\\]", "$$", "\\frac"):
            assert tex not in text, (name, tex)
    assert not problems, problems
    tab.close()
