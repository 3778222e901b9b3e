"""Pictures of episodes (matplotlib, headless): the final team map, trajectories and starts."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Union

import numpy as np

__all__ = ["plot_episode", "map_image"]

#: Display shades: unknown grey, free white, occupied black.
UNKNOWN_SHADE, FREE_SHADE, OCCUPIED_SHADE = 0.75, 1.0, 0.0
#: Largest image side drawn at full resolution; larger maps are subsampled for the picture.
MAX_PIXELS = 2000


def map_image(grid: np.ndarray) -> np.ndarray:
    """(H, W) float shades of an occupancy grid (row 0 at the bottom when drawn with origin='lower')."""
    img = np.full(grid.shape, UNKNOWN_SHADE, dtype=np.float32)
    img[(grid >= 0) & (grid < 65)] = FREE_SHADE
    img[grid >= 65] = OCCUPIED_SHADE
    return img


def plot_episode(result, path: Union[str, os.PathLike]) -> Path:
    """Writes a PNG of ``result`` (an EpisodeResult) to ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    world = result.world
    summary = result.summary_data
    grid = result.merged_map
    step = max(1, int(np.ceil(max(grid.shape) / MAX_PIXELS)))
    img = map_image(grid[::step, ::step])
    res = world.resolution
    ox, oy = world.origin[0], world.origin[1]
    extent = (ox, ox + grid.shape[1] * res, oy, oy + grid.shape[0] * res)
    fig, ax = plt.subplots(figsize=(8, 8 * grid.shape[0] / max(grid.shape[1], 1) + 0.6))
    ax.imshow(img, cmap="gray", vmin=0, vmax=1, origin="lower", extent=extent,
              interpolation="nearest")
    colours = plt.get_cmap("tab10")
    for i, traj in enumerate(result.trajectories):
        colour = colours(i % 10)
        if len(traj):
            ax.plot(traj[:, 0], traj[:, 1], "-", color=colour, linewidth=1.0,
                    label=f"robot_{i} ({summary['distance_per_robot'][i]:.0f} m)")
        sx, sy = result.starts[i][:2]
        ax.plot(sx, sy, "o", color=colour, markersize=7, markeredgecolor="black")
        fx, fy = result.final_poses[i][:2]
        ax.plot(fx, fy, "s", color=colour, markersize=5, markeredgecolor="black")
    t = summary["t_complete"] if summary["completed"] else summary["sim_time"]
    ax.set_title(f"{summary['world']} · {summary['strategy']} · {summary['n_robots']} robots · "
                 f"seed {summary['seed']}\ncoverage {summary['final_coverage']:.3f} at "
                 f"{t:.0f} s ({'complete' if summary['completed'] else 'not complete'}); "
                 f"o start, ■ end")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    if len(result.trajectories) <= 12:
        ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
