"""dhrta.util.yaml_text: what yaml.safe_load reads back is the data written."""
import math

import pytest
import yaml

from dhrta.util import yaml_text

TRICKY = ["yes", "No", "on", "null", "~", "", " lead", "trail ", "1.5", "0x10", "1e3", "-", "- x", "a: b", "#c",
          "(at r1 wp3)", "[x]", "{y}", "multi\nline", "tab\there", "quote\"d", "back\\slash", "ünïcode", "*ref",
          "&anchor", "!tag", "%dir", "@at", "`tick", "'single'", "?q", "|bar", ">gt", "2026-12-22", "12:30"]


@pytest.mark.parametrize("value", TRICKY + [0, -3, 2.5, 1e-9, 1e16, -2.5e-300, float("inf"), float("-inf"), True, False, None])
def test_scalars_read_back_as_written(value):
    assert yaml.safe_load(yaml_text.dump({"k": value, "l": [value]})) == {"k": value, "l": [value]}


def test_nested_data_reads_back():
    data = {"mode": "dhrta", "robots": {"auv1": {"capabilities": ["inspect", "survey"], "start": "wp0",
                                                 "goals": ["(inspected wp3)"], "speed": 1.0},
                                        "auv2": {"capabilities": [], "goals": [], "start": None}},
            "unallocated": [{"goal": "(at p1 c2)", "reason": "no robot: yes"}, {}],
            "nested": [[1, 2], [], [{"a": [3]}]], "empty": {}}
    text = yaml_text.dump(data)
    assert yaml.safe_load(text) == data
    assert list(yaml.safe_load(text)) == list(data)  # the keys keep their order
    assert "  auv1:\n" in text and "- inspect\n" in text  # block style


def test_nan_and_top_level_scalars():
    assert math.isnan(yaml.safe_load(yaml_text.dump({"x": float("nan")}))["x"])
    assert yaml.safe_load(yaml_text.dump([])) == [] and yaml.safe_load(yaml_text.dump({})) == {}
    assert yaml.safe_load(yaml_text.dump("yes")) == "yes"
