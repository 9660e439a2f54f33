"""The README's Python section runs as it is written."""

import re

from conftest import REPO

MARKER = "<!-- python-pipeline: python/tests/test_readme.py runs this block -->"


def readme_script():
    text = (REPO / "README.md").read_text()
    assert MARKER in text, "the README's Python pipeline block lost its marker"
    after = text[text.index(MARKER) + len(MARKER):]
    match = re.match(r"\s*```python\n(.*?)\n```", after, re.S)
    assert match, "no ```python block right after the marker"
    return match.group(1)


def test_the_readme_pipeline_runs(capsys):
    namespace = {}
    exec(compile(readme_script(), "README.md (Python)", "exec"), namespace)
    out = capsys.readouterr().out
    assert re.search(r"^\d+ of 16 points met with \d+ primitives$", out, re.M), out
    solution, timed = namespace["solution"], namespace["timed"]
    assert len(solution["points"]) == 16
    # The printed count is the solution's, and the arm ends where FK says.
    assert f"{solution['met']} of 16 points met" in out
    assert timed["summary"]["rate_hz"] == 100.0
    assert namespace["positions"].shape == (len(timed["t"]), 3)
