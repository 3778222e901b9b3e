"""Atomic outputs (issue 23): a file is either its earlier content or the complete new one.

Every output of coexplore -- world exports, run outputs, summaries, reports, bounds caches -- is
written through this module: to a temporary file in the same directory, flushed and fsynced,
then renamed over the target (and the directory fsynced). A write that fails (a full disk) or a
process killed in the middle leaves the earlier file byte-identical.

Commands that write several files at once (a report, a run's outputs, an imported world) write
them into a :func:`staged_directory` first and move them into place only when all of them were
written, so a failure leaves every earlier output as it was, not a mix.

A process killed while it writes leaves its hidden temporary file or staging directory behind;
their names carry the writer's host and process id, and the next write into the same directory
removes those of this host whose process is gone (never another host's, never a live one's).
"""
from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import socket
import tempfile
from pathlib import Path
from typing import Iterable, Iterator, List, Union

__all__ = ["write_bytes", "write_text", "target", "staged_directory", "fsync_directory",
           "remove_orphans", "STAGE_PREFIX", "TEMP_PREFIX"]

PathLike = Union[str, os.PathLike]
STAGE_PREFIX = ".coexplore-stage-"
TEMP_PREFIX = ".coexplore-tmp-"


def _host_tag() -> str:
    """8 hex digits naming this host (a hostname may hold any character, a pid file name not)."""
    return hashlib.sha256(socket.gethostname().encode()).hexdigest()[:8]


def _owner_tag() -> str:
    """``<host>-<pid>-``: who is writing a temporary file or staging directory."""
    return f"{_host_tag()}-{os.getpid()}-"


def _process_is_gone(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:      # EPERM: alive, another user's
        return False
    return False


def remove_orphans(directory: PathLike) -> List[Path]:
    """Remove the temporary files and staging directories in ``directory`` left by a writer of
    this host that was killed (its process no longer exists); returns what was removed."""
    removed: List[Path] = []
    host = _host_tag()
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return removed
    for entry in entries:
        for prefix in (STAGE_PREFIX, TEMP_PREFIX):
            if not entry.name.startswith(prefix):
                continue
            owner_host, _, rest = entry.name[len(prefix):].partition("-")
            pid_text = rest.partition("-")[0]
            if owner_host != host or not pid_text.isdigit() or int(pid_text) == os.getpid() \
                    or not _process_is_gone(int(pid_text)):
                continue
            path = Path(entry.path)
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(path, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    path.unlink()
            removed.append(path)
    return removed


def fsync_directory(directory: PathLike) -> None:
    """fsync a directory (so a rename in it survives a power cut); best effort."""
    try:
        fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def target(path: PathLike) -> Iterator[Path]:
    """A temporary path next to ``path`` to write to (by any library: savefig, PIL, csv);
    renamed over ``path`` when the block ends without an exception, removed otherwise."""
    final = Path(path)
    directory = final.parent
    # the same suffix: savefig and PIL choose the format by it
    remove_orphans(directory)
    fd, name = tempfile.mkstemp(prefix=TEMP_PREFIX + _owner_tag() + final.stem[:80] + "-",
                                suffix=final.suffix, dir=directory)
    os.close(fd)
    temp = Path(name)
    try:
        yield temp
        _fsync_file(temp)
        if final.exists():
            shutil.copymode(final, temp)
        else:
            os.chmod(temp, 0o666 & ~_umask())
        os.replace(temp, final)
    except BaseException:
        with contextlib.suppress(OSError):
            temp.unlink()
        raise
    fsync_directory(directory)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_bytes(path: PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with target(path) as temp:
        with open(temp, "wb") as handle:
            handle.write(data)
    return Path(path)


def write_text(path: PathLike, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    return write_bytes(path, text.encode(encoding))


@contextlib.contextmanager
def staged_directory(out_dir: PathLike, protect: Iterable[PathLike] = ()) -> Iterator[Path]:
    """A fresh hidden directory inside ``out_dir`` (created if needed) to write a set of
    outputs into; when the block succeeds every file in it is moved to the same relative path
    in ``out_dir`` (each rename atomic), otherwise nothing in ``out_dir`` changes. Paths handed
    out inside the block are staging paths: map them with ``out_dir / p.relative_to(stage)``.
    ``protect``: the command's inputs; an output that would replace one of them is refused
    (``ValueError``) before anything is moved."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    remove_orphans(out)
    stage = Path(tempfile.mkdtemp(prefix=STAGE_PREFIX + _owner_tag(), dir=out))
    try:
        yield stage
        moved: List[Path] = []
        for source in sorted(p for p in stage.rglob("*") if p.is_file()):
            _fsync_file(source)
            moved.append(source)
        from coexplore.paths import refuse_overwrite
        refuse_overwrite([out / p.relative_to(stage) for p in moved], protect)
        for source in moved:
            final = out / source.relative_to(stage)
            final.parent.mkdir(parents=True, exist_ok=True)
            if final.is_dir():
                raise IsADirectoryError(21, "Is a directory", str(final))
            os.replace(source, final)
        fsync_directory(out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
