"""Running SHIFT programs: ``mobshift.shift.run(file, ...)`` is ``mobshift shift FILE``."""

from .world import World


class ShiftRun:
    """A finished SHIFT run.

    Attributes:
        trace: one dict per component transition (t, type, id, from, to, events).
        trace_text: the same as the JSON lines ``mobshift shift --trace`` writes.
        time: the end time [s].
        transitions: component transitions taken.
        world: the World at the end (read its variables; ``close()`` it when done).
    """

    def __init__(self, world):
        self.world = world
        self.trace_text = world.trace_text
        self.trace = world.trace_records()
        self.time = world.time
        self.transitions = world.transitions

    def __repr__(self):
        return f"<mobshift.shift.ShiftRun t={self.time:g} s, {self.transitions} transitions>"


def run(file, until=None, steps=None, step=0.05, seed=1, semantics="shift", sweep="restart",
        code="auto", cpp=True, defines=(), include=(), libs=(), module=None, env=None):
    """Reads, checks, lowers and runs a SHIFT program as ``mobshift shift`` does:
    until time ``until`` [s] (the last step shortened) or ``steps`` steps (default
    2000 when neither is given), tracing every transition. The other arguments are
    World.shift's. Raises InputError for a bad program (file, line, col of its first
    error) and RunError for a run-time error of the model (Zeno, a nil link, ...)."""
    if until is not None and steps is not None:
        raise ValueError("give until or steps, not both")
    w = World.shift(file, step=step, seed=seed, semantics=semantics, sweep=sweep, code=code,
                    cpp=cpp, defines=defines, include=include, libs=libs, module=module,
                    env=env)
    try:
        w.trace()
        if until is not None:
            w.run_until(until)
        else:
            w.step(2000 if steps is None else steps)
    except BaseException:
        w.close()
        raise
    return ShiftRun(w)
