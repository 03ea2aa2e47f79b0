#!/usr/bin/python3
"""The MOB demo from Python (what `make demo` runs with `mobshift simulate`): the shipped
module, held by a horizontal spring, through 3 hours of sea state 5 with wind, current and
a soliton passing. Prints the summary and plots the surge when matplotlib is installed.

    /usr/bin/python3 examples/python/demo.py [--duration 3h] [--plot surge.png]

Run it from the source tree (the package is found in python/, the library in build/lib)
or with the package installed and MOBSHIFT_LIB set (docs/python.md).
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "python"))  # in place; an installed one works too

import mobshift  # noqa: E402

# %% The case: module, environment, the spring of the README's demo [N/m, N/m, N m/rad]
parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--duration", default="3h", help="simulated time (default 3h)")
parser.add_argument("--plot", default="surge.png", help="figure file (default surge.png)")
args = parser.parse_args()

module = mobshift.read_module(os.path.join(SOURCE, "models", "mob", "module.yaml"))
env = mobshift.read_env(os.path.join(SOURCE, "models", "mob", "env-ss5.yaml"))

# %% Run it: every output is a numpy array, with its unit
r = mobshift.simulate(module, env, duration=args.duration, spring=(1.2e6, 1.7e6, 1.5e10))
print(r.report, end="")
x, surge_wf = r.columns["x"], r.columns["surge_wf"]
print(f"surge: LF {x.std():.3g} {r.units['x']} std, WF {surge_wf.std():.3g} "
      f"{r.units['surge_wf']} std over {r.time:.0f} s ({r.cpu:.2f} s CPU)")

# %% Plot the surge, low-frequency and wave-frequency parts
try:
    import matplotlib

    matplotlib.use("Agg")  # a file, no display needed
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot (apt-get install python3-matplotlib)")
    sys.exit(0)

t = r.columns["t"] / 3600
fig, ax = plt.subplots(figsize=(9, 4))
ax.plot(t, x + surge_wf, lw=0.4, label="surge, LF + WF")
ax.plot(t, x, lw=1.2, label="surge, LF (x)")
ax.set_xlabel("t [h]")
ax.set_ylabel("surge [m]")
ax.set_title(f"{module.name} in {env.name}")
ax.legend()
fig.tight_layout()
fig.savefig(args.plot, dpi=120)
print(f"plot: {args.plot}")
