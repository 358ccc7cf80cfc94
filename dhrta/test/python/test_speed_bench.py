"""speed_bench: problem discovery and bad input (the runs themselves are a benchmark, not a test)."""
import os

import pytest

from dhrta.experiments import speed_bench

HERE = os.path.dirname(os.path.abspath(__file__))


def test_finds_the_domain_next_to_the_problem_or_above_instances(tmp_path):
    (tmp_path / "domain.pddl").write_text("(define (domain d))\n")
    (tmp_path / "p01.pddl").write_text("x")
    (tmp_path / "p01_waypoints.csv").write_text("x")
    inst = tmp_path / "instances"
    inst.mkdir()
    (inst / "instance-1.pddl").write_text("x")
    got = speed_bench.find([str(tmp_path / "p01.pddl"), str(inst / "instance-1.pddl")])
    assert [g["domain"] for g in got] == [str(tmp_path / "domain.pddl")] * 2
    assert got[0]["waypoints"] == str(tmp_path / "p01_waypoints.csv") and got[1]["waypoints"] is None
    assert got[1]["name"] == tmp_path.name + "/instance-1"
    with pytest.raises(ValueError, match="domain.pddl"):
        speed_bench.find([str(tmp_path / "nothing.pddl")])


def test_bad_baseline_is_bad_input(tmp_path, capsys):
    assert speed_bench.main(["--baseline", str(tmp_path), "--problems", "x.pddl"]) == 2
    assert "plan_tool.py" in capsys.readouterr().err


def test_summary_takes_medians_and_ratios():
    runs = [{"wall_s": w, "cpu_s": w / 2, "valid": True, "makespan": 10.0, "time_s": {"total": w}}
            for w in (1.0, 3.0, 2.0)]
    s = speed_bench.summarise(runs)
    assert s["wall_s"] == 2.0 and s["cpu_s"] == 1.0 and s["valid"] == 3 and s["makespan"] == [10.0]
    assert s["time_s"]["total"] == 2.0 and s["time_s"]["planning"] is None
    assert speed_bench._ratio(1.0, 2.0) == 0.5 and speed_bench._ratio(None, 2.0) is None
