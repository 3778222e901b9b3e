"""``coexplore launch``: a launch of the simulated stack that fails when its run fails (issue 23).

``roslaunch`` exits 0 whatever its nodes did: a node that refuses its parameters prints a FATAL
line and the launch ends (or respawns it forever) without results. ``coexplore launch`` runs
``roslaunch coexplore sim.launch ARGS... results_dir:=DIR`` and decides from what happened:

- a node's FATAL line (a refused parameter, a bug with its saved traceback) ends the launch at
  once (respawning a node that refuses its parameters cannot help);
- the recorder or the bag recorder dying is a failure;
- at the end, ``DIR/summary.json`` must be the record of a run that ended as planned
  (:mod:`coexplore.evaluation.summary_check`); with ``record:=true`` a bag must be in ``DIR``.

Otherwise the command exits 1 and ``DIR/summary.json`` says ``outcome: failed`` with the reason
(the recorder's own summary, if it wrote one, is kept with its outcome replaced). Bad arguments
exit 2. Every output goes through :mod:`coexplore.atomic`.

``coexplore record-bag`` is what sim.launch runs for ``record:=true``: ``rosbag record`` with the
bag prefix from the environment (``COEXPLORE_BAG_PREFIX``), so a results path with spaces or
quotes reaches rosbag as one argument (a launch-file ``args=`` string is split at spaces).
"""
from __future__ import annotations

import datetime
import json
import os
import re
import signal
import subprocess
import sys
import threading
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from coexplore import atomic
from coexplore.errors import InputError

__all__ = ["launch_main", "record_bag_main", "failure_reason", "BAG_TOPICS"]

#: Topics sim.launch records (a regular expression for ``rosbag record -e``).
BAG_TOPICS = ("/clock|/tf|/tf_static|/map|/coexplore/.*|/robot_[0-9]+/odom|/robot_[0-9]+/base_scan"
              "|/robot_[0-9]+/base_pose_ground_truth|/robot_[0-9]+/map|/robot_[0-9]+/move_base/.*")
FATAL = re.compile(r"\[FATAL\][^:]*:\s*(.*)")
#: roslaunch's two forms: "[name-7] process has died [pid ...]" and "REQUIRED process
#: [name-6] has died!" (also printed when the recorder ends the launch as planned)
DIED = re.compile(r"\[([^\]\s]+?)(?:-\d+)?\] process has died|process \[([^\]]+?)(?:-\d+)?\] "
                  r"has died")
ANSI = re.compile(r"\x1b\[[0-9;]*m")
SHUTDOWN_GRACE = 30.0


def failure_reason(line: str) -> Optional[str]:
    """The failure a line of roslaunch's output reports (a node's FATAL log line), or None."""
    match = FATAL.search(ANSI.sub("", line))
    if match:
        return match.group(1).strip() or line.strip()
    return None


def died(line: str) -> Optional[str]:
    """The node whose death a line of roslaunch's output reports, or None. (The recorder
    ending the launch is reported so too: a death is a failure only without a valid summary,
    or for the bag recorder before the recorder's end.)"""
    match = DIED.search(ANSI.sub("", line))
    return (match.group(1) or match.group(2)) if match else None


def _args(argv: Sequence[str]) -> Dict[str, str]:
    out: Dict[str, str] = {}
    for item in argv:
        name, sep, value = item.partition(":=")
        if not sep or not name or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise InputError(f"launch argument {item!r} must look like name:=value "
                             "(e.g. world:=office robots:=2 headless:=true)")
        out[name] = value
    return out


def _default_results_dir() -> Path:
    home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y%m%d_%H%M%S")
    return Path(home) / "coexplore_results" / f"launch_{stamp}_{os.getpid()}"


def _write_failed(results: Path, reason: str, args: Dict[str, str]) -> None:
    """``summary.json`` with ``outcome: failed``: the recorder's, if any, with its outcome
    replaced, else a new one holding the launch arguments."""
    path = results / "summary.json"
    summary: Dict[str, object] = {}
    try:
        loaded = json.loads(path.read_text())
        if isinstance(loaded, dict):
            summary = loaded
    except (OSError, ValueError):
        pass
    if summary.get("outcome") == "failed" and summary.get("end_reason"):
        return          # the recorder already says why
    earlier = summary.get("outcome")
    summary.update({"completed": False, "outcome": "failed", "end_reason": reason})
    if earlier is not None:
        summary["recorder_outcome"] = earlier
    summary.setdefault("launch_args", args)
    atomic.write_text(path, json.dumps(summary, indent=2) + "\n")


