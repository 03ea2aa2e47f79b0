"""mobshift for Python: the DP simulation of a Mobile Offshore Base, from numpy.

ctypes over libmobshift.so (the flat API of include/mobshift/session.h); nothing is
compiled for Python. The runs are the CLI's to the bit::

    import mobshift
    r = mobshift.simulate("models/mob/module.yaml", "models/mob/env-ss5.yaml",
                          duration="1h", spring=(1.2e6, 1.7e6, 1.5e10))
    r.columns["x"], r.units["x"], r.summary["x"].std
    d = mobshift.run("models/mob/module.yaml", "models/mob/env-ss5.yaml",
                     scenario="models/mob/scenario-thruster-failure.yaml")
    d.summary["radial_error_p95"].value, d.transitions[0], d.to_pandas()

    with mobshift.World.simulate("models/mob/module.yaml", "models/mob/env-test.yaml") as w:
        w.set("Module", 0, "X_ext", 1e6)
        w.step(100)
        w.get("Module", 0, "x")

    mobshift.shift.run("tests/shift/programs/ball.hs", until=3).trace

The library is found through MOBSHIFT_LIB, next to the package, in the source tree's
build/lib, or on the system's library path (see mobshift._lib).
"""

from . import shift
from .core import (File, Result, SummaryRow, Table, library_path, parse_duration, read_dp,
                   read_env, read_file, read_mob, read_module, read_scenario, run, simulate)
from .errors import ArgumentError, InputError, LookupFailed, MobshiftError, RunError
from .world import World

__version__ = "0.1.0"

__all__ = [
    "ArgumentError", "File", "InputError", "LookupFailed", "MobshiftError", "Result",
    "RunError", "SummaryRow", "Table", "World", "library_path", "parse_duration", "read_dp",
    "read_env", "read_file", "read_mob", "read_module", "read_scenario", "run", "shift",
    "simulate",
]
