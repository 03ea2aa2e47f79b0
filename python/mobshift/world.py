"""A world stepped from Python: the one ``mobshift simulate``, ``mobshift run`` or
``mobshift shift`` steps, its variables read and written by type, id and name."""

import ctypes
import json

from ._lib import call, dec, enc, lib, strings
from .core import _as_file, _seed, _spring, parse_duration, read_env, read_file, read_module
from .core import read_dp, read_scenario


class World:
    """A running world. Make one with ``World.simulate``, ``World.run`` or
    ``World.shift``; close it with ``close()`` or a ``with`` block.

    Components are named by their type and id (the per-type serial the traces use:
    ``Module`` 0, ``Thruster`` 3); variables by name (``x``, ``X_ext``, ``psi``)."""

    def __init__(self, handle):
        self._h = handle

    # ---------------------------------------------------------------- making --

    @classmethod
    def simulate(cls, module, env, dt=0.5, seed=None, spring=None):
        """The world ``mobshift simulate`` steps (one ``Module``, id 0), settled at t = 0."""
        m, e = _as_file(module, read_module), _as_file(env, read_env)
        out = ctypes.c_void_p()
        call(lib.ms_session_world_simulate, m._h, e._h, parse_duration(dt), _seed(seed),
             _spring(spring), ctypes.byref(out))
        return cls(out)

    @classmethod
    def run(cls, model, env, scenario=None, dp=None, supervisor=None, dt=0.5, seed=None):
        """The world ``mobshift run`` steps (a module on DP, or a MOB), settled at t = 0."""
        mdl, e = _as_file(model, read_file), _as_file(env, read_env)
        sc, d = _as_file(scenario, read_scenario), _as_file(dp, read_dp)
        out = ctypes.c_void_p()
        call(lib.ms_session_world_run, mdl._h, e._h, sc._h if sc else None,
             d._h if d else None, enc(supervisor), parse_duration(dt), _seed(seed),
             ctypes.byref(out))
        return cls(out)

    @classmethod
    def shift(cls, file, step=0.05, seed=1, semantics="shift", sweep="restart", code="auto",
              cpp=True, defines=(), include=(), libs=(), module=None, env=None):
        """The world ``mobshift shift FILE`` runs, at t = 0 (global setup done).

        Args mirror the CLI's options: step (--step), seed (--seed), semantics
        ('shift' or 'located'), sweep ('restart' or 'continue'), code ('auto', 'native',
        'bytecode'), cpp (False: --no-cpp), defines (-D, 'N=3'), include (-I), libs
        (--lib), module and env (--module, --env: the MOB type Module made native).
        A source error raises InputError with the first error's file, line and column.
        """
        defs, nd = strings(defines)
        incs, ni = strings(include)
        lbs, nl = strings(libs)
        m = _as_file(module, read_module)
        e = _as_file(env, read_env)
        out = ctypes.c_void_p()
        call(lib.ms_session_world_shift, enc(file), float(step), int(seed), enc(semantics),
             enc(sweep), enc(code), 1 if cpp else 0, defs, nd, incs, ni, lbs, nl,
             m._h if m else None, e._h if e else None, ctypes.byref(out))
        return cls(out)

    def close(self):
        """Frees the world (it cannot be used afterwards)."""
        if getattr(self, "_h", None) and lib is not None:  # lib is None at interpreter exit
            lib.ms_session_world_free(self._h)
        self._h = None

    __del__ = close

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # --------------------------------------------------------------- stepping --

    def step(self, n=1):
        """Takes n steps (each a continuous step and its discrete phase)."""
        call(lib.ms_session_world_step, self._h, int(n))
        return self

    def run_until(self, t):
        """Steps until time t [s] (or '10min'); the last step is shortened to end at t."""
        call(lib.ms_session_world_run_until, self._h, parse_duration(t))
        return self

    @property
    def time(self):
        """The world's time [s]."""
        return lib.ms_session_world_time(self._h)

    @property
    def transitions(self):
        """Component transitions taken so far."""
        return lib.ms_session_world_transitions(self._h)

    @property
    def hash(self):
        """A 64-bit summary of the whole state, bit for bit (equal: identical states)."""
        return lib.ms_session_world_hash(self._h)

    # -------------------------------------------------------------- variables --

    @property
    def types(self):
        """The model's type names (the global type included)."""
        n = lib.ms_session_world_type_count(self._h)
        return [dec(lib.ms_session_world_type_name(self._h, i)) for i in range(n)]

    def ids(self, type):
        """The ids of the live components of a type, in creation order."""
        n = lib.ms_session_world_count(self._h, enc(type))
        if n < 0:
            raise KeyError(f"no type '{type}'")
        return [lib.ms_session_world_id(self._h, enc(type), i) for i in range(n)]

    def vars(self, type):
        """The variable names of a type."""
        n = lib.ms_session_world_var_count(self._h, enc(type))
        if n < 0:
            raise KeyError(f"no type '{type}'")
        return [dec(lib.ms_session_world_var_name(self._h, enc(type), j)) for j in range(n)]

    def get(self, type, id, var):
        """The value of variable var of component (type, id): a number, logical (0/1) or
        symbol (its id); algebraic values are evaluated now."""
        v = ctypes.c_double()
        call(lib.ms_session_world_get, self._h, enc(type), int(id), enc(var), ctypes.byref(v),
             kind="lookup")
        return v.value

    def set(self, type, id, var, value):
        """Writes variable var of component (type, id), at once (between steps). An
        algebraic variable is refused; an input connected to another component keeps
        reading its source."""
        call(lib.ms_session_world_set, self._h, enc(type), int(id), enc(var), float(value),
             kind="lookup")

    def __getitem__(self, key):
        """``w['Module', 0, 'x']`` is ``w.get('Module', 0, 'x')``."""
        return self.get(*key)

    def __setitem__(self, key, value):
        self.set(*key, value)

    def mode(self, type, id):
        """The mode of component (type, id), or None."""
        m = lib.ms_session_world_mode(self._h, enc(type), int(id))
        return dec(m) if m is not None else None

    # ---------------------------------------------------------------- outputs --

    def output_names(self):
        """The columns of this world's row ('t', 'x', ...; [] for a MOB or SHIFT world)."""
        n = lib.ms_session_world_output_count(self._h)
        return [dec(lib.ms_session_world_output_name(self._h, i)) for i in range(n)]

    def output_units(self):
        """dict column -> unit."""
        n = lib.ms_session_world_output_count(self._h)
        return {dec(lib.ms_session_world_output_name(self._h, i)):
                dec(lib.ms_session_world_output_unit(self._h, i)) for i in range(n)}

    def outputs(self):
        """dict column -> value now: the row the CLI would write at this time."""
        names = self.output_names()
        buf = (ctypes.c_double * max(1, len(names)))()
        call(lib.ms_session_world_outputs, self._h, buf, len(names))
        return dict(zip(names, buf))

    # ------------------------------------------------------------------ trace --

    def trace(self, on=True):
        """Starts (or stops) keeping every component transition, as
        ``mobshift shift --trace`` writes them."""
        call(lib.ms_session_world_trace, self._h, 1 if on else 0)
        return self

    @property
    def trace_text(self):
        """The trace so far: JSON lines."""
        return dec(lib.ms_session_world_trace_text(self._h))

    def trace_records(self):
        """The trace so far, one dict per transition."""
        return [json.loads(x) for x in self.trace_text.splitlines() if x]

    def __repr__(self):
        return f"<mobshift.World t={self.time:g} s, {self.transitions} transitions>"