def launch_main(argv: Sequence[str]) -> int:
    """``coexplore launch [--results-dir DIR] [--launch FILE] NAME:=VALUE...``."""
    import argparse
    parser = argparse.ArgumentParser(
        prog="coexplore launch",
        description="roslaunch coexplore sim.launch with the given arguments; exits non-zero "
                    "(and writes summary.json with outcome: failed) when the run fails.")
    parser.add_argument("--results-dir", default=None,
                        help="where the run's results go (default: a new directory under "
                             "$ROS_HOME/coexplore_results)")
    parser.add_argument("--launch", default="sim.launch", help="launch file of coexplore "
                        "(default: %(default)s)")
    parser.add_argument("args", nargs="*", metavar="NAME:=VALUE", help="launch arguments")
    options = parser.parse_args(list(argv))
    args = _args(options.args)
    if "results_dir" in args:
        if options.results_dir is not None:
            raise InputError("give the results directory once (--results-dir or results_dir:=)")
        options.results_dir = args.pop("results_dir")
    results = Path(os.path.expanduser(options.results_dir)) if options.results_dir else \
        _default_results_dir()
    results.mkdir(parents=True, exist_ok=True)
    results = results.resolve()
    command = ["roslaunch", "coexplore", options.launch] + \
        [f"{k}:={v}" for k, v in args.items()] + [f"results_dir:={results}"]
    print(f"coexplore launch: {' '.join(command)}", file=sys.stderr, flush=True)
    reasons: List[str] = []
    deaths: List[str] = []
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, errors="replace", bufsize=1)
    stopping = threading.Event()

    def stop() -> None:
        if not stopping.is_set():
            stopping.set()
            proc.send_signal(signal.SIGINT)
            threading.Timer(SHUTDOWN_GRACE, lambda: proc.poll() is None and proc.kill()).start()

    previous = signal.signal(signal.SIGINT, lambda *_: stop())
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            sys.stdout.write(line)
            reason = failure_reason(line)
            if reason is not None:
                reasons.append(reason)
                stop()
            node = died(line)
            if node is not None:
                deaths.append(node)
        code = proc.wait()
    finally:
        signal.signal(signal.SIGINT, previous)
    return _verdict(results, reasons, deaths, args, code)


def _verdict(results: Path, reasons: List[str], deaths: List[str], args: Dict[str, str],
             code: int) -> int:
    from coexplore.evaluation.summary_check import check_summary
    recording = str(args.get("record", "false")).lower() == "true"
    if not reasons and recording and "rosbag_record" in deaths and (
            "recorder_node" not in deaths or
            deaths.index("rosbag_record") < deaths.index("recorder_node")):
        reasons.append("the bag recorder (rosbag_record) died during the run")
    if not reasons:
        try:
            check_summary(results)
        except ValueError as exc:
            dead = [n for n in deaths if n != "rosbag_record"]
            reasons.append(f"{dead[0]} died; {exc}" if dead else str(exc))
    if not reasons and recording:
        bags = [p for p in results.glob("*.bag")]
        if not bags:
            reasons.append(f"record:=true but no bag in {results} (the bag recorder failed)")
    if not reasons and code != 0:
        reasons.append(f"roslaunch exited with code {code}")
    if not reasons:
        print(f"coexplore launch: the run ended as planned; results in {results}",
              file=sys.stderr)
        return 0
    _write_failed(results, reasons[0], args)
    print(f"coexplore launch: error: the run failed: {reasons[0]} (summary: "
          f"{results / 'summary.json'})", file=sys.stderr)
    return 1


def record_bag_main(argv: Sequence[str]) -> int:
    """``coexplore record-bag [ROS remappings...]``: exec ``rosbag record -o PREFIX -e TOPICS``
    with PREFIX from ``$COEXPLORE_BAG_PREFIX`` (its directory created first)."""
    prefix = os.environ.get("COEXPLORE_BAG_PREFIX", "")
    if not prefix:
        raise InputError("COEXPLORE_BAG_PREFIX is not set (sim.launch sets it from results_dir)")
    Path(prefix).expanduser().parent.mkdir(parents=True, exist_ok=True)
    from roslib.packages import find_node
    found = find_node("rosbag", "record")
    if not found:
        raise InputError("rosbag's record is not installed (apt install ros-noetic-rosbag)")
    record = found[0]
    os.execv(record, [record, "-o", str(Path(prefix).expanduser()), "-e", BAG_TOPICS] +
             [a for a in argv if ":=" in a])
    return 0  # pragma: no cover - exec does not return
