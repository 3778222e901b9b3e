"""What every coexplore rospy node shares: its entry point and typed private parameters.

:func:`run_node` is the ``main()`` of each node (``scripts/<node>`` calls it through the node
module's ``main``) and its error boundary (the nodes' share of :mod:`coexplore.errors`): init,
build the node, then run it until shutdown. A bad parameter or environment fault (``ValueError``,
``OSError``, ...) is logged as one FATAL line and exits 2; any other exception is a bug: one
FATAL line naming the file its traceback was saved to (the ROS log directory), exit 70. With a
``required`` node the launch then ends, and ``coexplore launch`` reports the line and fails.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable, Optional, TypeVar

import rospy

from coexplore import errors

__all__ = ["run_node", "read_int", "read_number", "read_bool", "guarded", "steady_timer"]

NodeT = TypeVar("NodeT")


def run_node(name: str, build: Callable[[], NodeT],
             run: Optional[Callable[[NodeT], Optional[int]]] = None) -> int:
    """Init the ROS node ``name``, ``build()`` it and ``run(node)`` (default: ``rospy.spin()``);
    returns the process exit code (``run``'s result, 0 for ``None``)."""
    rospy.init_node(name)
    try:
        node = build()
        code = rospy.spin() if run is None else run(node)
    except (rospy.ROSInterruptException, KeyboardInterrupt):
        return 0
    except errors.INPUT_ERRORS as exc:
        rospy.logfatal(f"{name}: {errors.describe(exc)}")
        return errors.USAGE_ERROR
    except Exception as exc:  # noqa: BLE001 - the boundary: a bug, with its traceback saved
        rospy.logfatal(errors.internal_error_line(name, exc, _log_dir()))
        return errors.INTERNAL_ERROR
    return int(code or 0)


def _log_dir() -> Optional[Path]:
    """The ROS log directory (where roslaunch puts the node logs), if there is one."""
    try:
        import rospkg
        return Path(rospkg.get_log_dir())
    except Exception:  # noqa: BLE001 - then the default crash directory
        return None


def read_int(name: str, default: int, minimum: Optional[int] = None) -> int:
    """An integer parameter; ``ValueError`` naming it when it is not one (or below minimum)."""
    value = rospy.get_param(name, default)
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or \
            (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise ValueError(f"{name} must be an integer{bound}, got {value!r}")
    return value


def read_number(name: str, default: float, minimum: Optional[float] = None,
                positive: bool = False) -> float:
    """A finite number parameter; ``ValueError`` naming it when invalid."""
    value = rospy.get_param(name, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    return float(value)


def read_bool(name: str, default: bool) -> bool:
    """A boolean parameter (also accepts the strings true/false and 0/1); ``ValueError`` otherwise."""
    value = rospy.get_param(name, default)
    # bool("false") is True: the strings true/false are read as words; roslaunch's if= accepts
    # 0 and 1, so they are fine too.
    if isinstance(value, str) and value.strip().lower() in ("true", "false"):
        return value.strip().lower() == "true"
    if not isinstance(value, bool) and not (isinstance(value, int) and value in (0, 1)):
        raise ValueError(f"{name} must be true or false, got {value!r}")
    return bool(value)


def guarded(callback: Callable[..., Any], what: str) -> Callable[..., None]:
    """``callback`` for a thread that must not end: an exception is logged (10 s throttle, wall
    clock) and the thread goes on. (A rospy.Timer ends for good at its callback's first
    exception: under a hostile /clock, any message stamped with ``rospy.Time.now()`` fails to
    serialise while the time is past 2**32 s.)"""
    from coexplore.ros.senders import warn_wall_throttled

    def run(*args: Any) -> None:
        try:
            callback(*args)
        except Exception as exc:  # noqa: BLE001 - logged, and the timer goes on
            warn_wall_throttled(10.0, f"{what} failed: {type(exc).__name__}: {exc}"[:500])
    return run


def steady_timer(period: rospy.Duration, callback: Callable[..., Any], what: str) -> rospy.Timer:
    """A ``rospy.Timer`` that survives ROS time going backwards (``reset``: rospy's default
    timer ends its thread then) and exceptions of ``callback`` (:func:`guarded`)."""
    return rospy.Timer(period, guarded(callback, what), reset=True)
