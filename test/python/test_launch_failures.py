"""A failed launch says so (issue 23, item 4): ``coexplore launch`` exits non-zero and writes
``summary.json`` with ``outcome: failed`` and the reason when a node the run needs refuses its
parameters or dies; a recording works with any results path a shell can express.

Each test runs the real sim.launch through ``coexplore launch`` on a ROS master of its own port
(roslaunch starts it). Before the fix, ``roslaunch`` exited 0 with no results in each case.
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(subprocess.call(["which", "roslaunch"], stdout=subprocess.DEVNULL)
                                != 0, reason="roslaunch not installed")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _launch(tmp_path: Path, results: Path, *args: str, timeout: float = 240):
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{_free_port()}",
               ROS_HOME=str(tmp_path / "ros_home"))
    return subprocess.Popen([sys.executable, "-m", "coexplore", "launch", "--results-dir",
                             str(results), "headless:=true", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            start_new_session=True)


def _descends_from(pid: int, ancestor: int) -> bool:
    """Whether ``ancestor`` is ``pid``'s parent, grandparent, ... (another test's recorder is
    not ours)."""
    for _ in range(6):
        try:
            pid = int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            return False
        if pid == ancestor:
            return True
    return False


def _finish(proc: subprocess.Popen, timeout: float = 240):
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        pytest.fail(f"coexplore launch did not end within {timeout} s: {err[-2000:]}")
    return proc.returncode, out, err


@pytest.mark.parametrize("arg, nodes, text", [
    # sim_node and the recorder both read the world: whichever refuses first
    ("world:=nosuch", ("sim_node", "recorder_node"), "unknown world 'nosuch'"),
    # the recorder reads the allocator's strategy too: whichever refuses first
    ("strategy:=nosuch", ("allocator_node", "recorder_node"), "unknown strategy 'nosuch'"),
    # issue 24: the communication model's values, refused by whichever node reads them first
    # (NaN, an unknown comm_model: test_comm.py, the same one-line errors of SimParams)
    ("comm_range:=-1", ("sim_node", "recorder_node", "comm_relay_node"),
     "parameter comm_range must be a number of metres >= 0"),
    ("coordination:=anarchy", ("sim_node", "recorder_node"),
     "parameter coordination must be one of centralised, decentralised"),
])
def test_a_node_that_refuses_its_parameters_fails_the_launch(tmp_path, arg, nodes, text):
    results = tmp_path / "results dir"
    code, _, err = _finish(_launch(tmp_path, results, arg, "robots:=2"))
    assert code == 1, err[-2000:]
    summary = json.loads((results / "summary.json").read_text())
    assert summary["outcome"] == "failed" and summary["completed"] is False
    node, _, reason = summary["end_reason"].partition(": ")
    assert node in nodes and reason.startswith(text), summary["end_reason"]
    assert f"the run failed: {summary['end_reason']}" in err


def test_a_dead_recorder_fails_the_launch(tmp_path):
    results = tmp_path / "r"
    proc = _launch(tmp_path, results, "world:=open", "robots:=1", "max_time:=600",
                   "realtime_factor:=1.0")
    deadline = time.monotonic() + 120
    pid = None
    while pid is None and time.monotonic() < deadline and proc.poll() is None:
        found = subprocess.run(["pgrep", "-f", "__name:=recorder_node"], capture_output=True,
                               text=True).stdout.split()
        mine = [int(p) for p in found if _descends_from(int(p), proc.pid)]
        pid = mine[0] if mine else None
        time.sleep(0.5)
    assert pid is not None, "recorder_node did not start"
    time.sleep(3.0)
    os.kill(pid, signal.SIGKILL)
    code, _, err = _finish(proc)
    assert code == 1, err[-2000:]
    summary = json.loads((results / "summary.json").read_text())
    assert summary["outcome"] == "failed" and summary["end_reason"].startswith("recorder_node died")


def test_recording_into_a_path_with_spaces_and_quotes(tmp_path):
    results = tmp_path / "my results 'one' $HOME"
    code, _, err = _finish(_launch(tmp_path, results, "world:=open", "robots:=1",
                                   "max_time:=20", "record:=true"))
    assert code == 0, err[-2000:]
    bags = list(results.glob("run_*.bag"))
    assert len(bags) == 1 and bags[0].stat().st_size > 10000, list(results.iterdir())
    assert json.loads((results / "summary.json").read_text())["outcome"] in (
        "completed", "max_time", "gave_up")
    assert "the run ended as planned" in err
