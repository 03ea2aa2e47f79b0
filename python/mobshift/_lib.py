"""Finding libmobshift.so and declaring the flat C API of include/mobshift/session.h.

The library is looked for, in this order:

1. the path in the environment variable ``MOBSHIFT_LIB``;
2. a ``libmobshift.so*`` next to this package (copied there by a packager);
3. the build tree, when the package is used in place from the sources
   (``<source>/build/lib/libmobshift.so``);
4. the system's library path (an installed prefix: ``libmobshift.so.0``).
"""

import ctypes
import ctypes.util
import glob
import os

from .errors import raise_for

_here = os.path.dirname(os.path.abspath(__file__))

c_double_p = ctypes.POINTER(ctypes.c_double)
_P = ctypes.c_void_p
_S = ctypes.c_char_p
_I = ctypes.c_int
_L = ctypes.c_long
_D = ctypes.c_double

# name: (result type, argument types); every function of session.h the package calls
_PROTOTYPES = {
    "ms_session_error_create": (_P, []),
    "ms_session_error_free": (None, [_P]),
    "ms_session_error_status": (_I, [_P]),
    "ms_session_error_file": (_S, [_P]),
    "ms_session_error_line": (_I, [_P]),
    "ms_session_error_col": (_I, [_P]),
    "ms_session_error_message": (_S, [_P]),
    "ms_session_error_text": (_S, [_P]),
    "ms_session_file_read": (_I, [_S, _S, ctypes.POINTER(_P), _P]),
    "ms_session_file_free": (None, [_P]),
    "ms_session_file_kind": (_S, [_P]),
    "ms_session_file_path": (_S, [_P]),
    "ms_session_file_name": (_S, [_P]),
    "ms_session_file_seed": (_L, [_P]),
    "ms_session_simulate": (_I, [_P, _P, _D, _D, _L, _L, c_double_p, ctypes.POINTER(_P), _P]),
    "ms_session_run": (_I, [_P, _P, _P, _P, _S, _D, _D, _D, _L, _L, ctypes.POINTER(_P), _P]),
    "ms_session_result_free": (None, [_P]),
    "ms_session_result_table_count": (_I, [_P]),
    "ms_session_result_table_name": (_S, [_P, _I]),
    "ms_session_result_table_rows": (_L, [_P, _I]),
    "ms_session_result_col_count": (_I, [_P, _I]),
    "ms_session_result_col_name": (_S, [_P, _I, _I]),
    "ms_session_result_col_unit": (_S, [_P, _I, _I]),
    "ms_session_result_col_data": (c_double_p, [_P, _I, _I]),
    "ms_session_result_summary_rows": (_I, [_P]),
    "ms_session_result_summary_fields": (_I, [_P]),
    "ms_session_result_summary_field": (_S, [_P, _I]),
    "ms_session_result_summary_name": (_S, [_P, _I]),
    "ms_session_result_summary_unit": (_S, [_P, _I]),
    "ms_session_result_summary_note": (_S, [_P, _I]),
    "ms_session_result_summary_value": (_D, [_P, _I, _I]),
    "ms_session_result_transitions": (_S, [_P]),
    "ms_session_result_report": (_S, [_P]),
    "ms_session_result_time": (_D, [_P]),
    "ms_session_result_steps": (_L, [_P]),
    "ms_session_result_seed": (_L, [_P]),
    "ms_session_result_cpu": (_D, [_P]),
    "ms_session_world_simulate": (_I, [_P, _P, _D, _L, c_double_p, ctypes.POINTER(_P), _P]),
    "ms_session_world_run": (_I, [_P, _P, _P, _P, _S, _D, _L, ctypes.POINTER(_P), _P]),
    "ms_session_world_shift": (
        _I,
        [_S, _D, _L, _S, _S, _S, _I, ctypes.POINTER(_S), _I, ctypes.POINTER(_S), _I,
         ctypes.POINTER(_S), _I, _P, _P, ctypes.POINTER(_P), _P],
    ),
    "ms_session_world_free": (None, [_P]),
    "ms_session_world_step": (_I, [_P, _L, _P]),
    "ms_session_world_run_until": (_I, [_P, _D, _P]),
    "ms_session_world_time": (_D, [_P]),
    "ms_session_world_transitions": (_L, [_P]),
    "ms_session_world_hash": (ctypes.c_uint64, [_P]),
    "ms_session_world_type_count": (_I, [_P]),
    "ms_session_world_type_name": (_S, [_P, _I]),
    "ms_session_world_count": (_L, [_P, _S]),
    "ms_session_world_id": (_L, [_P, _S, _L]),
    "ms_session_world_var_count": (_I, [_P, _S]),
    "ms_session_world_var_name": (_S, [_P, _S, _I]),
    "ms_session_world_get": (_I, [_P, _S, _L, _S, c_double_p, _P]),
    "ms_session_world_set": (_I, [_P, _S, _L, _S, _D, _P]),
    "ms_session_world_mode": (_S, [_P, _S, _L]),
    "ms_session_world_trace": (_I, [_P, _I, _P]),
    "ms_session_world_trace_text": (_S, [_P]),
    "ms_session_world_output_count": (_I, [_P]),
    "ms_session_world_output_name": (_S, [_P, _I]),
    "ms_session_world_output_unit": (_S, [_P, _I]),
    "ms_session_world_outputs": (_I, [_P, c_double_p, _I, _P]),
    "ms_duration_parse": (ctypes.c_bool, [_S, c_double_p]),
}


