"""The bindings behave as a Python library: Ctrl-C stops a search or a
retiming with KeyboardInterrupt, help() shows the real defaults."""

import inspect
import os
import signal
import subprocess
import sys
import time

import cgda

# A search of many minutes: the paint task at depth 5, unpruned, naive
# (15^5 sequences per point).
LONG_SEARCH = """
import sys, time, cgda
library = cgda.primitives(cgda.simulate_guided("teo-paint"), tau=0.5, count=15)
demos = cgda.demonstrations("teo-paint")
reference = cgda.generalize(demos["repetitions"], 1.0, names=demos["names"])
print("searching", flush=True)
try:
    cgda.search(library, reference, task="teo-paint", depth=5, prune=False, engine="naive",
                epsilon=1e-9, snap=False)
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_ctrl_c_stops_a_search_with_keyboard_interrupt():
    child = subprocess.Popen([sys.executable, "-c", LONG_SEARCH], stdout=subprocess.PIPE, text=True,
                             env=os.environ.copy())
    assert child.stdout.readline().strip() == "searching"
    time.sleep(1.0)  # well into the search
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=30)
    assert child.returncode == 3, out
    word, at = out.split()
    assert word == "interrupted"
    # Within a second of the signal (the bindings check every 50 ms).
    assert float(at) - sent < 1.0, float(at) - sent


# A retiming of many seconds: the paint task's solution at RATE rows per
# second (millions of rows, each timed, its tool point and features
# measured).
LONG_RETIME = """
import sys, time, cgda
solution, library = sys.argv[1], cgda.Library.load(sys.argv[2])
print("retiming", flush=True)
try:
    cgda.retime(open(solution).read(), library, rate=float(sys.argv[3]))
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
    sys.exit(3)
print("finished", time.monotonic(), flush=True)
"""

#: Rows per second of LONG_RETIME: about 1.6 M rows for the 16 s path.
RATE = 100_000


def test_ctrl_c_stops_a_retime_with_keyboard_interrupt(cli, tmp_path):
    cli("demos", "paint", "-o", "demos")
    demos = sorted((tmp_path / "demos").glob("paint_*.csv"))
    cli("generalize", *[d.relative_to(tmp_path) for d in demos], "-o", "paint.csv")
    cli("guide", "simulate", "-o", "guided.csv")
    cli("primitives", "guided.csv", "--tau", "0.5", "--count", "15", "-o", "library.json")
    cli("search", "--task", "teo-paint", "--library", "library.json", "--reference", "paint.csv",
        "-o", "solution.json", "-q")
    child = subprocess.Popen(
        [sys.executable, "-c", LONG_RETIME, str(tmp_path / "solution.json"),
         str(tmp_path / "library.json"), str(RATE)],
        stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert child.stdout.readline().strip() == "retiming"
    time.sleep(1.0)  # well into the timing
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 3, out
    word, at = out.split()
    assert word == "interrupted"
    assert float(at) - sent < 1.0, float(at) - sent


def test_help_shows_the_real_defaults():
    parameters = inspect.signature(cgda.search).parameters
    assert parameters["engine"].default == cgda.DEFAULT_ENGINE
    for name, value in cgda.SEARCH_DEFAULTS.items():
        assert parameters[name].default == value, name
    for name in ("task", "epsilon", "depth", "corridor", "timing", "rate", "output"):
        assert parameters[name].default is None, name
    for function in (cgda.search, cgda.retime, cgda.execute, cgda.primitives, cgda.generalize):
        assert "..." not in str(inspect.signature(function)), function.__name__
        assert "Ellipsis" not in (function.__text_signature__ or ""), function.__name__
