"""A throw-away source repository for the tools that read files at a pinned commit
(tools/floorplans.py, tools/real_maps.py)."""
import subprocess
from pathlib import Path
from typing import Tuple


def _git(repo, *args):
    subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True)


def bare_mirror(work: Path, mirror: Path, slug: str) -> Tuple[Path, str]:
    """Commits everything in the folder ``work`` and clones it bare to ``mirror/slug/repo`` (the
    layout of the machines' mirrors, slug = owner+name); returns (mirror, commit id)."""
    _git(work, "init", "-q")
    _git(work, "add", ".")
    _git(work, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "fixture")
    commit = subprocess.run(["git", "-C", str(work), "rev-parse", "HEAD"], check=True,
                            capture_output=True, text=True).stdout.strip()
    subprocess.run(["git", "clone", "-q", "--bare", str(work), str(mirror / slug / "repo")],
                   check=True, capture_output=True)
    return mirror, commit
