"""Sphinx configuration of the crash-sandbox documentation.

Build (from the repository root):

    python -m sphinx -W --keep-going -b html docs docs/_build/html

The gallery (``docs/examples``) is run at build time by sphinx-gallery; the
validation tables are computed at build time by ``_ext/crash_docs.py`` from the
tests' data and oracles; the API pages are generated from the docstrings.

The site works offline: its math is typeset by the MathJax that sphinx-mathjax-offline
copies into the build (``_static/mathjax``), and no page loads anything from the network
(``tests/test_docs.py`` opens them in a browser to make sure).
"""

from __future__ import annotations

import os
import shutil
import sys
import types
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))  # this checkout's reference/, sandbox/ and tests/
sys.path.insert(0, str(DOCS / "_ext"))

# Headless: no window, no sound, no GUI backend.
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("MPLBACKEND", "Agg")

# The gallery's pages (auto_examples/) and the API pages (api/) are generated into the
# source tree by every build; a page left from an example or module that is gone would
# be a document in no toctree (an error under -W), so they are made anew each time.
for _generated in ("auto_examples", "api"):
    shutil.rmtree(DOCS / _generated, ignore_errors=True)
# sphinx-gallery's timing pages load jQuery and DataTables from CDNs, so they are not
# written (``write_computation_times`` below); one left by an earlier build is removed.
(DOCS / "sg_execution_times.rst").unlink(missing_ok=True)

# ``python -m sandbox`` and ``python -m sandbox.cli`` run the command line when imported;
# autosummary imports every submodule it lists, so those two are stood in for by mock
# modules, which it skips.
for _name in ("sandbox.__main__", "sandbox.cli.__main__"):
    _stub = types.ModuleType(_name)
    _stub.__sphinx_mock__ = True
    sys.modules[_name] = _stub

project = "crash-sandbox"
author = "crash-sandbox contributors"
copyright = "the crash-sandbox contributors; the 1969 report is CAL YB-2684-V-5"
release = version = "0.1.0"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax from the build's _static, not from a CDN
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "docstring_markup",
    "crash_docs",
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "examples"]  # the gallery's scripts are read by sphinx-gallery
default_role = "py:obj"
html_theme = "furo"
html_title = "crash-sandbox"
html_static_path: list[str] = []
suppress_warnings = ["ref.citation"]
"""numpydoc renames each docstring's References to unique labels; a reference list that
its own docstring does not cite (a module's list, cited by its functions) is not an error."""

# -- API reference ---------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
"""Each object on the page of the module that defines it: a package's ``__all__`` re-exports
are not documented a second time."""
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # numpydoc docstrings carry the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()

# -- gallery ---------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": ["examples"],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "image_scrapers": ("gallery_files.scrape",),
    "reset_modules": ("matplotlib", "gallery_files.reset"),
    "download_all_examples": False,
    "remove_config_comments": True,
    "subsection_order": ["examples/side_impact", "examples/springs", "examples/frames", "examples/sandbox",
                         "examples/studies"],
    "within_subsection_order": "FileNameSortKey",
    "show_memory": False,
    "write_computation_times": False,  # its pages load jQuery and DataTables from CDNs
    "abort_on_example_error": True,
    "capture_repr": (),
}
