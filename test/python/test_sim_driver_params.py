"""sim_node's ~driver_only parameter check: a /clock slower than move_base can run on, or
lockstep (which waits for goals a pure driver never serves), is refused with the parameter's
name and what to set. And its ~lockstep check: what a lockstep run cannot reproduce of the
engine (limited communication; decentralised without the relay or with robot failures) is
refused saying why."""
import pytest

from coexplore.ros.sim_node import (MIN_DRIVER_CLOCK_RATE, check_driver_params,
                                  check_lockstep_params)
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


@pytest.mark.parametrize("params, problem", [
    (dict(comm_range=10.0), "needs comm_range inf \\(got 10 m\\)"),
    (dict(comm_range=10.0, coordination="decentralised"), "needs comm_range inf"),
    (dict(coordination="decentralised", comm_relay=False), "needs comm_relay true"),
    (dict(coordination="decentralised", robot_failures="1@40"), "needs robot_failures none"),
])
def test_lockstep_refuses_what_it_cannot_reproduce_naming_why(params, problem):
    with pytest.raises(ValueError, match="~lockstep .*" + problem):
        check_lockstep_params(SimParams(**params))


@pytest.mark.parametrize("params", [
    dict(), dict(coordination="decentralised"),
    dict(coordination="decentralised", comm_base_failure=30.0),   # the base only relays
    dict(robot_failures="1@40"),                                    # centralised kills
])
def test_lockstep_takes_every_coordination_at_infinite_range(params):
    check_lockstep_params(SimParams(**params))
