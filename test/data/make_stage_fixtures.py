"""Stage worldfile fixtures (issue 15): a small world in Stage's syntax, written the way real
Stage worlds are (an include with defines, a floorplan bitmap, robots, furniture), plus malformed
variants. Our own work, under the package's licence. Run: python3 make_stage_fixtures.py

stage_rooms.png (120 x 80 px, drawn as 12 x 8 m): a white margin of 10 px all round (Stage crops
the bitmap to its occupied pixels, so the walls span exactly the model's size), an outer wall
2 px thick, an inner wall at x = 60..61 px with a door, and a solid 10 x 5 px block in the
top-left room (which tells the bitmap's up from its down).
"""
from pathlib import Path

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent

DEFS = """# stage_defs.inc - defines as in Stage's map.inc and pioneer.inc
define floorplan model
(
  color "gray30"
  boundary 1
  ranger_return 0.5
  obstacle_return 0    # as Stage's own map.inc; ranger_return makes it a wall
)

define zone model
(
  size [ 4 4 0.01 ]
  obstacle_return 0
  ranger_return -1     # transparent: not drawn
)

define bot position
(
  size [ 0.4 0.4 0.3 ]
  ranger( pose [ 0 0 0 0 ] )
)

define box model ( size [ 0.5 0.5 0.5 ] )
"""

WORLD = """# stage_rooms.world - two rooms, two robots, furniture
include "stage_defs.inc"

resolution 0.02
interval_sim 100

window ( size [ 600 400 ] scale 40 )

floorplan
(
  name "rooms"
  bitmap "stage_rooms.png"
  size [ 11.0 6.0 1.0 ]    # the occupied pixels (100 x 60 px) stretched to 11 x 6 m
  pose [ 1.5 -2.0 0 0 ]
)

bot( name "r0" pose [ -2.0 -2.5 0 90 ] )
bot( name "r1" pose [ 4.0 -3.0 0 -90.0 ] )

box( name "crate" pose [ 3.0 -1.0 0 0 ] )
model
(
  name "table"
  pose [ 5.0 -1.0 0 45 ]
  size [ 1.0 0.6 0.7 ]
  block( points 4 point[0] [ 0 0 ] point[1] [ 2 0 ] point[2] [ 2 1 ] point[3] [ 0 1 ] z [ 0 1 ] )
)
zone( pose [ -1 -3 0 0 ] )
"""

MALFORMED = {
    "stage_missing_bitmap.world": WORLD.replace('"stage_rooms.png"', '"no_such.png"'),
    "stage_bad_pose.world": WORLD.replace("pose [ 4.0 -3.0 0 -90.0 ]", "pose [ 4.0 -3.0 ]"),
    "stage_unclosed.world": WORLD.replace("bot( name \"r1\" pose [ 4.0 -3.0 0 -90.0 ] )",
                                          "bot( name \"r1\" pose [ 4.0 -3.0 0 -90.0 ]"),
    "stage_bad_include.world": WORLD.replace('"stage_defs.inc"', '"missing_defs.inc"'),
    "stage_robot_in_wall.world": WORLD.replace("pose [ -2.0 -2.5 0 90 ]", "pose [ -4.0 -2.5 0 90 ]"),
    "stage_no_floorplan.world": 'include "stage_defs.inc"\nbot( pose [ 0 0 0 0 ] )\n',
}


def rooms_bitmap() -> np.ndarray:
    img = np.full((80, 120), 255, dtype=np.uint8)
    inner = img[10:70, 10:110]          # the occupied bbox: 100 x 60 px
    inner[:2, :] = inner[-2:, :] = 0
    inner[:, :2] = inner[:, -2:] = 0
    inner[:, 50:52] = 0                 # inner wall
    inner[35:45, 50:52] = 255           # its door (10 px = 1.1 m high)
    inner[8:13, 10:20] = 0              # block in the top-left room
    return img


if __name__ == "__main__":
    Image.fromarray(rooms_bitmap(), mode="L").save(HERE / "stage_rooms.png")
    (HERE / "stage_defs.inc").write_text(DEFS)
    (HERE / "stage_rooms.world").write_text(WORLD)
    for name, text in MALFORMED.items():
        (HERE / name).write_text(text)
