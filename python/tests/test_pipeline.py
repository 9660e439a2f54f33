"""Every stage of the bindings against the CLI on the same inputs:
demonstrations, generalization, the guided trajectory, primitives,
execution, the search with each engine, and the retiming."""

import json

import numpy as np
import pytest

import cgda
from conftest import assert_close_tree, read_csv, read_json, read_series

TASK = "teo-paint"


@pytest.fixture()
def paint_files(cli, tmp_path):
    """The CLI's paint pipeline up to the library: demos, their
    generalization, a guided trajectory and 15 primitives."""
    cli("demos", "paint", "-o", "demos")
    demos = sorted((tmp_path / "demos").glob("paint_*.csv"))
    cli("generalize", *[d.relative_to(tmp_path) for d in demos], "-o", "paint.csv")
    cli("guide", "simulate", "-o", "guided.csv")
    cli("primitives", "guided.csv", "--tau", "0.5", "--count", "15", "-o", "library.json")
    return tmp_path, demos


def test_demonstrations_are_the_cli_files(paint_files):
    _, files = paint_files
    demos = cgda.demonstrations(TASK)
    assert demos["names"] == ["painted_pct"]
    assert len(demos["repetitions"]) == len(files) == 4
    for array, path in zip(demos["repetitions"], files):
        _, values = read_csv(path)
        np.testing.assert_allclose(array, values, rtol=0, atol=1e-12)


