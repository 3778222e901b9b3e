"""The error boundary of every coexplore entry point (issue 23).

Every command (``coexplore run/bench/report/rank/bound/worlds``, ``python3 -m`` modules, the
tools) and every node's main calls its body through :func:`boundary`, which sorts what escapes:

- **bad input or environment** (:data:`INPUT_ERRORS`: ``ValueError`` -- which the project's
  checks raise, naming the file/field and what was expected --, ``OSError`` such as ENOSPC,
  ENAMETOOLONG, EACCES, ``sqlite3.Error``, YAML errors): one line on stderr, exit code 2;
- **anything else** is a bug: one line naming the exception and a file holding its traceback
  (:func:`save_traceback`), exit code 70 (``EX_SOFTWARE``);
- Ctrl-C: ``interrupted``, 130; a closed stdout (``| head``): quiet, 141.

The checks themselves raise where the input enters (:mod:`coexplore.values`, :mod:`coexplore.paths`);
this module only decides how what they raise reaches the user.
"""
from __future__ import annotations

import datetime
import errno
import os
import sqlite3
import sys
import tempfile
import traceback
from pathlib import Path
from typing import Callable, Optional, Sequence, Tuple, Type

__all__ = ["InputError", "INPUT_ERRORS", "USAGE_ERROR", "INTERNAL_ERROR", "boundary",
           "describe", "is_input_error", "save_traceback", "crash_dir"]

USAGE_ERROR = 2
INTERNAL_ERROR = 70          # sysexits.h EX_SOFTWARE
INTERRUPTED = 130
MAX_SHOWN = 160              # characters of a file name shown in a message


class InputError(ValueError):
    """Bad input or environment, already phrased for the user (one line, exit code 2)."""


def _yaml_error() -> Tuple[Type[BaseException], ...]:
    try:
        import yaml
        return (yaml.YAMLError,)
    except ImportError:  # pragma: no cover
        return ()


INPUT_ERRORS: Tuple[Type[BaseException], ...] = (ValueError, OSError, sqlite3.Error) + \
    _yaml_error()

_DISK_FULL = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT}


def _shown(name: object) -> str:
    text = os.fsdecode(name) if isinstance(name, (str, bytes, os.PathLike)) else str(name)
    if not text.isprintable():      # a newline in a file name must not break the one line
        text = repr(text)
    return text if len(text) <= MAX_SHOWN else f"{text[:MAX_SHOWN // 2]}…{text[-MAX_SHOWN // 4:]}" \
        f" ({len(text)} characters)"


def is_input_error(exc: BaseException) -> bool:
    """True for the faults a user can fix (exit code 2)."""
    return isinstance(exc, INPUT_ERRORS)


def describe(exc: BaseException) -> str:
    """One line for a user-input or environment fault: the file an OS error is about and what
    went wrong; the first line of anything else's message."""
    if isinstance(exc, OSError) and not isinstance(exc, (TimeoutError, ConnectionError)) \
            and exc.strerror:
        where = f"{_shown(exc.filename)}: " if exc.filename is not None else ""
        if exc.filename2 is not None:
            where = f"{_shown(exc.filename)} -> {_shown(exc.filename2)}: "
        hint = " (the disk or the file size limit is full; earlier outputs are kept)" \
            if exc.errno in _DISK_FULL else ""
        return f"{where}{exc.strerror}{hint}"
    if isinstance(exc, sqlite3.Error):
        return f"results database: {exc}"
    text = str(exc).strip()
    first = text.splitlines()[0] if text else type(exc).__name__
    if isinstance(exc, OSError) and text:
        first = f"{type(exc).__name__}: {first}" if isinstance(exc, TimeoutError) else first
    return first


def crash_dir() -> Path:
    """Where tracebacks of internal errors go: ``$COEXPLORE_CRASH_DIR``, else the temp dir."""
    return Path(os.environ.get("COEXPLORE_CRASH_DIR") or tempfile.gettempdir())


def save_traceback(prog: str, exc: BaseException, directory: Optional[Path] = None
                   ) -> Optional[Path]:
    """Write ``exc``'s traceback (with the command line) to a new file; returns its path, or
    None when it cannot be written (the caller then prints it)."""
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    slug = "".join(c if c.isalnum() else "_" for c in prog)[:40]
    text = (f"{prog}: internal error at {stamp}\ncommand: {sys.argv!r}\ncwd: {os.getcwd()}\n\n"
            + "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))
    try:
        base = directory or crash_dir()
        base.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f"coexplore-crash-{slug}-{stamp}-", suffix=".txt",
                                    dir=base)
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
        return Path(name)
    except OSError:
        return None


def internal_error_line(prog: str, exc: BaseException, directory: Optional[Path] = None) -> str:
    """The one line an unexpected exception becomes (its traceback saved to a file)."""
    saved = save_traceback(prog, exc, directory)
    what = f"{type(exc).__name__}: {describe(exc)}"[:300]
    if saved is None:
        traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
        return f"{prog}: internal error (a bug): {what}; traceback above (could not be saved)"
    return f"{prog}: internal error (a bug): {what}; traceback saved to {saved}"


def boundary(prog: str, body: Callable[[Sequence[str]], Optional[int]],
             argv: Sequence[str]) -> int:
    """Run ``body(argv)`` and turn what escapes it into an exit code and one stderr line."""
    try:
        return int(body(argv) or 0)
    except SystemExit as exc:          # argparse's --help (0) and usage errors (2, printed)
        if exc.code is None or isinstance(exc.code, int):
            return 0 if exc.code is None else exc.code
        # sys.exit("message"): the interpreter would print it; the boundary must not lose it
        print(f"{prog}: error: {describe(exc)}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return INTERRUPTED
    except BrokenPipeError:
        # stdout was closed early (e.g. piped into head): not an error worth a line
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except OSError:
            pass
        return 141
    except INPUT_ERRORS as exc:
        print(f"{prog}: error: {describe(exc)}", file=sys.stderr)
        return USAGE_ERROR
    except Exception as exc:  # noqa: BLE001 - the boundary: a bug, reported with its traceback
        print(internal_error_line(prog, exc), file=sys.stderr)
        return INTERNAL_ERROR


def main_of(prog: str, body: Callable[[Sequence[str]], Optional[int]]
            ) -> Callable[[Optional[Sequence[str]]], int]:
    """``main(argv=None)`` for a module or tool: ``body`` behind :func:`boundary`."""
    def main(argv: Optional[Sequence[str]] = None) -> int:
        return boundary(prog, body, list(sys.argv[1:] if argv is None else argv))
    return main
