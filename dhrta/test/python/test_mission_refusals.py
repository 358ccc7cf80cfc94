"""What cannot work is refused when the mission is loaded, by name (and so with exit 2
by run_mission and the coordinator), not found out by a planner or auv_sim later."""
import os

import pytest

from dhrta.mission.model import MissionError, parse_mission

SMALL = os.path.join(os.path.dirname(__file__), "..", "..", "..", "pddl", "missions", "small.yaml")


def _small(old=None, new=None):
    text = open(SMALL, encoding="utf-8").read()
    if old is not None:
        assert old in text
        text = text.replace(old, new, 1)
    return text


def _refused(text):
    with pytest.raises(MissionError) as exc:
        parse_mission(text, "m.yaml")
    return str(exc.value)


def test_yaml_floats_with_an_exponent_are_numbers():
    m = parse_mission(_small("{name: pipe1, x: 60, y: 70", "{name: pipe1, x: 6.0e1, y: 7e1"), "m.yaml")
    assert m.waypoints["pipe1"].position == (60.0, 70.0, -25.0)
    assert parse_mission(_small("capacity: 1000, initial: 1000", "capacity: 1.0e3, initial: 1e3"),
                         "m.yaml").vehicle("auv1").energy.capacity == 1000.0


def test_an_absurd_waypoint_is_named_before_planning():
    msg = _refused(_small("{name: pipe1, x: 60, y: 70", "{name: pipe1, x: 1.0e12, y: 70"))
    assert msg.startswith("m.yaml:")
    assert "goals[0].waypoint: waypoint pipe1 at (1e+12, 70, -25) is out of reach" in msg


def test_zero_initial_energy_is_refused():
    msg = _refused(_small("capacity: 800, initial: 800", "capacity: 800, initial: 0"))
    assert "vehicles[1].energy.initial: must be > 0: vehicle auv2 could not move" in msg


def test_too_little_energy_to_reach_anything_is_refused():
    msg = _refused(_small("capacity: 800, initial: 800", "capacity: 800, initial: 0.5"))
    assert "vehicle auv2: energy.initial 0.5 is too little to reach any of its goals or a dock" in msg


def test_the_simulators_pitch_limit_is_checked_at_load():
    msg = _refused(_small("    turning_radius: 6.0\n", "    turning_radius: 6.0\n    max_pitch: 2.0\n"))
    assert "vehicles[1].max_pitch: must be < pi/2" in msg
    parse_mission(_small("    turning_radius: 6.0\n", "    turning_radius: 6.0\n    max_pitch: 1.5\n"), "m.yaml")
