"""The install space works alone: `make install`'s files, staged with DESTDIR into a temporary
directory, are mounted at the configured prefix in a private mount namespace in which the checkout
and the build workspace are hidden under empty tmpfs mounts; a clean environment sources only
`<prefix>/setup.bash` and runs the CLI, the Python package, the messages, rospack and a short
headless `sim.launch` (sim_node, map_merge_node, frontier_node, allocator_node, recorder_node).

Run by `make test-install` (part of `make test`) after `make build`; needs root (unshare, mount).
"""
from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
WS = Path(os.environ.get("COEXPLORE_WS", REPO / "build" / "ws"))


def _cache_value(name: str) -> str:
    for line in (WS / "build" / "CMakeCache.txt").read_text().splitlines():
        if line.startswith(name + ":"):
            return line.split("=", 1)[1]
    raise AssertionError(f"{name} not in {WS}/build/CMakeCache.txt")


@pytest.fixture(scope="module")
def staged(tmp_path_factory):
    """DESTDIR install of the built workspace; returns (stage_dir, prefix)."""
    if not (WS / "build" / "CMakeCache.txt").exists():
        pytest.fail(f"no built workspace at {WS}: run make build first")
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        pytest.fail("the install-space test needs root and unshare(1) to hide the checkout")
    stage = tmp_path_factory.mktemp("stage")
    env = dict(os.environ, DESTDIR=str(stage))
    done = subprocess.run(["cmake", "--build", str(WS / "build"), "--target", "install"],
                          env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    prefix = _cache_value("CMAKE_INSTALL_PREFIX")
    return stage, prefix


def _isolated(stage: Path, prefix: str, script: str, timeout: float = 120):
    """Runs bash `script` with only the install space: checkout and workspace hidden."""
    hidden = sorted({str(REPO), str(WS.resolve())}, key=len)
    hide = "\n".join(f"mount -t tmpfs tmpfs {h}" for h in hidden
                     if not any(h != o and h.startswith(o + "/") for o in hidden))
    port = _free_port()
    script_file = stage / "script.sh"
    script_file.write_text(f"source {prefix}/setup.bash\nset -e -o pipefail\n{script}\n")
    wrapper = textwrap.dedent(f"""\
        set -e
        {hide}
        mkdir -p {prefix}
        mount --bind {stage}{prefix} {prefix}
        if [ -e {REPO}/package.xml ] || [ -e {WS}/devel ]; then echo "checkout still visible"; exit 99; fi
        cd /tmp
        exec env -i HOME=/tmp ROS_HOME={stage}/ros_home PATH=/usr/bin:/bin \\
          ROS_MASTER_URI=http://localhost:{port} COEXPLORE_PORT={port} \\
          bash {script_file}
        """)
    return subprocess.run(["unshare", "--mount", "--propagation", "private", "bash", "-c", wrapper],
                          capture_output=True, text=True, timeout=timeout)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("", 0))
        return s.getsockname()[1]


def test_no_link_into_the_checkout(staged):
    stage, prefix = staged
    root = Path(f"{stage}{prefix}")
    links = [str(p) for p in root.rglob("*") if p.is_symlink()]
    assert links == []
    for script in ["bin/coexplore"] + [f"lib/coexplore/{n}" for n in
                                       ("allocator_node", "comm_relay_node", "map_merge_node",
                                        "recorder_node", "return_node",
                                        "rviz_node", "sim_node", "world_frames", "coexplore")]:
        first = (root / script).read_text().splitlines()[0]
        assert first == "#!/usr/bin/python3", (script, first)


def test_cli_package_and_messages_from_the_install_space(staged):
    stage, prefix = staged
    done = _isolated(stage, prefix, "\n".join([
        "echo PKG=$(rospack find coexplore)",
        "echo CLI=$(command -v coexplore)",
        "coexplore strategies | head -n 3",
        "/usr/bin/python3 -m coexplore strategies >/dev/null && echo MODULE_OK",
        "/usr/bin/python3 -c 'import coexplore, coexplore._core, coexplore.msg; "
        "print(\"PY=\" + coexplore.__file__)'",
        "rosmsg show coexplore/FrontierArray | grep -q '^coexplore/Frontier\\[\\] frontiers' && echo MSG_OK",
        "test -f $(rospack find coexplore)/rviz/coexplore.rviz && echo RVIZ_OK",
        "test -f $(rospack find coexplore)/worlds/office.yaml && echo WORLD_OK",
        "coexplore run --world open --robots 2 --seed 0 --max-time 20 --quiet "
        "| /usr/bin/python3 -c 'import json,sys; print(\"RUN=\" + json.load(sys.stdin)[\"world\"])'",
    ]))
    out = done.stdout
    assert done.returncode == 0, out + done.stderr
    assert f"PKG={prefix}/share/coexplore" in out
    assert f"CLI={prefix}/bin/coexplore" in out
    assert f"PY={prefix}/lib/python3/dist-packages/coexplore/__init__.py" in out
    for mark in ("MODULE_OK", "RVIZ_OK", "WORLD_OK", "RUN=open", "MSG_OK"):
        assert mark in out, out


def test_headless_sim_launch_from_the_install_space(staged):
    stage, prefix = staged
    results = stage / "results"
    done = _isolated(stage, prefix, (
        f"timeout 90 roslaunch -p $COEXPLORE_PORT coexplore sim.launch headless:=true world:=open "
        f"robots:=2 max_time:=20 results_dir:={results} > {stage}/launch.log 2>&1; "
        f"echo LAUNCH_RC=$?"), timeout=150)
    log = (stage / "launch.log").read_text() if (stage / "launch.log").exists() else ""
    assert done.returncode == 0 and "LAUNCH_RC=0" in done.stdout, done.stdout + done.stderr + log
    # every node ran from the install space
    for node in ("sim_node", "map_merge_node", "frontier_node", "allocator_node",
                 "recorder_node"):
        assert f"process[{node}-" in log, (node, log[-3000:])
    summary = json.loads((results / "summary.json").read_text())
    assert summary["world"] == "open" and summary["n_robots"] == 2
    assert summary["sim_time"] >= 19.0 or summary["completed"], summary
    assert summary["final_coverage"] > 0.1, summary
    assert (results / "map.png").stat().st_size > 0
