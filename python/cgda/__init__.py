"""Continuous Goal-Directed Actions from Python.

The bindings of the cgda Rust library (the extension module ``cgda._cgda``,
built with pyo3 and maturin): the robot and its kinematics, the
generalization of demonstrations, guided motor primitives, the execution of
a sequence in a scene, the search (SICS and the robust engines), the
retiming of the found path, its export (ROS 2, MCAP, YARP, CSV) and replay, and the recognition of actions by DTW. Arrays
are numpy ``float64``, one row per sample; a *series* is a dict
``{"names": [...], "t": (n,), "values": (n, w)}`` (what the CLI writes as
CSV); JSON files (solution, generalization, library)
come back as the same plain dicts. Every error of the library is raised as
:class:`CgdaError` with the library's message. Searches release the GIL.

Install from the repository with ``pip install ./python``.
"""

from ._cgda import (
    DEFAULT_ENGINE,
    ENGINES,
    EXPORT_FORMATS,
    SEARCH_DEFAULTS,
    CgdaError,
    Library,
    Robot,
    demonstrations,
    execute,
    export,
    generalize,
    leave_one_out,
    primitives,
    recognize,
    replay,
    retime,
    search,
    simulate_guided,
)

__all__ = [
    "DEFAULT_ENGINE",
    "ENGINES",
    "EXPORT_FORMATS",
    "SEARCH_DEFAULTS",
    "CgdaError",
    "Library",
    "Robot",
    "demonstrations",
    "execute",
    "export",
    "generalize",
    "leave_one_out",
    "primitives",
    "recognize",
    "replay",
    "retime",
    "search",
    "simulate_guided",
]
