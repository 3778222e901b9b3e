"""sim_node's ~driver_only parameter check: a /clock slower than move_base can run on, or
lockstep (which waits for goals a pure driver never serves), is refused with the parameter's
name and what to set."""
import pytest

from coexplore.ros.sim_node import MIN_DRIVER_CLOCK_RATE, check_driver_params
from coexplore.sim import SimParams


def test_driver_accepts_50_hz_and_faster():
    for step in (0.02, 0.01, 0.005):
        check_driver_params(SimParams(time_step=step), lockstep=False)


def test_driver_refuses_the_10_hz_default_clock():
    with pytest.raises(ValueError, match=r"~driver_only: /clock would run at 1 / time_step = "
                                         r"10 Hz.*~time_step <= 0\.02"):
        check_driver_params(SimParams(time_step=0.1), lockstep=False)
    assert MIN_DRIVER_CLOCK_RATE == 50.0


def test_driver_refuses_a_clock_just_below_50_hz():
    with pytest.raises(ValueError, match="time_step"):
        check_driver_params(SimParams(time_step=0.025), lockstep=False)


def test_driver_refuses_lockstep():
    with pytest.raises(ValueError, match="~driver_only and ~lockstep exclude each other"):
        check_driver_params(SimParams(time_step=0.02), lockstep=True)
