"""Exceptions of the mobshift package: every failure of the C library becomes a
MobshiftError carrying the position of its first diagnostic."""

# ms_status codes (include/mobshift/status.h)
MS_ERR_NOMEM = -1
MS_ERR_ARG = -2
MS_ERR_IO = -3
MS_ERR_PARSE = -4
MS_ERR_SCHEMA = -5
MS_ERR_NOTFOUND = -6
MS_ERR_TYPE = -7
MS_ERR_LIMIT = -16


class MobshiftError(Exception):
    """A failure of the mobshift library.

    Attributes:
        file: the file of the first diagnostic ('' when none is named).
        line, col: its 1-based line and column (0 when unknown).
        message: its message without the position.
        text: every diagnostic, one per line, as the CLI prints them.
        status: the library's status code (negative).
    """

    def __init__(self, status, file, line, col, message, text):
        self.status, self.file, self.line, self.col = status, file, line, col
        self.message, self.text = message, text or message
        super().__init__(self.text)

    @property
    def position(self):
        """'file:line:col' (or as much of it as is known)."""
        if not self.file:
            return ""
        return f"{self.file}:{self.line}:{self.col}" if self.line else self.file


class InputError(MobshiftError):
    """A bad input file: unreadable, malformed, or breaking its schema or the language."""


class ArgumentError(MobshiftError, ValueError):
    """A bad argument: a step out of range, a duration not a whole number of steps, a
    file of the wrong kind."""


class LookupFailed(MobshiftError, KeyError):
    """A type, component or variable that a world does not have."""

    def __str__(self):  # KeyError would quote the message
        return self.text


class RunError(MobshiftError):
    """A run that failed: Zeno behaviour, a non-finite value, a run-time error of the
    model, a failing plug-in."""


_INPUT = {MS_ERR_IO, MS_ERR_PARSE, MS_ERR_SCHEMA, MS_ERR_TYPE, MS_ERR_LIMIT}


def raise_for(status, file, line, col, message, text, kind=None):
    """Raises the exception class that fits status in the context kind ("file": a file
    being read, "lookup": a world's names)."""
    if status == MS_ERR_NOMEM:
        cls = MobshiftError
    elif kind == "file":
        cls = InputError
    elif kind == "lookup" and status in (MS_ERR_NOTFOUND, MS_ERR_TYPE):
        cls = LookupFailed
    elif status in _INPUT or (status == MS_ERR_NOTFOUND and file):
        cls = InputError
    elif status == MS_ERR_ARG:
        cls = ArgumentError
    elif status == MS_ERR_NOTFOUND:
        cls = LookupFailed
    else:
        cls = RunError
    raise cls(status, file, line, col, message, text)
