"""HouseExpo-format fixtures (issue 15): comb houses, one corridor along the bottom and a row of
rooms above it, each room entered through one door in the corridor wall. The outline walks both
faces of every inner wall, as HouseExpo's ``verts`` do, so inner walls are slits of
``wall`` metres and doors are gaps in them. Our own work, under the package's licence.

``comb_house(...)`` returns the plan as a dict (used by the tests and bench/import_bench.py);
run ``python3 make_houseexpo_fixtures.py`` to rewrite the JSON fixtures of this folder, the
malformed ones included.
"""
import json
from pathlib import Path
from typing import List, Optional, Sequence

HERE = Path(__file__).resolve().parent


def comb_outline(room_widths: Sequence[float], corridor: float, room_depth: float,
                 wall: float, doors: Sequence[float], door_width: float) -> List[List[float]]:
    """Counter-clockwise outline of a corridor ``[0, W] x [0, corridor]`` with rooms of
    ``room_widths`` above a ``wall``-thick slab; room ``i``'s door starts ``doors[i]`` m from its
    left face. Rooms are separated by ``wall``-thick slits."""
    total = sum(room_widths)
    lower, upper, top = corridor, corridor + wall, corridor + wall + room_depth
    lefts, rights, x = [], [], 0.0
    for i, width in enumerate(room_widths):
        lefts.append(x + (wall / 2 if i > 0 else 0.0))
        rights.append(x + width - (wall / 2 if i < len(room_widths) - 1 else 0.0))
        x += width
    pts = [[0.0, 0.0], [total, 0.0], [total, lower]]
    for i in reversed(range(len(room_widths))):
        d0 = lefts[i] + doors[i]
        d1 = d0 + door_width
        if not lefts[i] < d0 < d1 < rights[i]:
            raise ValueError(f"door {i} at {d0:.2f}..{d1:.2f} is outside room "
                             f"{lefts[i]:.2f}..{rights[i]:.2f}")
        pts += [[d1, lower], [d1, upper], [rights[i], upper], [rights[i], top], [lefts[i], top],
                [lefts[i], upper], [d0, upper], [d0, lower]]
    pts += [[0.0, lower]]
    # drop consecutive duplicates (a door flush with a corner)
    out: List[List[float]] = []
    for p in pts:
        p = [round(p[0], 6), round(p[1], 6)]
        if not out or out[-1] != p:
            out.append(p)
    return out


def comb_house(n_rooms: int = 3, room_width: float = 3.0, corridor: float = 1.5,
               room_depth: float = 3.0, wall: float = 0.1, door_width: float = 0.8,
               doors: Optional[Sequence[float]] = None, plan_id: str = "comb") -> dict:
    """A HouseExpo JSON document (dict) of a comb house."""
    widths = [room_width] * n_rooms
    doors = list(doors) if doors is not None else [0.5 * (room_width - door_width)] * n_rooms
    verts = comb_outline(widths, corridor, room_depth, wall, doors, door_width)
    xs, ys = [p[0] for p in verts], [p[1] for p in verts]
    rooms = {"hallway": [[0.0, 0.0, sum(widths), corridor]],
             "bedroom": [[i * room_width, corridor + wall, (i + 1) * room_width,
                          corridor + wall + room_depth] for i in range(n_rooms)]}
    return {"id": plan_id, "room_num": n_rooms + 1,
            "bbox": {"min": [min(xs), min(ys)], "max": [max(xs), max(ys)]},
            "verts": verts, "room_category": rooms}


#: malformed fixtures: file name -> content (text); each breaks one field
MALFORMED = {
    "houseexpo_bad_vert.json": lambda: json.dumps(
        dict(comb_house(2), verts=comb_house(2)["verts"][:5] + [[1.0, "x"]]
             + comb_house(2)["verts"][5:])),
    "houseexpo_no_verts.json": lambda: json.dumps(
        {k: v for k, v in comb_house(2).items() if k != "verts"}),
    "houseexpo_bad_bbox.json": lambda: json.dumps(dict(comb_house(2), bbox={"min": [0, 0]})),
    "houseexpo_bad_rooms.json": lambda: json.dumps(
        dict(comb_house(2), room_category={"kitchen": [[0, 0, 1]]})),
    "houseexpo_truncated.json": lambda: json.dumps(comb_house(2))[:120],
    "houseexpo_flat.json": lambda: json.dumps(
        dict(comb_house(2), verts=[[0, 0], [1, 0], [2, 0], [3, 0]])),
}


if __name__ == "__main__":
    (HERE / "houseexpo_comb.json").write_text(json.dumps(
        comb_house(3, doors=[0.3, 1.1, 1.9], plan_id="comb3")) + "\n")
    for name, make in MALFORMED.items():
        (HERE / name).write_text(make() + "\n")
