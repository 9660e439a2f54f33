"""Recognition by DTW: the bindings against `cgda recognize --json` on the
same files, leave-one-out, and bad input."""

import json

import numpy as np
import pytest

import cgda
from conftest import read_series


@pytest.fixture()
def action_files(cli, tmp_path):
    """The CLI's clean and paint demonstrations and their generalizations."""
    for task in ("clean", "paint"):
        cli("demos", task, "-o", task)
        demos = sorted((tmp_path / task).glob(f"{task}_*.csv"))
        cli("generalize", *[d.relative_to(tmp_path) for d in demos], "-o", f"g{task}.csv")
    return tmp_path


def test_recognize_matches_the_cli(cli, action_files):
    tmp = action_files
    out = json.loads(
        cli(
            "recognize", "clean/clean_2.csv", "--action", "clean=gclean.csv",
            "--action", "paint=gpaint.csv", "--window", "0.2", "--json",
        )
    )["queries"][0]
    got = cgda.recognize(
        read_series(tmp / "clean/clean_2.csv"),
        {"clean": read_series(tmp / "gclean.csv"), "paint": read_series(tmp / "gpaint.csv")},
        window=0.2,
    )
    assert got["best"] == out["best"] == "clean"
    assert [s["action"] for s in got["skipped"]] == ["paint"]
    assert got["skipped"][0]["missing"] == ["painted_pct"]
    # The CSVs round-trip every f64, so the scores agree to the bit.
    assert got["scores"][0]["score"] == out["scores"][0]["score"]
    assert got["scales"][0]["group"] == "mm"


def test_generalizations_from_python_are_actions():
    clean = cgda.demonstrations("teo-clean")
    paint = cgda.demonstrations("teo-paint")
    actions = {
        "clean": cgda.generalize(clean["repetitions"], 1.0, names=clean["names"]),
        "paint": cgda.generalize(paint["repetitions"], 1.0, names=paint["names"]),
    }
    query = cgda.demonstrations("teo-paint", seed=7)["repetitions"][0]
    r = cgda.recognize(query, actions, names=["painted_pct"])
    assert r["best"] == "paint" and r["scores"][0]["score"] > 0


def test_leave_one_out_matches_the_cli(cli, action_files):
    tmp = action_files
    out = json.loads(cli("recognize", "--leave-one-out", "clean", "paint", "--json"))
    sets = {
        name: [read_series(p) for p in sorted((tmp / name).glob("*.csv"))]
        for name in ("clean", "paint")
    }
    got = cgda.leave_one_out(sets)
    assert got["confusion"] == out["confusion"] == [[7, 0], [0, 4]]
    assert (got["correct"], got["total"]) == (11, 11)
    np.testing.assert_array_equal(
        [t["scores"][0] or -1 for t in got["trials"]],
        [t["scores"][0] or -1 for t in out["trials"]],
    )


def test_bad_input_raises_cgda_error():
    q = {"names": ["x_mm"], "t": np.arange(3.0), "values": np.zeros((3, 1))}
    p = {"names": ["painted_pct"], "t": np.arange(3.0), "values": np.zeros((3, 1))}
    with pytest.raises(cgda.CgdaError, match="paint: painted_pct"):
        cgda.recognize(q, {"paint": p})
    with pytest.raises(cgda.CgdaError, match="unit, feature, raw"):
        cgda.recognize(q, {"q": q}, scaling="zscore")
    with pytest.raises(cgda.CgdaError, match="DTW window"):
        cgda.recognize(q, {"q": q}, window=-0.1)
    with pytest.raises(cgda.CgdaError, match="at least 2"):
        cgda.leave_one_out({"q": [q]})
    with pytest.raises(cgda.CgdaError, match="list of repetitions"):
        cgda.leave_one_out({"q": q})
