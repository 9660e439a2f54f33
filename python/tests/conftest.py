"""Fixtures: the CLI binary the bindings are checked against, and a helper
that runs it into a temporary directory.

The binary is ``$CGDA_BIN`` or ``target/release/cgda`` at the repository's
root; when neither exists, ``cargo build --release`` makes it once.
"""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cgda_bin():
    path = pathlib.Path(os.environ.get("CGDA_BIN", REPO / "target" / "release" / "cgda"))
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "cgda"], cwd=REPO, check=True)
    assert path.exists(), f"no cgda binary at {path}"
    return path


@pytest.fixture()
def cli(cgda_bin, tmp_path):
    """Runs ``cgda ARGS...`` in ``tmp_path``; fails with its stderr."""

    def run(*args):
        done = subprocess.run(
            [str(cgda_bin), *map(str, args)], cwd=tmp_path, capture_output=True, text=True
        )
        assert done.returncode == 0, f"cgda {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


def read_csv(path):
    """A CSV with a header row as (names, (n × columns) array)."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def read_series(path):
    """A CSV series (first column t) as the bindings' series dict."""
    names, values = read_csv(path)
    assert names[0] == "t"
    return {"names": names[1:], "t": values[:, 0], "values": values[:, 1:]}


def read_json(path):
    with open(path) as f:
        return json.load(f)


def assert_close_tree(a, b, path="", rtol=0.0, atol=1e-12):
    """Two JSON-like trees equal, numbers within ``atol`` (+ ``rtol``)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), f"{path}: keys {sorted(a)} vs {sorted(b)}"
        for k in a:
            assert_close_tree(a[k], b[k], f"{path}.{k}", rtol, atol)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths {len(a)} vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close_tree(x, y, f"{path}[{i}]", rtol, atol)
    elif isinstance(a, float) or isinstance(b, float):
        assert b is not None and a is not None, f"{path}: {a} vs {b}"
        np.testing.assert_allclose(a, b, rtol=rtol, atol=atol, err_msg=path)
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"
