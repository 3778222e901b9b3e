"""Running a sweep: local process pool or a dask.distributed cluster, into the results store.

Workers only compute; the calling process writes every finished run to SQLite in its own
transaction, so the store never holds partial runs, and rerunning a sweep skips the runs already
stored (successes and recorded failures; ``retry_failed`` reruns the failures).

The episode-run callable (``run_fn``) takes a :class:`~coexplore.evaluation.sweep.RunSpec` and
returns the engine's result (``.summary()`` and ``.series``) or a ``(summary, series)`` pair.
It defaults to :func:`engine_run`, the in-process engine ``coexplore.sim.Episode``; it must be
picklable (a module-level function) to reach worker processes.
"""
from __future__ import annotations

import functools
import hashlib
import importlib
import os
import signal
import socket
import sys
import time
import traceback
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Union

from coexplore.evaluation.records import split_result
from coexplore.evaluation.store import STATUS_FAILED, ResultStore
from coexplore.evaluation.sweep import RunSpec, Sweep, load_sweep, parse_sweep

__all__ = ["run_sweep", "engine_run", "engine_param_names", "resolve_callable", "SweepOutcome",
           "default_workers", "inputs_digest", "ENGINE_VERSION", "sweep_digests", "pending_runs",
           "check_scheduler", "SCHEDULER_TIMEOUT"]

RunFn = Callable[[RunSpec], Any]
MAX_ERROR_CHARS = 8000
#: Part of every run's inputs digest. Behaviour changes come with a parameter (see
#: ``coexplore.sim.params.V1_BEHAVIOUR``), which the digest holds with every default; bump this
#: when a change alters results without one, so stored runs are rerun.
ENGINE_VERSION = "2"
#: Seconds to reach a dask scheduler (the address is checked first: no DNS name, nothing
#: listening, a port out of range fail at once).
SCHEDULER_TIMEOUT = 10.0
SCHEDULER_SCHEMES = ("tcp", "tls")


@dataclass
class SweepOutcome:
    """What a :func:`run_sweep` call did."""

    total: int            # runs in the sweep
    skipped: int          # already in the store
    done: int             # finished successfully now
    failed: int           # recorded as failed now
    wall_time: float      # seconds
    db: Path

    def line(self) -> str:
        """One-line summary for the terminal."""
        return (f"{self.total} runs: {self.done} done, {self.failed} failed, {self.skipped} "
                f"already stored; {self.wall_time:.1f} s; results in {self.db}")


# -- the real engine --------------------------------------------------------------------------

@functools.lru_cache(maxsize=32)
def _load_world(world_ref: str):
    from coexplore.sim.importers import load_world
    return load_world(world_ref)


def engine_run(run: RunSpec):
    """Run one episode on the in-process engine (``coexplore.sim.Episode``)."""
    from coexplore.sim import Episode   # imported here: worker processes import lazily
    world = _load_world(run.world_ref)
    return Episode(world, strategy=run.strategy_spec, n_robots=run.n_robots, seed=run.seed,
                   **run.params).run()


def engine_param_names() -> Optional[List[str]]:
    """Parameter names the engine accepts, when it publishes them (else ``None``: unchecked).

    Looks for ``Episode.param_names()``, or a defaults mapping ``DEFAULT_PARAMS`` /
    ``DEFAULTS`` / ``default_params`` on ``Episode`` or ``coexplore.sim``.
    """
    try:
        sim = importlib.import_module("coexplore.sim")
        episode = getattr(sim, "Episode")
    except Exception:  # noqa: BLE001 - engine missing or broken: parameters stay unchecked
        return None
    names = getattr(episode, "param_names", None)
    if callable(names):
        try:
            return list(names())
        except Exception:  # noqa: BLE001 - a probe only
            return None
    for owner in (episode, sim):
        for attr in ("DEFAULT_PARAMS", "DEFAULTS", "default_params"):
            value = getattr(owner, attr, None)
            if callable(value):
                try:
                    value = value()
                except Exception:  # noqa: BLE001
                    value = None
            if isinstance(value, Mapping):
                return list(value)
            if hasattr(value, "__dataclass_fields__"):
                return list(value.__dataclass_fields__)
    return None


