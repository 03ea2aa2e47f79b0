"""Files, runs and their results: what ``mobshift simulate`` and ``mobshift run`` do,
from Python, with the same defaults and the same numbers."""

import ctypes
import json
import os

import numpy as np

from . import _lib
from ._lib import call, dec, enc, lib
from .errors import ArgumentError

HOURS_3 = 3 * 3600.0


def parse_duration(value):
    """Seconds from a number or a duration text ('3h', '10min', '1h30min', '90s')."""
    if isinstance(value, str):
        out = ctypes.c_double()
        if not lib.ms_duration_parse(enc(value), ctypes.byref(out)):
            raise ArgumentError(-2, "", 0, 0, f"not a duration: '{value}'", None)
        return out.value
    return float(value)


class File:
    """A configuration file read and checked by the library: a module, environment,
    scenario, DP system or MOB file. Use ``read_module`` and the other readers."""

    def __init__(self, path, kind=None):
        handle = ctypes.c_void_p()
        call(lib.ms_session_file_read, enc(path), enc(kind), ctypes.byref(handle), kind="file")
        self._h = handle

    def __del__(self):
        if getattr(self, "_h", None) and lib is not None:  # lib is None at interpreter exit
            lib.ms_session_file_free(self._h)
        self._h = None

    @property
    def kind(self):
        """'module', 'environment', 'scenario', 'dp_system' or 'mob'."""
        return dec(lib.ms_session_file_kind(self._h))

    @property
    def path(self):
        """The path the file was read from."""
        return dec(lib.ms_session_file_path(self._h))

    @property
    def name(self):
        """The file's ``name:``."""
        return dec(lib.ms_session_file_name(self._h))

    @property
    def seed(self):
        """An environment file's seed (0 for the other kinds)."""
        return lib.ms_session_file_seed(self._h)

    def __repr__(self):
        return f"<mobshift.File {self.kind} '{self.name}' from {self.path}>"


def read_file(path):
    """Reads any configuration file; its ``kind:`` key says which."""
    return File(path)


def read_module(path):
    """Reads a module file (``kind: module``)."""
    return File(path, "module")


def read_env(path):
    """Reads an environment file (``kind: environment``)."""
    return File(path, "environment")


def read_scenario(path):
    """Reads a scenario file (``kind: scenario``)."""
    return File(path, "scenario")


def read_dp(path):
    """Reads a DP system file (``kind: dp_system``)."""
    return File(path, "dp_system")


def read_mob(path):
    """Reads a MOB file (``kind: mob``)."""
    return File(path, "mob")


def _as_file(x, reader):
    if x is None or isinstance(x, File):
        return x
    if isinstance(x, (str, os.PathLike)):
        return reader(x)
    raise TypeError(f"expected a mobshift.File or a path, got {type(x).__name__}")


def _seed(seed):
    return -1 if seed is None else int(seed)


class Table:
    """One table of a run (one CSV file of the CLI).

    Attributes:
        name: the CLI's file name without '.csv' ('timeseries', 'module_m1', 'bridge_1').
        columns: dict column name -> numpy array of float64, in the CLI's column order.
        units: dict column name -> unit ('m', 'rad', 'N m', '-').
    """

    def __init__(self, name, columns, units):
        self.name, self.columns, self.units = name, columns, units

    def header(self):
        """The CLI's CSV header fields: 'name[unit]'."""
        return [f"{c}[{self.units[c]}]" for c in self.columns]

    def to_pandas(self):
        """The table as a pandas DataFrame (units in ``df.attrs['units']``)."""
        import pandas as pd

        df = pd.DataFrame(self.columns)
        df.attrs["units"] = dict(self.units)
        return df

    def __len__(self):
        first = next(iter(self.columns.values()), None)
        return 0 if first is None else len(first)

    def __repr__(self):
        return f"<mobshift.Table {self.name}: {len(self.columns)} columns x {len(self)} rows>"


