"""Paths where they enter (issue 23): what is read is a regular file, names fit the file system,
and no output is written over an input.

:func:`read_bytes` is the one way input files are read (world files, their includes and images,
sweep and strategy files, plugins, summaries): it opens without blocking, so a FIFO does not
hang, refuses anything that is not a regular file (``/dev/zero``, a FIFO, a directory) before
reading a byte, and reads at most a limit. :func:`is_file` is ``Path.is_file`` that answers
False instead of raising for a name the file system cannot hold (ENAMETOOLONG).
"""
from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import Iterable, Optional, Union

__all__ = ["read_bytes", "is_file", "exists", "check_regular", "refuse_overwrite",
           "NotRegularFileError"]

PathLike = Union[str, os.PathLike]


class NotRegularFileError(OSError):
    """An input path names a device, FIFO, socket or directory."""


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def read_bytes(path: PathLike, limit: Optional[int] = None) -> bytes:
    """The bytes of the regular file ``path`` (at most ``limit``: ``OSError`` EFBIG beyond it).
    ``OSError`` (with the file name) for a missing file, a name too long, a FIFO or device."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise NotRegularFileError(errno.EINVAL, f"{_kind(mode)}, expected a regular file",
                                      os.fspath(path))
        os.set_blocking(fd, True)
        chunks = []
        size = 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if limit is not None and size > limit:
                raise OSError(errno.EFBIG, f"larger than {limit} bytes", os.fspath(path))
            chunks.append(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


def check_regular(path: PathLike) -> None:
    """``OSError`` naming ``path`` unless it is (a link to) a regular file."""
    mode = os.stat(path).st_mode
    if not stat.S_ISREG(mode):
        raise NotRegularFileError(errno.EINVAL, f"{_kind(mode)}, expected a regular file",
                                  os.fspath(path))


def is_file(path: PathLike) -> bool:
    """``Path(path).is_file()``, False (not an exception) for names the OS refuses."""
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def exists(path: PathLike) -> bool:
    """``Path(path).exists()``, False (not an exception) for names the OS refuses."""
    try:
        os.stat(path)
        return True
    except (OSError, ValueError):
        return False


def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def refuse_overwrite(outputs: Iterable[PathLike], sources: Iterable[PathLike]) -> None:
    """``ValueError`` when an output path is one of the files the inputs were read from."""
    sources = [Path(s) for s in sources]
    for out in outputs:
        for source in sources:
            if exists(out) and _same(Path(out), source):
                raise ValueError(f"writing {out} would overwrite the input {source} (choose "
                                 "another output directory or name)")
