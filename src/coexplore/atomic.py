"""Atomic outputs (issue 23): a file is either its earlier content or the complete new one.

Every output of coexplore -- world exports, run outputs, summaries, reports, bounds caches -- is
written through this module: to a temporary file in the same directory, flushed and fsynced,
then renamed over the target (and the directory fsynced). A write that fails (a full disk) or a
process killed in the middle leaves the earlier file byte-identical.

Commands that write several files at once (a report, a run's outputs, an imported world) write
them into a :func:`staged_directory` first and move them into place only when all of them were
written, so a failure leaves every earlier output as it was, not a mix.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Iterable, Iterator, List, Union

__all__ = ["write_bytes", "write_text", "target", "staged_directory", "fsync_directory",
           "STAGE_PREFIX"]

PathLike = Union[str, os.PathLike]
STAGE_PREFIX = ".coexplore-stage-"
TEMP_PREFIX = ".coexplore-tmp-"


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
    fd, name = tempfile.mkstemp(prefix=TEMP_PREFIX + final.stem[:80] + "-", suffix=final.suffix,
                                dir=directory)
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
    stage = Path(tempfile.mkdtemp(prefix=STAGE_PREFIX, dir=out))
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
