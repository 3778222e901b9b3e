"""rviz configs generated for a team (coexplore.ros.rviz_config): one group and one 2D Nav Goal
per robot, relative topics, colours of the assignment lines, the view fitted to the world."""
import pytest
import yaml

from coexplore.ros import rviz_config
from coexplore.ros.conversions import ROBOT_COLOURS
from coexplore.ros.rviz_config import Extent


def _all_topics(node):
    if isinstance(node, dict):
        for k, v in node.items():
            if k in ("Topic", "Marker Topic"):
                yield v
            else:
                yield from _all_topics(v)
    elif isinstance(node, list):
        for v in node:
            yield from _all_topics(v)


@pytest.mark.parametrize("n", [1, 2, 5, 9])
def test_one_group_and_one_goal_tool_per_robot(n):
    robots = rviz_config.robot_names(n)
    cfg = yaml.safe_load(rviz_config.dump(rviz_config.config(robots, Extent(0, 0, 20, 20))))
    groups = [d for d in cfg["Visualization Manager"]["Displays"] if d["Class"] == "rviz/Group"]
    assert [g["Name"].split(" ")[0] for g in groups] == robots
    goals = [t["Topic"] for t in cfg["Visualization Manager"]["Tools"] if t["Class"] == "rviz/SetGoal"]
    assert goals == [f"robot_{i}/move_base_simple/goal" for i in range(n)]
    topics = list(_all_topics(cfg))
    assert topics and not any(t.startswith("/") for t in topics)  # relative: namespaceable
    # the group's colour is the robot's assignment-line colour
    for i, g in enumerate(groups):
        scan = g["Displays"][0]
        expected = "; ".join(str(int(round(255 * c))) for c in ROBOT_COLOURS[i % len(ROBOT_COLOURS)])
        assert scan["Color"] == expected
        assert rviz_config.ROBOT_COLOUR_NAMES[i % 8] in g["Name"]


def test_single_robot_without_namespace_uses_plain_topics():
    cfg = rviz_config.config(rviz_config.robot_names([""]), None)
    group = [d for d in cfg["Visualization Manager"]["Displays"] if d["Class"] == "rviz/Group"][0]
    assert group["Name"] == "robot (red)"
    assert group["Displays"][0]["Topic"] == "base_scan"
    goals = [t["Topic"] for t in cfg["Visualization Manager"]["Tools"] if t["Class"] == "rviz/SetGoal"]
    assert goals == ["move_base_simple/goal"]


@pytest.mark.parametrize("extent", [Extent(0, 0, 20, 20), Extent(-5, 2, 18, 21), Extent(0, 0, 40, 10)])
def test_view_fits_the_world_and_the_legend_without_margins(extent):
    width, height, scale = rviz_config.geometry(extent)
    render_w = width - rviz_config.DOCK_WIDTH
    render_h = height - rviz_config.CHROME_HEIGHT
    view_w = (extent.width + rviz_config.LEGEND_WIDTH_M) * scale
    view_h = extent.height * scale
    # the world + legend fill the render panel up to a few percent of air
    assert 0.95 <= view_w / render_w <= 1.0 and 0.95 <= view_h / render_h <= 1.0
    cfg = rviz_config.config(["a", "b"], extent)
    view = cfg["Visualization Manager"]["Views"]["Current"]
    assert view["X"] == pytest.approx(extent.x0 + (extent.width + rviz_config.LEGEND_WIDTH_M) / 2, abs=1e-3)
    assert view["Y"] == pytest.approx(extent.y0 + extent.height / 2, abs=1e-3)
    assert cfg["Window Geometry"]["Width"] == width and cfg["Window Geometry"]["Height"] == height
    # legend entries lie in the strip right of the world, inside the view
    for label, rgb, x, y in rviz_config.legend_entries(["a", "b"], extent):
        assert extent.x1 < x < extent.x1 + rviz_config.LEGEND_WIDTH_M
        assert extent.y0 < y < extent.y1


@pytest.mark.parametrize("bad, message", [
    (0, "robots count must be in 1..1000"), (True, "robot count or a list"),
    (["a", "a"], "duplicate"), (["", "b"], "only valid for a single robot"), ([], "non-empty list"),
    ("3", "robot count >= 1 or a non-empty list")])
def test_bad_robots_are_rejected_with_the_reason(bad, message):
    with pytest.raises(ValueError, match=message):
        rviz_config.robot_names(bad)


def test_shipped_config_is_the_generated_one():
    """rviz/coexplore.rviz is generate_rviz.py's output for 3 robots in the office."""
    from pathlib import Path
    from coexplore.ros.rviz_node import world_extent

    shipped = (Path(__file__).resolve().parents[2] / "rviz" / "coexplore.rviz").read_text()
    assert shipped == rviz_config.dump(rviz_config.config(rviz_config.robot_names(3),
                                                           world_extent("office")))