def test_generalize_matches_the_cli(paint_files):
    tmp_path, files = paint_files
    reps = [read_csv(p)[1] for p in files]
    g = cgda.generalize(reps, 1.0, names=["painted_pct"])
    expected = read_series(tmp_path / "paint.csv")
    assert g["names"] == expected["names"]
    np.testing.assert_allclose(g["t"], expected["t"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(g["values"], expected["values"], rtol=0, atol=1e-12)
    sidecar = read_json(tmp_path / "paint.json")
    # The sidecar names its inputs: files for the CLI, positions here.
    assert g["file"]["inputs"] == [f"demonstration {i}" for i in range(1, 5)]
    g["file"]["inputs"] = sidecar["inputs"]
    assert_close_tree(g["file"], sidecar)
    np.testing.assert_allclose(g["node_times"], sidecar["node_times_s"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(g["averages"], sidecar["averages"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(g["weights"], np.array(sidecar["weights"]).T, rtol=0, atol=1e-12)
    assert g["intervals"] == sidecar["intervals"] == len(g["node_times"])
    # Series dicts work as inputs too, and give the same.
    again = cgda.generalize([{"names": ["painted_pct"], "t": r[:, 0], "values": r[:, 1:]} for r in reps], 1.0)
    np.testing.assert_array_equal(again["values"], g["values"])


def test_guided_and_primitives_match_the_cli(paint_files):
    tmp_path, _ = paint_files
    guided = cgda.simulate_guided(TASK)
    expected = read_series(tmp_path / "guided.csv")
    assert guided["names"] == expected["names"]
    np.testing.assert_allclose(guided["t"], expected["t"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(guided["values"], expected["values"], rtol=0, atol=1e-12)
    library = cgda.primitives(guided, tau=0.5, count=15)
    assert len(library) == 15
    file = read_json(tmp_path / "library.json")
    mine = library.to_dict()
    # The library names its source: the file for the CLI.
    assert mine["source"] == "guided"
    mine["source"] = file["source"]
    assert_close_tree(mine, file)
    np.testing.assert_array_equal(library.primitive(3), np.array(file["primitives"][3]["samples"]))
    # The CSV read back (an array with names) gives the same library.
    _, values = read_csv(tmp_path / "guided.csv")
    again = cgda.primitives(values, tau=0.5, xi=library.xi_rad, names=guided["names"])
    assert again.to_json() == library.to_json()
    # Derived primitives as `--reversible --hold`.
    derived = cgda.primitives(guided, tau=0.5, count=15, reversible=True, hold=True)
    assert len(derived) == 31


def test_library_round_trips_through_its_file(paint_files, tmp_path):
    library = cgda.Library.load(str(tmp_path / "library.json"))
    library.save(str(tmp_path / "copy.json"))
    assert (tmp_path / "copy.json").read_text() == (tmp_path / "library.json").read_text()
    assert cgda.Library.from_json(library.to_dict()).to_json() == library.to_json()
    assert library.tau_s == 0.5 and len(library.joints) == 4
    assert library.rate_hz == pytest.approx(50.0, abs=1e-9)


def test_execute_matches_the_cli(cli, paint_files):
    tmp_path, _ = paint_files
    cli("search", "--task", TASK, "--library", "library.json", "--reference", "paint.csv",
        "-o", "solution.json", "-q")
    sequence = read_json(tmp_path / "solution.json")["sequence"]
    cli("execute", "--scene", TASK, "--library", "library.json", "--sequence",
        ",".join(map(str, sequence)), "-o", "features.csv", "--joints", "joints.csv")
    run = cgda.execute(cgda.Library.load(str(tmp_path / "library.json")), sequence, scene=TASK)
    for key, file in [("features", "features.csv"), ("joints", "joints.csv")]:
        expected = read_series(tmp_path / file)
        assert run[key]["names"] == expected["names"]
        np.testing.assert_allclose(run[key]["t"], expected["t"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(run[key]["values"], expected["values"], rtol=0, atol=1e-12)
    assert run["path"].shape == (len(run["joints"]["t"]), 3)
    # The tool path is FK of the joints.
    positions, _ = cgda.Robot.teo().fk(run["joints"]["values"])
    np.testing.assert_allclose(run["path"], positions, rtol=0, atol=1e-12)


def test_an_infeasible_sequence_raises_the_cli_message(cgda_bin, paint_files):
    import subprocess

    tmp_path, _ = paint_files
    # This library's primitive 1 after 3 leaves the elbow's range.
    done = subprocess.run(
        [str(cgda_bin), "execute", "--scene", TASK, "--library", "library.json",
         "--sequence", "3,1,4", "-o", "f.csv"], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 2
    message = done.stderr.strip().removeprefix("error: ")
    library = cgda.Library.load(str(tmp_path / "library.json"))
    with pytest.raises(cgda.CgdaError) as e:
        cgda.execute(library, [3, 1, 4], scene=TASK)
    assert str(e.value) == message
    assert "outside its limits" in message


# What depends on the run and not on the inputs: the wall-clock, the work
# done in parallel (it depends on the thread count) and the
# file names the CLI was given.
VOLATILE_STATS = ("seconds", "nodes_per_second", "threads", "primitives_executed", "fk_samples")
VOLATILE_PARAMETERS = ("library", "reference", "threads", "inputs")


def comparable(solution):
    s = json.loads(json.dumps(solution))
    for k in VOLATILE_STATS:
        s["stats"].pop(k)
    for k in VOLATILE_PARAMETERS:
        s["parameters"].pop(k)
    return s


@pytest.mark.parametrize("engine", cgda.ENGINES)
def test_search_and_retime_match_the_cli(cli, paint_files, engine):
    tmp_path, _ = paint_files
    # The task's settings, time in the search included, both ways.
    cli("search", "--task", TASK, "--library", "library.json", "--reference", "paint.csv",
        "--engine", engine, "-o", "solution.json", "--joints", "joints.csv",
        "--features", "features.csv", "-q")
    library = cgda.Library.load(str(tmp_path / "library.json"))
    reference = read_series(tmp_path / "paint.csv")
    solution = cgda.search(library, reference, task=TASK, engine=engine, threads=1)
    expected = read_json(tmp_path / "solution.json")
    assert solution["stats"]["engine"] == engine
    assert solution["parameters"]["threads"] == 1
    assert_close_tree(comparable(solution), comparable(expected))
    # The timed trajectory: `--joints` and `--features`.
    timed = cgda.retime(solution, library)
    joints = read_series(tmp_path / "joints.csv")
    assert timed["joints"]["names"] == joints["names"]
    np.testing.assert_allclose(timed["t"], joints["t"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(timed["joints"]["values"], joints["values"], rtol=0, atol=1e-12)
    dof = len(timed["names"])
    np.testing.assert_array_equal(timed["positions"], timed["joints"]["values"][:, :dof])
    np.testing.assert_array_equal(timed["velocities"], timed["joints"]["values"][:, dof:2 * dof])
    np.testing.assert_array_equal(timed["accelerations"], timed["joints"]["values"][:, 2 * dof:])
    features = read_series(tmp_path / "features.csv")
    np.testing.assert_allclose(timed["features"]["values"], features["values"], rtol=0, atol=1e-12)
    assert_close_tree(timed["summary"], expected["timing"])
    np.testing.assert_allclose(timed["arrivals"], [p["arrival_s"] for p in expected["points"]], rtol=0, atol=1e-12)


def test_retime_matches_the_cli_with_other_limits(cli, paint_files):
    tmp_path, _ = paint_files
    cli("search", "--task", TASK, "--library", "library.json", "--reference", "paint.csv",
        "-o", "solution.json", "-q")
    cli("retime", "--solution", "solution.json", "--library", "library.json",
        "-o", "joints-100hz.csv", "--rate", "100", "--acceleration", "60", "--features", "f.csv")
    library = cgda.Library.load(str(tmp_path / "library.json"))
    timed = cgda.retime(read_json(tmp_path / "solution.json"), library, rate=100.0, acceleration=60.0)
    expected = read_series(tmp_path / "joints-100hz.csv")
    np.testing.assert_allclose(timed["t"], expected["t"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(timed["joints"]["values"], expected["values"], rtol=0, atol=1e-12)
    features = read_series(tmp_path / "f.csv")
    np.testing.assert_allclose(timed["features"]["values"], features["values"], rtol=0, atol=1e-12)
    assert timed["summary"]["rate_hz"] == 100.0
    np.testing.assert_allclose(timed["summary"]["acceleration_limit_deg_s2"], 60.0, rtol=1e-12)


def test_search_results_do_not_depend_on_threads(paint_files):
    tmp_path, _ = paint_files
    library = cgda.Library.load(str(tmp_path / "library.json"))
    reference = read_series(tmp_path / "paint.csv")
    one = cgda.search(library, reference, task=TASK, threads=1)
    two = cgda.search(library, reference, task=TASK, threads=2)
    assert comparable(one) == comparable(two)


def less_timings(text):
    """The solution file's text without its wall-clock lines."""
    return "\n".join(
        line for line in text.splitlines()
        if not line.lstrip().startswith(('"seconds"', '"nodes_per_second"')))


def test_the_cli_and_the_bindings_write_the_same_solution_with_a_corridor(cli, paint_files):
    tmp_path, _ = paint_files
    cli("demos", "clean", "-o", "clean")
    cli("generalize", "clean/clean_0.csv", "clean/clean_1.csv", "-o", "clean.csv")
    # The clean task with a corridor: the bindings once searched without it.
    text = dict(cgda_task_texts())["teo-clean"]
    text = text.replace("[search]\n", "[search]\ncorridor_mm = 60.0\n").replace("depth = 4", "depth = 2")
    assert "depth = 2" in text
    (tmp_path / "clean-corridor.toml").write_text(text)
    task, library, reference = (str(tmp_path / f) for f in ("clean-corridor.toml", "library.json", "clean.csv"))
    cli("search", "--task", task, "--library", library, "--reference", reference,
        "--threads", "1", "-q", "-o", "cli.json")
    solution = cgda.search(cgda.Library.load(library), reference, task=task, threads=1,
                           output=str(tmp_path / "py.json"))
    assert less_timings((tmp_path / "py.json").read_text()) == less_timings((tmp_path / "cli.json").read_text())
    assert solution["parameters"]["corridor_mm"] == 60.0
    assert all("corridor_mm" in p for p in solution["points"])
    assert solution["parameters"]["inputs"]["task"]["path"] == task


def cgda_task_texts():
    """The embedded tasks' TOML, from the repository's tasks folder."""
    from conftest import REPO
    return [(p.stem, p.read_text()) for p in (REPO / "tasks").glob("*.toml")]


def test_replay_is_the_cli_page_from_the_files_the_solution_records(cli, paint_files):
    tmp_path, _ = paint_files
    cli("search", "--task", TASK, "--library", "library.json", "--reference", "paint.csv",
        "-o", "solution.json", "-q")
    cli("replay", "--solution", "solution.json", "-o", "replay.html")
    # No library given: the one the solution records, re-opened.
    # The command's own title, which names the library's τ.
    tau = read_json(tmp_path / "library.json")["tau_s"]
    page = cgda.replay(read_json(tmp_path / "solution.json"),
                       title=f"{TASK}: solution.json replayed (τ = {tau} s)",
                       output=str(tmp_path / "py.html"))
    assert page == (tmp_path / "replay.html").read_text() == (tmp_path / "py.html").read_text()
    with pytest.raises(cgda.CgdaError, match="fps: 0"):
        cgda.replay(read_json(tmp_path / "solution.json"), fps=0.0)
