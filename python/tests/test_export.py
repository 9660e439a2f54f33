"""cgda.export against `cgda export`: every registered format, the same
bytes, through the library's one registry of formats."""

import subprocess

import pytest

import cgda
from conftest import read_json

TASK = "teo-paint"


@pytest.fixture()
def solution(cli, tmp_path):
    """The CLI's paint pipeline up to a solution that records its files."""
    cli("demos", "paint", "-o", "demos")
    demos = sorted((tmp_path / "demos").glob("paint_*.csv"))
    cli("generalize", *[d.relative_to(tmp_path) for d in demos], "-o", "paint.csv")
    cli("guide", "simulate", "-o", "guided.csv")
    cli("primitives", "guided.csv", "--tau", "0.5", "--count", "15", "-o", "library.json")
    cli("search", "--task", TASK, "--library", "library.json", "--reference", "paint.csv",
        "-o", "solution.json", "-q")
    return tmp_path, read_json(tmp_path / "solution.json")


def test_the_formats_are_the_ones_the_cli_lists(cgda_bin):
    help_text = subprocess.run([str(cgda_bin), "export", "--help"], capture_output=True,
                               text=True, check=True).stdout
    # The choices under `--to`, one `- name: summary` a line, up to the
    # next flag.
    lines = help_text.splitlines()
    listed = []
    for line in lines[[l.strip() for l in lines].index("--to <TO>") + 1:]:
        line = line.strip()
        if line.startswith("- "):
            listed.append(line[2:].split(":")[0])
        elif line.startswith("-"):
            break
    assert listed == cgda.EXPORT_FORMATS


@pytest.mark.parametrize("to", cgda.EXPORT_FORMATS)
def test_every_format_is_the_cli_file_byte_for_byte(cli, solution, monkeypatch, to):
    tmp_path, sol = solution
    cli("export", "--solution", "solution.json", "--to", to, "-o", f"cli-{to}")
    # The solution records its files relative to where it was searched.
    monkeypatch.chdir(tmp_path)
    written = cgda.export(sol, to=to, output=f"py-{to}")
    cli_out, py_out = tmp_path / f"cli-{to}", tmp_path / f"py-{to}"
    if isinstance(written, dict):
        assert sorted(written) == sorted(p.name for p in cli_out.iterdir())
        for name, data in written.items():
            assert data == (cli_out / name).read_bytes() == (py_out / name).read_bytes(), name
    else:
        assert written == cli_out.read_bytes() == py_out.read_bytes()


def test_options_are_the_cli_flags(cli, solution, monkeypatch):
    tmp_path, sol = solution
    cli("export", "--solution", "solution.json", "--library", "library.json", "--to",
        "ros2-json", "--message", "trajectory", "--every", "7", "--frame-id", "base",
        "--goal-tolerance", "2", "--rate", "100", "-o", "cli.json")
    monkeypatch.chdir(tmp_path)
    written = cgda.export(sol, cgda.Library.load("library.json"), to="ros2-json",
                          message="trajectory", every=7, frame_id="base", goal_tolerance=2.0,
                          rate=100.0)
    assert written == (tmp_path / "cli.json").read_bytes()


def test_bad_options_raise_cgda_error_naming_the_argument(solution, monkeypatch):
    tmp_path, sol = solution
    monkeypatch.chdir(tmp_path)
    for kwargs, needle in [
        ({"to": "bag"}, "no export format `bag`; available: " + ", ".join(cgda.EXPORT_FORMATS)),
        ({"to": "ros2-yaml", "every": 0}, "every: 0 keeps no point"),
        ({"to": "ros2-yaml", "goal_tolerance": -1.0}, "goal_tolerance: -1"),
        ({"to": "ros2-yaml", "goal_time_tolerance": 1e10}, "goal_time_tolerance: "),
        ({"to": "ros2-yaml", "message": "action"}, "message: `action`"),
        ({"to": "ros2-yaml", "every": -1}, "every: expected a whole number"),
    ]:
        with pytest.raises(cgda.CgdaError, match=needle.replace("(", r"\(")):
            cgda.export(sol, output="bad.yaml", **kwargs)
        assert not (tmp_path / "bad.yaml").exists()
