"""The bindings behave as a Python library: Ctrl-C stops a search with
KeyboardInterrupt, help() shows the real defaults."""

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