class SummaryRow:
    """One row of a run's summary: ``name``, ``unit``, ``note`` and its values by field
    (``mean``, ``std``, ``min``, ``max`` for simulate; ``value`` for run), also as
    attributes: ``row.mean``, ``row.value``."""

    def __init__(self, name, unit, note, values):
        self.name, self.unit, self.note, self.values = name, unit, note, values

    def __getattr__(self, field):
        values = self.__dict__.get("values", {})
        if field in values:
            return values[field]
        raise AttributeError(field)

    def __repr__(self):
        vals = ", ".join(f"{k}={v:.6g}" for k, v in self.values.items())
        return f"<{self.name} [{self.unit}] {vals}{'  ' + self.note if self.note else ''}>"


class Result:
    """The outputs of ``simulate`` or ``run``.

    Attributes:
        tables: dict name -> Table (one per CSV file the CLI writes).
        columns: dict name -> numpy array: the only table's columns, or for a MOB every
            table's, named 'TABLE.column' ('module_m1.x', 'bridge_1.usable').
        units: dict of the same names -> unit.
        summary: dict name -> SummaryRow, in the CLI's order (summary.csv).
        summary_fields: the value names of the summary rows.
        transitions: list of dicts, one per mode change (transitions.jsonl); [] for
            simulate.
        transitions_text: the same as the JSON lines the CLI writes.
        report: what the CLI prints on standard output, character for character.
        time, steps, seed: simulated time [s], steps taken, the seed used.
        cpu: CPU time of the time loop [s] (the CLI prints it on stderr).
    """

    def __init__(self, handle):
        try:
            self._read(handle)
        finally:
            lib.ms_session_result_free(handle)

    def _read(self, h):
        self.tables = {}
        for i in range(lib.ms_session_result_table_count(h)):
            name = dec(lib.ms_session_result_table_name(h, i))
            rows = lib.ms_session_result_table_rows(h, i)
            columns, units = {}, {}
            for j in range(lib.ms_session_result_col_count(h, i)):
                col = dec(lib.ms_session_result_col_name(h, i, j))
                data = lib.ms_session_result_col_data(h, i, j)
                columns[col] = np.ctypeslib.as_array(data, shape=(rows,)).copy() if rows else np.empty(0)
                units[col] = dec(lib.ms_session_result_col_unit(h, i, j))
            self.tables[name] = Table(name, columns, units)
        nf = lib.ms_session_result_summary_fields(h)
        self.summary_fields = [dec(lib.ms_session_result_summary_field(h, f)) for f in range(nf)]
        self.summary = {}
        for k in range(lib.ms_session_result_summary_rows(h)):
            values = {f: lib.ms_session_result_summary_value(h, k, j) for j, f in enumerate(self.summary_fields)}
            name = dec(lib.ms_session_result_summary_name(h, k))
            self.summary[name] = SummaryRow(
                name, dec(lib.ms_session_result_summary_unit(h, k)),
                dec(lib.ms_session_result_summary_note(h, k)), values)
        self.transitions_text = dec(lib.ms_session_result_transitions(h))
        self.transitions = [json.loads(x) for x in self.transitions_text.splitlines() if x]
        self.report = dec(lib.ms_session_result_report(h))
        self.time = lib.ms_session_result_time(h)
        self.steps = lib.ms_session_result_steps(h)
        self.seed = lib.ms_session_result_seed(h)
        self.cpu = lib.ms_session_result_cpu(h)
        self._flatten()

    def _flatten(self):
        if len(self.tables) == 1:
            (t,) = self.tables.values()
            self.columns, self.units = t.columns, t.units
            return
        self.columns, self.units = {}, {}
        for t in self.tables.values():
            for c, v in t.columns.items():
                self.columns[f"{t.name}.{c}"] = v
                self.units[f"{t.name}.{c}"] = t.units[c]

    def to_pandas(self, table=None):
        """A pandas DataFrame of one table (the only one by default), or for a MOB without
        table a dict name -> DataFrame. Units in ``df.attrs['units']``."""
        if table is not None:
            return self.tables[table].to_pandas()
        if len(self.tables) == 1:
            return next(iter(self.tables.values())).to_pandas()
        return {n: t.to_pandas() for n, t in self.tables.items()}

    def summary_frame(self):
        """The summary as a pandas DataFrame indexed by name (unit, note, the fields)."""
        import pandas as pd

        rows = [{"name": r.name, "unit": r.unit, "note": r.note, **r.values} for r in self.summary.values()]
        return pd.DataFrame(rows).set_index("name")

    def __repr__(self):
        tabs = ", ".join(f"{t.name} {len(t.columns)}x{len(t)}" for t in self.tables.values())
        return f"<mobshift.Result {self.time:g} s, {self.steps} steps, seed {self.seed}: {tabs}>"


