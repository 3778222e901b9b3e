"""Regression tests of the input validation audit (issue 7 item 5, docs/robustness.md): each case
crashed, hung, ran out of memory or gave an unclear message before its fix."""
import shutil
import time
from pathlib import Path

import pytest
import yaml

from coexplore.cli import main as coexplore_main
from coexplore.evaluation.sweep import MAX_RUNS, SweepError, parse_sweep
from coexplore.sim.params import MAX_LIDAR_BEAMS, SimParams, parse_param_overrides
from coexplore.sim.importers import load_world

DATA = Path(__file__).resolve().parents[1] / "data"
SWEEP = {"worlds": ["maze"], "strategies": ["coexplore"], "robots": [2], "seeds": 1}


def tiny_world(tmp_path, **fields):
    """A copy of test/data/tiny_world with some YAML fields replaced by raw text."""
    shutil.copy(DATA / "tiny_world.pgm", tmp_path / "tiny_world.pgm")
    lines = {"image": "tiny_world.pgm", "resolution": "0.5", "origin": "[-1.0, 2.0, 0.0]",
             "starts": "[[-0.25, 2.75, 0.0]]"}
    lines.update(fields)
    path = tmp_path / "world.yaml"
    path.write_text("".join(f"{k}: {v}\n" for k, v in lines.items()))
    return path


# --- world files ----------------------------------------------------------------------------

@pytest.mark.parametrize("fields, expected", [
    # PyYAML reads exponents without a dot or sign as strings; map_server reads them as numbers
    ({"resolution": "5e-1"}, 0.5),
    ({"resolution": "'0.5'"}, 0.5),
    ({"origin": "[-1.0e0, 2, 0]"}, 0.5),
])
def test_world_numbers_written_as_yaml_strings_are_read_as_numbers(tmp_path, fields, expected):
    world = load_world(tiny_world(tmp_path, **fields))
    assert world.resolution == expected
    assert world.origin == (-1.0, 2.0, 0.0)


@pytest.mark.parametrize("fields, message", [
    ({"resolution": "abc"}, "field 'resolution' must be a number, got 'abc'"),
    ({"resolution": "'nan'"}, "field 'resolution' must be a number, got nan"),
    ({"resolution": "-5e-1"}, "field 'resolution' must be positive"),
    ({"origin": "[a, 0, 0]"}, r"field 'origin' must be \[x, y, yaw\]"),
])
def test_world_non_numbers_are_still_rejected(tmp_path, fields, message):
    with pytest.raises(ValueError, match=message):
        load_world(tiny_world(tmp_path, **fields))


# --- simulation parameters --------------------------------------------------------------------

def test_parameter_values_written_as_yaml_strings_are_read_as_numbers():
    params = SimParams.from_overrides(parse_param_overrides(["max_time=1e3", "lidar_beams=1e2",
                                                             "range_noise=1e-2"]))
    assert (params.max_time, params.lidar_beams, params.range_noise) == (1000.0, 100, 0.01)
    assert isinstance(params.lidar_beams, int)
    with pytest.raises(ValueError, match="parameter max_time must be a positive number, got 'abc'"):
        SimParams.from_overrides({"max_time": "abc"})
    with pytest.raises(ValueError, match="lidar_beams must be an integer >= 1, got 2.5"):
        SimParams.from_overrides({"lidar_beams": "2.5"})


def test_time_step_and_beam_count_are_bounded():
    """time_step=1e-9 ran for hours; lidar_beams=1e9 allocated ~24 GB and was OOM-killed."""
    with pytest.raises(ValueError, match=r"time_step must be >= 0.001 s, got 1e-09"):
        SimParams.from_overrides({"time_step": 1e-9})
    with pytest.raises(ValueError, match=f"lidar_beams must be <= {MAX_LIDAR_BEAMS}"):
        SimParams.from_overrides({"lidar_beams": 10**9})
    assert SimParams.from_overrides({"lidar_beams": MAX_LIDAR_BEAMS}).lidar_beams == MAX_LIDAR_BEAMS


