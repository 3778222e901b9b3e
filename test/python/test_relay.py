"""coexplore.sim.relay.Radio, the ROS relay's core (comm_relay_node), decides as the engine's
TeamKnowledge: fed the same robot positions, every node holds the report of the same tick of
every robot, the groups and the base station's contacts are the same, exchange after exchange,
with robots driving about the office, line of sight, and one robot dying on the way."""
import numpy as np
import pytest

from coexplore.sim import Episode, Simulator
from coexplore.sim.knowledge import TeamKnowledge
from coexplore.sim.relay import Radio, ground_truth_caster


@pytest.mark.parametrize("overrides", [
    dict(comm_range=4.0, comm_model="line_of_sight", comm_relay=True),
    dict(comm_range=6.0, comm_model="disc", comm_relay=False),
    dict(comm_range=5.0, comm_model="disc", comm_relay=True, comm_base_failure=30.0),
])
def test_the_radio_delivers_what_the_engine_exchanges(overrides):
    episode = Episode("office", n_robots=3, seed=1, **overrides)
    params, world = episode.params, episode.world
    sim = Simulator(world, episode.starts, params, noise_seed=1)
    knowledge = TeamKnowledge(sim, params, episode.base_xy)
    radio = Radio(3, params, episode.base_xy, ground_truth_caster(world, params))
    rng = np.random.default_rng(4)
    rows, cols = np.nonzero(world.free_mask)
    split_seen = delivered = 0
    for tick in range(40):
        if tick == 25:
            sim.kill(2)
        for i in range(3):
            if sim.alive(i) and (tick % 6 == 0 or not sim.robots[i].navigator.active):
                k = int(rng.integers(rows.size))
                x, y = world.point_of(rows[k], cols[k])
                sim.send_goal(i, float(x), float(y))
        for _ in range(20):
            sim.step()
        now = sim.time
        if now >= params.comm_base_failure - 1e-9:   # as the engine's episode does
            knowledge.base_alive = False
        knowledge.exchange(now, [None] * 3)
        positions = [(sim.robots[j].x, sim.robots[j].y) if sim.alive(j) else None
                     for j in range(3)]
        deliveries = radio.exchange(now, positions, [f"report of {j}" for j in range(3)])
        delivered += len(deliveries)
        for node, robot, held in deliveries:
            assert node != robot and held.robot == robot and held.payload == f"report of {robot}"
        for node in range(4):
            for robot in range(3):
                mine, theirs = radio.heard[node][robot], knowledge.heard[node][robot]
                assert (mine is None) == (theirs is None), (tick, node, robot)
                if mine is not None:
                    assert mine.stamp == theirs.stamp, (tick, node, robot)
        assert radio.groups == knowledge.groups, tick
        np.testing.assert_array_equal(radio.contact, knowledge.contact)
        split_seen += len(radio.groups) > 1
        assert radio.base_alive == knowledge.base_alive
        if tick >= 25:
            assert all(2 not in g for g in radio.groups)   # dead: no node
    assert split_seen > 3, "the robots never lost contact: the test proves little"
    assert delivered > 10
    assert radio.linked_fraction is not None


def test_an_exchange_needs_every_robot():
    episode = Episode("office", n_robots=2, seed=0, comm_range=5.0)
    radio = Radio(2, episode.params, episode.base_xy)
    with pytest.raises(ValueError, match="2 positions and payloads"):
        radio.exchange(0.0, [(1.0, 1.0)], ["a", "b"])
    # a robot with nothing to report yet (no map) sends nothing, but is a node
    out = radio.exchange(2.0, [episode.base_xy, episode.base_xy], ["a", None])
    assert [(n, r) for n, r, _ in out] == [(1, 0), (2, 0)]


def test_comm_measures_of_a_ros_run_follow_the_engines_definitions():
    from coexplore.sim.relay import CommMeasures
    explorable = np.zeros((4, 5), dtype=bool)
    explorable[:, :4] = True                     # 16 explorable cells
    measures = CommMeasures(explorable, 2)
    unknown = np.full((4, 5), -1, dtype=np.int8)
    a, b = unknown.copy(), unknown.copy()
    a[:2, :] = 0                                 # robot 0 knows rows 0-1 (8 explorable)
    b[1:3, :] = 100                              # robot 1 rows 1-2 (row 1 both)
    measures.on_own_map(0, a)
    measures.on_own_map(1, b)
    measures.on_knowledge_map(0, np.maximum(a, b))
    measures.on_status(1.0, [], 96)
    measures.on_status(None, [1], 500)           # one robot left: no pair
    measures.on_base_map(4.0, a)
    measures.on_base_map(6.0, unknown)           # nothing new
    measures.on_base_map(8.0, np.maximum(a, b))
    out = measures.summary()
    assert out["comm_fraction"] == 1.0 and out["bytes_exchanged"] == 500
    assert out["overlap"] == pytest.approx(5 / 15)   # row 1 of 3 known rows of 5 cells
    assert out["knowledge_coverage"] == [12 / 16, 8 / 16]   # robot 1: its own map
    assert out["base_coverage_final"] == 12 / 16
    assert out["t_base_90"] is None and out["t_base_99"] is None
    assert out["base_coverage_series"] == [[4.0, 0.5], [6.0, 0.5], [8.0, 0.75]]
    assert out["robots_failed"] == [1]
    measures.on_base_map(9.0, np.zeros((4, 5), dtype=np.int8))
    assert measures.summary()["t_base_90"] == 9.0 == measures.summary()["t_base_99"]
