"""The README's commands are the ones CI runs."""

from tests.helpers import ROOT

TEST_COMMAND = "pip install '.[test]' && pytest"


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    assert f". .venv/bin/activate && {TEST_COMMAND}" in readme
    assert ci.rstrip().splitlines()[-1] == TEST_COMMAND


def test_readme_runs_the_default_scenario():
    readme = (ROOT / "README.md").read_text()
    assert "pip install . && crash-sandbox side" in readme