# --- sweep files --------------------------------------------------------------------------------

@pytest.mark.parametrize("changes, message", [
    ({"seeds": 10**10}, r"'seeds' as a count must be >= 1 and <= 1000000, got 10000000000"),
    ({"seeds": [2**64]}, r"'seeds\[0\]' must be a non-negative integer below 2\*\*63"),
    ({"seeds": 400_000, "robots": [1, 2, 3]}, r"the sweep has 1200000 runs .* at most 1000000"),
])
def test_sweeps_too_large_for_memory_or_sqlite_are_rejected_at_once(changes, message):
    """seeds: 10000000000 was a MemoryError; a seed of 2**64 an OverflowError in SQLite."""
    start = time.perf_counter()
    with pytest.raises(SweepError, match=message):
        parse_sweep({**SWEEP, **changes}, check_worlds=False, check_strategies=False)
    assert time.perf_counter() - start < 5.0
    assert MAX_RUNS == 1_000_000


def write_yaml(path, data):
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_bench_checks_parameter_values_before_running(tmp_path, capsys):
    """Bad values used to pass --dry-run and fail every run of the sweep one by one."""
    sweep = write_yaml(tmp_path / "s.yaml", {**SWEEP, "params": {"max_time": -1}})
    db = tmp_path / "r.sqlite"
    assert coexplore_main(["bench", sweep, "--db", str(db), "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert "'params': parameter max_time must be a positive number, got -1" in err
    assert not db.exists()


def test_bench_and_report_reject_a_file_that_is_not_a_database(tmp_path, capsys):
    """Both used to end in a sqlite3.DatabaseError traceback."""
    not_db = tmp_path / "notes.sqlite"
    not_db.write_text("hello, not sqlite\n" * 100)
    sweep = write_yaml(tmp_path / "s.yaml", SWEEP)
    code = coexplore_main(["bench", sweep, "--db", str(not_db), "--workers", "1", "--no-progress",
                           "--engine", "coexplore.evaluation.synthetic:synthetic_run"])
    assert code == 2
    assert f"--db {not_db}: not a usable results database: file is not a database" in \
        capsys.readouterr().err
    assert coexplore_main(["report", "--db", str(not_db), "--out", str(tmp_path / "rep")]) == 2
    assert "not a usable results database" in capsys.readouterr().err
    code = coexplore_main(["bench", sweep, "--db", str(tmp_path), "--workers", "1",
                           "--no-progress", "--engine",
                           "coexplore.evaluation.synthetic:synthetic_run"])
    assert code == 2
    assert "not a usable results database" in capsys.readouterr().err


# --- coexplore run ------------------------------------------------------------------------------

def test_run_rejects_an_unusable_out_directory_before_running(tmp_path, capsys):
    """--out that cannot be created used to raise FileNotFoundError after the whole episode."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    start = time.perf_counter()
    code = coexplore_main(["run", "--world", "maze", "--quiet", "--out", str(blocker / "sub")])
    assert code == 2
    assert time.perf_counter() - start < 10.0   # a maze episode takes longer than that
    assert f"--out {blocker / 'sub'}: cannot create the directory" in capsys.readouterr().err


def test_run_reports_a_robot_that_does_not_fit_at_its_start(capsys):
    """--param robot_radius=5 used to end in a ValueError traceback from the simulator."""
    code = coexplore_main(["run", "--world", "maze", "--quiet", "--param", "robot_radius=5"])
    assert code == 2
    err = capsys.readouterr().err
    assert "coexplore run: error: starts[0]" in err and "radius 5.0 m" in err
    assert "Traceback" not in err


# --- allocator_node parameters (rospy.get_param replaced: no ROS master needed) ---------------

@pytest.fixture
def allocator_params(monkeypatch):
    pytest.importorskip("coexplore.msg")
    import rospy
    from coexplore.ros import allocator_node

    def read(values):
        monkeypatch.setattr(rospy, "get_param",
                            lambda name, default=None: values.get(name.lstrip("~"), default))
        return allocator_node.read_params()
    return read


@pytest.mark.parametrize("values, message", [
    # bool("yes") is True: any string used to switch lockstep on (also "false", see below)
    ({"lockstep": "yes"}, "~lockstep must be true or false, got 'yes'"),
    ({"lockstep": 2}, "~lockstep must be true or false, got 2"),
    # 100000 robots kept the node busy (deaf to SIGINT) for minutes
    ({"robots": 100000}, r"~robots count must be in 0..1000, got 100000"),
    # '' made every tf lookup fail (robot_0/), so every robot was left out for ever
    ({"robot_base_frame": ""}, "~robot_base_frame must be a non-empty frame name, got ''"),
    ({"global_frame": ["a"]}, r"~global_frame must be a frame name, got \['a'\]"),
    ({"switch_cost": -1.0}, r"~switch_cost must be >= 0.0, got -1.0"),
    ({"drop_after": 1.5}, r"~drop_after must be an integer >= 0, got 1.5"),
    ({"drop_after": -2}, r"~drop_after must be an integer >= 0, got -2"),
    ({"progress_across_goals": "maybe"}, "~progress_across_goals must be true or false"),
    ({"gain_timeout": float("nan")}, "~gain_timeout must be a finite number, got nan"),
    ({"failures_per_robot": "maybe"}, "~failures_per_robot must be true or false"),
    ({"map_topic": "a map"}, "~map_topic must be a topic name"),
    # issue 24: the allocator of one robot of a team under limited communication
    ({"claim_timeout": -1.0}, r"~claim_timeout must be >= 0.0, got -1.0"),
    ({"claim_timeout": float("nan")}, "~claim_timeout must be a finite number, got nan"),
    ({"robots": 2, "own_robot": "robot_5", "team_reports": "t/{robot}/r"},
     r"~own_robot must be one of ~robots \(\['robot_0', 'robot_1'\]\) or empty, got 'robot_5'"),
    ({"robots": 2, "own_robot": "robot_1"}, "~own_robot needs ~team_reports"),
    ({"robots": 2, "team_reports": "team/report"}, "~team_reports must be a topic pattern "
     "containing {robot}"),
    ({"team_reports": "team/{robot}/report"}, "~team_reports needs ~robots"),
])
def test_allocator_node_rejects_bad_parameters(allocator_params, values, message):
    with pytest.raises(ValueError, match=message):
        allocator_params(values)


def test_allocator_node_accepts_what_launch_files_pass(allocator_params):
    assert allocator_params({"lockstep": True}).lockstep is True
    assert allocator_params({"lockstep": "false"}).lockstep is False   # as sim_node reads it
    assert allocator_params({"lockstep": 0}).lockstep is False   # roslaunch's if= takes 0/1
    params = allocator_params({"robots": 3, "global_frame": "", "robot_base_frame": "base"})
    assert params.robots == ("robot_0", "robot_1", "robot_2")
    assert (params.global_frame, params.robot_base_frame) == ("", "base")
    rules = allocator_params({"drop_after": 2.0, "switch_cost": 0, "gain_timeout": -1}).rules()
    assert (rules.drop_after, rules.switch_cost, rules.gain_timeout) == (2, 0.0, -1.0)
    params = allocator_params({"robots": 3, "own_robot": "robot_2", "claim_timeout": 60,
                               "team_reports": "team/{robot}/coexplore/team_report"})
    assert (params.own_robot, params.rules().claim_timeout) == ("robot_2", 60.0)


def test_world_origin_far_beyond_float_precision_is_rejected(tmp_path):
    """origin [1e300, 0, 0] loaded, then failed with 'could not find room for 1 robots'."""
    with pytest.raises(ValueError, match=r"field 'origin' must lie within 1e\+09 m of 0"):
        load_world(tiny_world(tmp_path, origin="[1.0e+300, 0, 0]"))


def test_report_into_a_file_is_a_usage_error(tmp_path, capsys):
    """--out naming an existing file used to end in a FileExistsError traceback."""
    sweep = write_yaml(tmp_path / "s.yaml", SWEEP)
    db = str(tmp_path / "r.sqlite")
    assert coexplore_main(["bench", sweep, "--db", db, "--workers", "1", "--no-progress",
                           "--engine", "coexplore.evaluation.synthetic:synthetic_run"]) == 0
    blocker = tmp_path / "report.txt"
    blocker.write_text("")
    capsys.readouterr()
    assert coexplore_main(["report", "--db", db, "--out", str(blocker), "--no-plots"]) == 2
    assert f"cannot write the report to --out {blocker}" in capsys.readouterr().err


# --- robot maps (map_merge_node, recorder_node) -----------------------------------------------

@pytest.mark.parametrize("field, value, message", [
    ("resolution", float("nan"), "resolution must be a positive number of metres per cell, got nan"),
    ("resolution", 0.0, "resolution must be a positive number"),
    ("origin_x", float("inf"), "origin position and orientation must be finite"),
    ("orientation_w", float("nan"), "origin position and orientation must be finite"),
])
def test_robot_maps_with_invalid_geometry_are_rejected(field, value, message):
    """A first robot map with a NaN resolution used to fix map_merge_node's grid for good."""
    pytest.importorskip("nav_msgs.msg")
    from nav_msgs.msg import OccupancyGrid
    from coexplore.ros.conversions import grid_of
    msg = OccupancyGrid()
    msg.info.resolution, msg.info.width, msg.info.height = 0.05, 3, 2
    msg.info.origin.orientation.w = 1.0
    msg.data = [0] * 6
    assert grid_of(msg).shape == (2, 3)
    if field == "resolution":
        msg.info.resolution = value
    elif field == "origin_x":
        msg.info.origin.position.x = value
    else:
        msg.info.origin.orientation.w = value
    with pytest.raises(ValueError, match=message):
        grid_of(msg)


@pytest.mark.parametrize("values, message", [
    ({"slam_like": "yes"}, "~slam_like must be true or false"),
    ({"slam_like": True, "stuck_robots": [1]}, r"~stuck_robots must be a list of robot names"),
    ({"slam_like": True, "slam_min_travel": -0.5}, r"~slam_min_travel must be >= 0.0"),
    ({"slam_like": True, "move_base_start_delay": float("nan")},
     "~move_base_start_delay must be a finite number"),
    ({"slam_like": True, "stuck_abort_after": "soon"}, "~stuck_abort_after must be"),
])
def test_sim_node_slam_like_rejects_bad_parameters(monkeypatch, values, message):
    pytest.importorskip("rospy")
    import rospy
    from coexplore.ros.slam_like import read_slam_like_params
    monkeypatch.setattr(rospy, "get_param",
                        lambda name, default=None: values.get(name.lstrip("~"), default))
    monkeypatch.setattr(rospy, "set_param", lambda name, value: values.update({name[1:]: value}))
    with pytest.raises(ValueError, match=message):
        read_slam_like_params()


def test_sim_node_slam_like_maps_teammates(monkeypatch):
    pytest.importorskip("rospy")
    import rospy
    from coexplore.ros.slam_like import read_slam_like_params
    values = {"filter_teammates": True}
    monkeypatch.setattr(rospy, "get_param",
                        lambda name, default=None: values.get(name.lstrip("~"), default))
    monkeypatch.setattr(rospy, "set_param", lambda name, value: values.update({name[1:]: value}))
    assert read_slam_like_params() is None and values["filter_teammates"] is True   # off
    values["slam_like"] = True
    values["stuck_robots"] = "robot_1, robot_2"
    params = read_slam_like_params()
    assert params.stuck_robots == ("robot_1", "robot_2")
    assert values["filter_teammates"] is False
