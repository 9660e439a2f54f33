"""Bad input raises cgda.CgdaError with the library's message (which
argument, file or field, what was expected), never a crash."""

import numpy as np
import pytest

import cgda


@pytest.fixture(scope="module")
def library():
    return cgda.primitives(cgda.simulate_guided("teo-paint"), tau=0.5, count=15)


@pytest.fixture(scope="module")
def reference():
    demos = cgda.demonstrations("teo-paint")
    return cgda.generalize(demos["repetitions"], 1.0, names=demos["names"])


def test_cgda_error_is_an_exception():
    assert issubclass(cgda.CgdaError, Exception)
    assert cgda.ENGINES[0] == cgda.DEFAULT_ENGINE == "incremental"
    assert set(cgda.ENGINES) == {"incremental", "naive", "pilot", "beam"}


def test_unknown_task_and_scene(library, reference):
    with pytest.raises(cgda.CgdaError, match="teo-paint"):
        cgda.demonstrations("no-such-task")
    with pytest.raises(cgda.CgdaError, match="no-such-scene"):
        cgda.execute(library, [0], scene="no-such-scene")
    with pytest.raises(cgda.CgdaError, match="scene: none given"):
        cgda.execute(library, [0])
    with pytest.raises(cgda.CgdaError, match="epsilon: not given, and there is no task"):
        cgda.search(library, reference, scene="teo-paint")


def test_unknown_engine_lists_the_engines(library, reference):
    with pytest.raises(cgda.CgdaError, match="incremental, naive, pilot, beam"):
        cgda.search(library, reference, task="teo-paint", engine="astar")


def test_bad_search_settings(library, reference):
    with pytest.raises(cgda.CgdaError, match="threads: 0"):
        cgda.search(library, reference, task="teo-paint", threads=0)
    with pytest.raises(cgda.CgdaError, match="time_limit"):
        cgda.search(library, reference, task="teo-paint", time_limit=-1.0)
    with pytest.raises(cgda.CgdaError, match="acceleration: -5"):
        cgda.search(library, reference, task="teo-paint", acceleration=-5.0)
    with pytest.raises(cgda.CgdaError, match="width: 0; give 1 to 1000"):
        cgda.search(library, reference, task="teo-paint", width=0)
    with pytest.raises(cgda.CgdaError, match="corridor: must be a positive number of mm"):
        cgda.search(library, reference, task="teo-paint", corridor=-1.0)


def test_conversion_errors_name_the_argument(library, reference):
    # pyo3 would raise OverflowError and TypeError here.
    with pytest.raises(cgda.CgdaError, match=r"depth: expected a whole number .* got -1 \(int\)"):
        cgda.search(library, reference, task="teo-paint", depth=-1)
    with pytest.raises(cgda.CgdaError, match=r"library: expected a cgda.Library .* got \{\} \(dict\)"):
        cgda.search({}, reference, task="teo-paint")
    with pytest.raises(cgda.CgdaError, match="epsilon: expected a number"):
        cgda.search(library, reference, task="teo-paint", epsilon="small")
    with pytest.raises(cgda.CgdaError, match="rate: expected a number"):
        cgda.retime({}, library, rate=[1])


def test_reference_without_the_scene_columns(library):
    bad = {"names": ["x_mm"], "t": np.arange(3.0), "values": np.zeros((3, 1))}
    with pytest.raises(cgda.CgdaError, match="painted_pct"):
        cgda.search(library, bad, task="teo-paint")


def test_bad_series(library):
    with pytest.raises(cgda.CgdaError, match="needs `names`"):
        cgda.primitives(np.zeros((5, 5)), tau=0.5, count=3)
    with pytest.raises(cgda.CgdaError, match="no `t`"):
        cgda.primitives({"names": ["a"], "values": np.zeros((2, 1))}, tau=0.5, count=3)
    with pytest.raises(cgda.CgdaError, match="3 times but 2 rows"):
        cgda.generalize([{"names": ["p"], "t": [0.0, 1.0, 2.0], "values": [[0.0], [1.0]]}], 1.0)
    with pytest.raises(cgda.CgdaError, match="increas"):
        cgda.generalize([np.array([[0.0, 1.0], [0.0, 2.0]])], 1.0)
    with pytest.raises(cgda.CgdaError, match="give `xi`"):
        cgda.primitives(cgda.simulate_guided(), tau=0.5)
    with pytest.raises(cgda.CgdaError, match="Elbow"):
        guided = cgda.simulate_guided()
        guided["names"][3] = "Elbow"
        cgda.primitives(guided, tau=0.5, count=3)


def test_bad_library_and_solution(tmp_path, library):
    path = tmp_path / "library.json"
    path.write_text('{"format": 99}')
    with pytest.raises(cgda.CgdaError, match="format"):
        cgda.Library.load(str(path))
    with pytest.raises(cgda.CgdaError, match="missing.json"):
        cgda.Library.load(str(tmp_path / "missing.json"))
    with pytest.raises(cgda.CgdaError, match="ids 0 to 14"):
        library.primitive(15)
    with pytest.raises(cgda.CgdaError, match="solution"):
        cgda.retime({"format": 1}, library)
    with pytest.raises(cgda.CgdaError):
        cgda.execute(library, [99], scene="teo-paint")
