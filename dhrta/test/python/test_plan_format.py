"""Plan parsing, formatting and merging (dhrta.planning.plan)."""
import pytest

from dhrta.planning.plan import (PlanParseError, TimedAction, format_plan, merge_plans, parse_last_plan,
                                 parse_plan, plan_makespan)

IPC = """; cost = 60
; makespan = 60.000
0.000: (navigate r1 w0 w1) [10.000]
10.000: (take-image r1 w1) [10.000]
"""

# LPG-td's plan file: header comments, upper case, a stray ')' after the duration.
LPG_FILE = """
; Version LPG-td-1.4
; Seed 25941525
; MetricValue 6.00

0.0002:   (NAVIGATE R1 W0 W3) [30.0000])
30.0005:   (TAKE-IMAGE R1 W3) [10.0000])
"""

# LPG-td's stdout: banners that are not plan steps, and [D:..; C:..] durations.
LPG_STDOUT = """
Parsing domain file:  domain 'TINY-AUV' defined ... done.
Preprocessing total time: 0.00 seconds
 first_solution_cpu_time: 0.01
Plan computed:
   Time: (ACTION) [action Duration; action Cost]
 0.0000: (navigate r1 w0 w3) [D:30.00; C:1.00]
 30.0000: (take-image r1 w3) [D:10.00; C:1.00]

Solution number: 1
Total time:      0.01
"""

# OPTIC/POPF stdout with two plans, the better one last.
OPTIC_STDOUT = """Number of literals: 12
; Plan found with metric 40.000
; States evaluated so far: 10
0.000: (Navigate R1 W0 W3)  [30.000]
30.001: (Take-Image R1 W3)  [10.000]
b (20.000 | 10.000)
; Plan found with metric 20.000
; States evaluated so far: 22
0.000: (navigate r1 w0 w1)  [10.000]

10.001: (take-image r1 w1)  [10.000]
; Time 0.02
"""


def test_parse_ipc():
    plan = parse_plan(IPC)
    assert plan == [TimedAction(0.0, "navigate", ("r1", "w0", "w1"), 10.0),
                    TimedAction(10.0, "take-image", ("r1", "w1"), 10.0)]
    assert plan[1].end == 20.0
    assert plan_makespan(plan) == 20.0
    assert plan_makespan([]) == 0.0


def test_parse_lpg_file_and_stdout():
    f = parse_plan(LPG_FILE, "lpg.SOL")
    assert [(a.start, a.name, a.args, a.duration) for a in f] == [
        (0.0002, "navigate", ("r1", "w0", "w3"), 30.0), (30.0005, "take-image", ("r1", "w3"), 10.0)]
    s = parse_plan(LPG_STDOUT)
    assert [(a.start, a.name, a.duration) for a in s] == [(0.0, "navigate", 30.0), (30.0, "take-image", 10.0)]


def test_parse_tolerant_spacing_and_case():
    plan = parse_plan("0.000: (A X)  [10.000]\n  5:(b  y z)[2] ; trailing comment\n3.5e1: (c) [1e0]\n")
    assert plan == [TimedAction(0.0, "a", ("x",), 10.0), TimedAction(5.0, "b", ("y", "z"), 2.0),
                    TimedAction(35.0, "c", (), 1.0)]


def test_instantaneous_step_has_zero_duration():
    assert parse_plan("0: (go a b)\n") == [TimedAction(0.0, "go", ("a", "b"), 0.0)]


def test_last_plan_of_anytime_output():
    plan = parse_last_plan(OPTIC_STDOUT, "optic")
    assert [(a.start, a.name, a.args) for a in plan] == [(0.0, "navigate", ("r1", "w0", "w1")),
                                                       (10.001, "take-image", ("r1", "w1"))]
    # parse_plan reads every step (both plans).
    assert len(parse_plan(OPTIC_STDOUT)) == 4
    assert parse_last_plan("no plan here\n") == []


@pytest.mark.parametrize("text,line,words", [
    ("; ok\n0.0: (a x) [1]\n1.0: navigate r1\n", 3, "expected '(action"),
    ("0.0: (a x) [1]\n\n2.0: (a x) [abc]\n", 3, "duration"),
    ("0.0: (a x) [-1]\n", 1, "negative"),
    ("-1.0: (a x) [1]\n", 1, "negative"),
    ("0.0: (a (x)) [1]\n", 1, "expected '(action"),
    ("0.0: () [1]\n", 1, "expected '(action"),
])
def test_parse_errors_name_source_and_line(text, line, words):
    with pytest.raises(PlanParseError) as err:
        parse_plan(text, "robot1/plan.txt")
    assert str(err.value).startswith("robot1/plan.txt:%d: " % line)
    assert words in str(err.value)
    assert err.value.line == line
    assert isinstance(err.value, ValueError)


def test_format_round_trip():
    plan = parse_plan(LPG_FILE) + parse_plan(IPC)
    text = format_plan(plan)
    assert parse_plan(text) == plan
    assert text.splitlines()[0] == "0.000200: (navigate r1 w0 w3) [30.000000]"
    assert format_plan(plan[:1], decimals=3) == "0.000: (navigate r1 w0 w3) [30.000]\n"
    assert format_plan([]) == ""


def test_format_keeps_a_step_after_the_end_it_follows():
    """A step that starts where the one before ends (full precision, as an
    in-process planner gives them) does not start before that end in the text."""
    fly = TimedAction(18.0429106, "fly", ("plane1", "city4", "city12"), 4.5416666)
    debark = TimedAction(fly.end, "debark", ("person23", "plane1", "city12"), 0.6)
    text = format_plan([fly, debark])
    printed = parse_plan(text)
    assert printed[1].start >= printed[0].end, text
    assert printed[0].start == pytest.approx(fly.start, abs=1e-6)
    assert printed[0].duration == pytest.approx(fly.duration, abs=1e-6)


def test_merge_by_start_then_robot_stable():
    a = [TimedAction(0.0, "navigate", ("auv2", "s", "p1"), 5.0), TimedAction(5.0, "img", ("auv2", "p1"), 1.0),
         TimedAction(5.0, "smp", ("auv2", "p1"), 1.0)]
    b = [TimedAction(0.0, "navigate", ("auv1", "s", "p2"), 7.0), TimedAction(7.0, "img", ("auv1", "p2"), 1.0)]
    merged = merge_plans({"auv2": a, "auv1": b})
    assert merged == [b[0], a[0], a[1], a[2], b[1]]
    assert plan_makespan(merged) == 8.0
    assert merge_plans({}) == []
    assert parse_plan(format_plan(merged)) == merged