def _candidates():
    env = os.environ.get("MOBSHIFT_LIB")
    if env:
        return [env]  # asked for: that one or an error, never another
    found = sorted(glob.glob(os.path.join(_here, "libmobshift.so*")))
    source = os.path.dirname(os.path.dirname(_here))
    found.append(os.path.join(source, "build", "lib", "libmobshift.so"))
    system = ctypes.util.find_library("mobshift")
    found += [system] if system else []
    found.append("libmobshift.so.0")
    return found


def _load():
    tried = []
    for path in _candidates():
        if os.sep in path and not os.path.exists(path):
            tried.append(path + " (missing)")
            continue
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            tried.append(f"{path} ({e})")
            continue
        for name, (res, args) in _PROTOTYPES.items():
            fn = getattr(lib, name)
            fn.restype, fn.argtypes = res, args
        return lib, path
    raise ImportError(
        "mobshift: libmobshift.so not found; set MOBSHIFT_LIB to its path (tried: "
        + "; ".join(tried) + ")"
    )


lib, path = _load()


def enc(s):
    """A Python str (or os.PathLike) as the bytes C wants; None stays None."""
    if s is None:
        return None
    return os.fsencode(s)


def dec(b):
    """A C string as a Python str ('' for NULL)."""
    return b.decode("utf-8", "replace") if b is not None else ""


def call(fn, *args, kind=None):
    """Calls a session function whose last argument is the error record; raises the
    matching MobshiftError on a negative status. kind names the call's context for the
    exception's class ("file" for readers)."""
    err = lib.ms_session_error_create()
    if not err:
        raise MemoryError("mobshift: out of memory")
    try:
        status = fn(*args, err)
        if status < 0:
            raise_for(
                status,
                dec(lib.ms_session_error_file(err)),
                lib.ms_session_error_line(err),
                lib.ms_session_error_col(err),
                dec(lib.ms_session_error_message(err)),
                dec(lib.ms_session_error_text(err)),
                kind,
            )
        return status
    finally:
        lib.ms_session_error_free(err)


def strings(items):
    """A list of str as a C array of char * and its length (kept alive by the caller)."""
    items = [enc(x) for x in (items or [])]
    arr = (ctypes.c_char_p * max(1, len(items)))(*items)
    return arr, len(items)