def _spring(spring):
    if spring is None:
        return None
    values = [float(x) for x in spring]
    if len(values) != 3:
        raise ArgumentError(-2, "", 0, 0, "spring needs KX,KY,KPSI (three numbers >= 0)", None)
    return (ctypes.c_double * 3)(*values)


def simulate(module, env, duration=HOURS_3, dt=0.5, seed=None, every=1, spring=None):
    """Runs what ``mobshift simulate MODULE --env ENV`` runs: one module in one
    environment, free-floating or held by a spring, RK4 at the fixed step dt.

    Args:
        module: a module File or path.
        env: an environment File or path.
        duration: seconds, or '3h', '10min', ...; a whole number of steps (default 3 h).
        dt: the step [s] (default 0.5).
        seed: replaces the environment file's seed (default: the file's).
        every: keep every N-th step in the table (the statistics use every step).
        spring: (kx, ky, kpsi) [N/m, N/m, N m/rad] replacing the module file's.

    Returns:
        a Result with the table 'timeseries' and the summary (mean, std, min, max).
    """
    m, e = _as_file(module, read_module), _as_file(env, read_env)
    out = ctypes.c_void_p()
    call(lib.ms_session_simulate, m._h, e._h, parse_duration(duration), parse_duration(dt),
         _seed(seed), int(every), _spring(spring), ctypes.byref(out))
    return Result(out)


def run(model, env, scenario=None, dp=None, supervisor=None, duration=HOURS_3, dt=0.5,
        warmup=600.0, seed=None, every=1):
    """Runs what ``mobshift run MODEL --env ENV`` runs: one module on dynamic positioning,
    or a MOB of several (a ``kind: mob`` file), under a scenario.

    Args:
        model: a module or MOB File or path.
        env: an environment File or path.
        scenario: a scenario File or path (default: station keeping at the origin).
        dp: a DP system File or path replacing the module's ``dp`` key.
        supervisor: a MOB run's SHIFT supervisor file (replaces the MOB file's).
        duration, dt: as in simulate (default 3 h, 0.5 s).
        warmup: start-up excluded from every statistic [s] or '10min' (default 600 s).
        seed: replaces the environment file's seed (default: the file's).
        every: keep every N-th step in the tables.

    Returns:
        a Result: the table 'timeseries' (a MOB: 'module_NAME' and 'bridge_K'), the
        summary (summary.csv's rows), the transitions and the report.
    """
    mdl = _as_file(model, read_file)
    e = _as_file(env, read_env)
    sc = _as_file(scenario, read_scenario)
    d = _as_file(dp, read_dp)
    out = ctypes.c_void_p()
    call(lib.ms_session_run, mdl._h, e._h, sc._h if sc else None, d._h if d else None,
         enc(supervisor), parse_duration(duration), parse_duration(dt), parse_duration(warmup),
         _seed(seed), int(every), ctypes.byref(out))
    return Result(out)


library_path = _lib.path