def resolve_callable(text: str) -> RunFn:
    """``"package.module:function"`` -> the function (for ``--engine``)."""
    module_name, _, attr = text.partition(":")
    if not module_name or not attr:
        raise ValueError(f"--engine must look like package.module:function, got {text!r}")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ValueError(f"--engine: cannot import {module_name!r}: {exc}") from None
    fn = getattr(module, attr, None)
    if not callable(fn):
        raise ValueError(f"--engine: {module_name!r} has no function {attr!r}")
    return fn


def default_workers() -> int:
    """One worker per core available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


# -- what a run depends on ----------------------------------------------------------------------

def _file_digest(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _world_digest(world_ref: str) -> str:
    """The bytes of the world file and its image, or of every file an imported world was read
    from (includes, bitmaps; not the paths: an edited world is rerun)."""
    from coexplore.sim.importers import load_world
    world = load_world(world_ref)
    inputs = list(getattr(world, "inputs", None) or [])
    if not inputs:
        inputs = [world.path] + ([world.image_path] if getattr(world, "image_path", None) else [])
    return ":".join(_file_digest(Path(p)) for p in inputs)


def inputs_digest(run: RunSpec, run_fn: Optional[RunFn] = None,
                  world_digests: Optional[Dict[str, str]] = None) -> str:
    """A digest of the content of everything ``run`` depends on: the world file and image bytes,
    the strategy resolved to its full spec (a named strategy whose definition changed is another
    input), every parameter with its default (for the in-process engine; but not the
    ``SimParams.DIGEST_NEUTRAL_DEFAULTS`` at their defaults, so adding such a parameter leaves the
    stored runs current), the engine (its version, or the ``--engine`` callable's name) and the
    run's robots and seed. ``world_digests`` caches the world part per world reference (within
    one sweep)."""
    from coexplore.evaluation.sweep import canonical_json
    default_engine = run_fn is None or run_fn is engine_run
    cache = {} if world_digests is None else world_digests
    if run.world_ref not in cache:
        try:
            cache[run.world_ref] = _world_digest(run.world_ref)
        except (OSError, ValueError):   # an engine of its own may take other world references
            cache[run.world_ref] = f"ref:{run.world_ref}"
    world = cache[run.world_ref]
    try:
        from coexplore.allocation import get_strategy
        strategy: Any = get_strategy(run.strategy_spec).to_spec()
    except (ImportError, ValueError):
        strategy = run.strategy_spec
    params: Any = run.params
    if default_engine:
        from coexplore.sim.params import SimParams
        try:
            params = SimParams.from_overrides(run.params).digest_dict()
        except ValueError:
            params = run.params
    engine = ENGINE_VERSION if default_engine else \
        f"{getattr(run_fn, '__module__', '?')}:{getattr(run_fn, '__qualname__', repr(run_fn))}"
    text = canonical_json({"world": world, "strategy": strategy, "params": params,
                           "engine": engine, "n_robots": run.n_robots, "seed": run.seed})
    return hashlib.sha256(text.encode()).hexdigest()


def sweep_digests(runs: Iterable[RunSpec], run_fn: Optional[RunFn] = None) -> Dict[Any, str]:
    """Key -> inputs digest of every run (worlds read once per reference)."""
    world_digests: Dict[str, str] = {}
    return {run.key(): inputs_digest(run, run_fn, world_digests) for run in runs}


def pending_runs(runs: Iterable[RunSpec], stored: Mapping[Any, Any], digests: Mapping[Any, str],
                 retry_failed: bool = False) -> List[RunSpec]:
    """The one definition of "still to run" (the sweep, its dry run and the sweep membership a
    report reads all use it): not stored, or stored from other inputs (an edited world or
    strategy, another engine), or -- with ``retry_failed`` -- stored as failed. ``stored`` is
    :meth:`ResultStore.stored` (key -> (status, inputs))."""
    out = []
    for run in runs:
        entry = stored.get(run.key())
        if entry is None or not ResultStore.is_current(entry[1], digests[run.key()]) or \
                (retry_failed and entry[0] == STATUS_FAILED):
            out.append(run)
    return out


def check_scheduler(address: str) -> str:
    """``address`` if it is a dask scheduler address that answers (a TCP connection within
    :data:`SCHEDULER_TIMEOUT`); ``ValueError`` naming it and what is wrong otherwise."""
    from urllib.parse import urlsplit
    text = str(address).strip()
    what = f"--scheduler {text!r}"
    try:
        parts = urlsplit(text)
        port = parts.port
    except ValueError as exc:
        raise ValueError(f"{what}: not an address like tcp://host:8786 ({exc})") from None
    if parts.scheme not in SCHEDULER_SCHEMES or not parts.hostname or port is None \
            or parts.path not in ("", "/"):
        raise ValueError(f"{what}: not an address like tcp://host:8786 (scheme "
                         f"{'/'.join(SCHEDULER_SCHEMES)}, a host and a port)")
    if not 0 < port < 65536:
        raise ValueError(f"{what}: port {port} is not in 1..65535")
    try:
        infos = socket.getaddrinfo(parts.hostname, port, type=socket.SOCK_STREAM)
    except (socket.gaierror, UnicodeError) as exc:
        raise ValueError(f"{what}: cannot resolve host {parts.hostname!r} "
                         f"({getattr(exc, 'strerror', None) or exc})") from None
    last = None
    for family, kind, proto, _, sockaddr in infos:
        try:
            with socket.socket(family, kind, proto) as sock:
                sock.settimeout(SCHEDULER_TIMEOUT)
                sock.connect(sockaddr)
                return text
        except OSError as exc:
            last = exc
    reason = "no answer" if isinstance(last, socket.timeout) else \
        (getattr(last, "strerror", None) or str(last))
    raise ValueError(f"{what}: no scheduler at {parts.hostname}:{port} ({reason} within "
                     f"{SCHEDULER_TIMEOUT:g} s)")


# -- one run, in a worker -----------------------------------------------------------------------

_PR_SET_PDEATHSIG = 1


def _worker_init(parent: int) -> None:
    """In each local worker: die with the parent. A sweep killed with SIGKILL or SIGTERM (no
    Python cleanup) used to leave its workers running episodes for nobody."""
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # pragma: no cover - not Linux: the check below only
        pass
    if os.getppid() != parent:    # the parent died before prctl took effect
        os._exit(1)


def _execute(run_fn: RunFn, run: RunSpec) -> Dict[str, Any]:
    """Run and normalise; never raises for a failing run (the failure is returned)."""
    start = time.perf_counter()
    try:
        summary, samples = split_result(run_fn(run))
        error = None
    except Exception as exc:  # noqa: BLE001 - any failure of a run is recorded, not fatal
        summary, samples = None, []
        text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        error = f"{type(exc).__name__}: {exc}\n{text[-MAX_ERROR_CHARS:]}"
    return {"summary": summary, "samples": samples, "error": error,
            "run_wall_time": time.perf_counter() - start, "host": socket.gethostname()}


# -- the sweep ----------------------------------------------------------------------------------

def _progress(total: int, enabled: bool, name: str):
    from tqdm import tqdm
    return tqdm(total=total, desc=name, unit="run", disable=not enabled, file=sys.stderr,
                dynamic_ncols=True, smoothing=0.1)


def run_sweep(sweep: Union[Sweep, str, os.PathLike, Mapping[str, Any]],
              db: Union[str, os.PathLike], workers: Optional[int] = None,
              scheduler: Optional[str] = None, run_fn: Optional[RunFn] = None,
              progress: bool = True, retry_failed: bool = False,
              limit: Optional[int] = None) -> SweepOutcome:
    """Run every run of ``sweep`` not yet in the store ``db``.

    ``sweep``: a :class:`Sweep`, a sweep file path, or a sweep mapping (validated first).
    ``workers``: local processes (default: one per core; 1 = run in this process).
    ``scheduler``: ``tcp://host:port`` of a dask.distributed scheduler (then ``workers`` is
    ignored). ``run_fn``: the episode-run callable (default :func:`engine_run`).
    ``retry_failed``: rerun runs stored as failed. ``limit``: run at most that many (testing).
    """
    started = time.perf_counter()
    if isinstance(sweep, Mapping):
        sweep = parse_sweep(sweep)
    elif not isinstance(sweep, Sweep):
        sweep = load_sweep(sweep)
    run_fn = run_fn or engine_run
    runs = sweep.runs()
    if scheduler:
        check_scheduler(scheduler)
    _load_world.cache_clear()    # a world edited since an earlier sweep in this process
    digests = sweep_digests(runs, run_fn)
    with ResultStore(db) as store:
        existing = store.stored()
        pending = pending_runs(runs, existing, digests, retry_failed)
        # The sweep's runs are those of its file as it is now: runs stored already (maybe by a
        # sweep of another name) join it, stale ones leave it until they are rerun.
        store.set_sweep(sweep.name, digests)
        skipped = len(runs) - len(pending)
        if limit is not None:
            pending = pending[:max(0, int(limit))]
        counts = {"done": 0, "failed": 0}
        bar = _progress(len(pending), progress, sweep.name)

        def write(run: RunSpec, outcome: Mapping[str, Any]) -> None:
            # Replace what this process saw stored (a retried failure, changed inputs); a row
            # another process wrote meanwhile is handled by record().
            store.record(run, summary=outcome.get("summary"), samples=outcome.get("samples", ()),
                         error=outcome.get("error"), run_wall_time=outcome.get("run_wall_time"),
                         host=outcome.get("host"), replace=run.key() in existing,
                         inputs=digests[run.key()])
            counts["failed" if outcome.get("error") else "done"] += 1
            bar.set_postfix(done=counts["done"], failed=counts["failed"], refresh=False)
            bar.update(1)

        try:
            if not pending:
                pass
            elif scheduler:
                _run_dask(pending, run_fn, scheduler, write)
            elif (workers or default_workers()) <= 1:
                for run in pending:
                    write(run, _execute(run_fn, run))
            else:
                _run_local(pending, run_fn, workers or default_workers(), write)
        finally:
            bar.close()
    return SweepOutcome(total=len(runs), skipped=skipped, done=counts["done"],
                        failed=counts["failed"], wall_time=time.perf_counter() - started,
                        db=Path(db))


def _run_local(pending: Iterable[RunSpec], run_fn: RunFn, workers: int,
               write: Callable[[RunSpec, Mapping[str, Any]], None]) -> None:
    """Process pool with at most ``workers`` runs in flight.

    Keeping the window at ``workers`` means a worker that dies (e.g. a crash in native code)
    takes down only the runs that were running; those are retried one at a time, and a run that
    kills its worker even alone is recorded as failed.
    """
    queue = deque(pending)
    suspects: deque = deque()
    while queue or suspects:
        isolated = bool(suspects)
        source = suspects if isolated else queue
        window = 1 if isolated else workers
        broken: List[RunSpec] = []
        with ProcessPoolExecutor(max_workers=window, initializer=_worker_init,
                                 initargs=(os.getpid(),)) as pool:
            in_flight: Dict[Any, RunSpec] = {}
            pool_ok = True
            while pool_ok and (source or in_flight):
                while source and len(in_flight) < window:
                    run = source.popleft()
                    try:
                        in_flight[pool.submit(_execute, run_fn, run)] = run
                    except BrokenProcessPool:
                        source.appendleft(run)      # never started: back in line
                        pool_ok = False
                        break
                if pool_ok:
                    finished, _ = wait(in_flight, return_when=FIRST_COMPLETED)
                else:   # the pool died: collect what finished, the rest died with it
                    finished = set(in_flight)
                    wait(in_flight)
                for future in finished:
                    run = in_flight.pop(future)
                    try:
                        outcome = future.result()
                    except BrokenProcessPool:
                        broken.append(run)
                        pool_ok = False
                        continue
                    write(run, outcome)
                if not pool_ok:
                    wait(in_flight)
                    for future, run in list(in_flight.items()):
                        if future.exception() is None:
                            write(run, future.result())
                        else:
                            broken.append(run)
                    in_flight.clear()
        for run in broken:
            if isolated:
                write(run, {"error": "worker process died while running this run "
                                     "(crash in the engine?)", "samples": []})
            else:
                suspects.append(run)


def _run_dask(pending: List[RunSpec], run_fn: RunFn, scheduler: str,
              write: Callable[[RunSpec, Mapping[str, Any]], None]) -> None:
    """Submit every run to an existing dask.distributed cluster and write results as they come."""
    from distributed import Client, as_completed

    client = Client(scheduler, timeout=SCHEDULER_TIMEOUT, set_as_default=False)
    try:
        futures = {client.submit(_execute, run_fn, run, pure=False): run for run in pending}
        for future in as_completed(list(futures), loop=client.loop):
            run = futures[future]
            try:
                outcome = future.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: record, go on
                outcome = {"error": f"{type(exc).__name__}: {exc} (dask)", "samples": []}
            write(run, outcome)
            future.release()
    finally:
        client.close()
