"""Waypoint positions: CSV reading with file:line errors, MDS from distances."""
import math
import os

import pytest

from dhrta.pddl import read_domain, read_problem
from dhrta.alloc.positions import (PositionError, classical_mds, distance_matrix,
                             positions_from_distances, read_waypoints_csv)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))


def test_csv_reads_and_lowercases(tmp_path):
    f = tmp_path / "w.csv"
    f.write_text("name,x,y,z\nWP1,1,2,-3\n\nwp2, 4.5 ,0,0\n")
    assert read_waypoints_csv(str(f)) == {"wp1": (1.0, 2.0, -3.0), "wp2": (4.5, 0.0, 0.0)}


@pytest.mark.parametrize("text,line,what", [
    ("name,x,y,z\nwp1,1,2\n", 2, "expected 4 fields"),
    ("name,x,y,z\nwp1,1,2,3\nwp2,a,2,3\n", 3, "not numbers"),
    ("name,x,y,z\nwp1,1,2,3\nwp1,1,2,3\n", 3, "listed twice"),
    ("id,lat,lon\nwp1,1,2\n", 1, "header"),
    ("name,x,y,z\nwp1,nan,2,3\n", 2, "not finite"),
])
def test_csv_bad_rows_name_file_and_line(tmp_path, text, line, what):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(PositionError) as exc:
        read_waypoints_csv(str(f))
    assert str(exc.value).startswith(f"{f}:{line}:") and what in str(exc.value)


def _pairwise(points):
    return [[math.dist(a, b) for b in points] for a in points]


def test_mds_recovers_distances_of_a_known_layout():
    layout = [(0, 0, 0), (100, 0, -10), (30, 80, -50), (-60, 40, -20), (10, -70, -90), (55, 55, 0)]
    D = _pairwise(layout)
    X = classical_mds(D, 3)
    rec = _pairwise([tuple(row) for row in X])
    for i in range(len(layout)):
        for j in range(len(layout)):
            assert rec[i][j] == pytest.approx(D[i][j], abs=1e-6)


def test_positions_from_a_bare_problem_match_its_distances():
    d = read_domain(os.path.join(ROOT, "pddl", "dhrta_auv.pddl"))
    p = read_problem(os.path.join(ROOT, "pddl", "examples", "small.pddl"), d)
    names = p.objects_of_type(d, "waypoint")
    pos = positions_from_distances(p, names)
    m = distance_matrix(p, names)
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            # the example's distances come from 3-D positions (rounded): MDS is near exact
            assert math.dist(pos[a], pos[b]) == pytest.approx(m[i][j], abs=1.0)


def test_distance_matrix_completes_by_shortest_paths():
    d = read_domain(os.path.join(ROOT, "pddl", "dhrta_auv.pddl"))
    from dhrta.pddl import parse_problem
    p = parse_problem("""(define (problem line) (:domain dhrta_auv)
      (:objects a b c z - waypoint)
      (:init (= (distance a b) 3) (= (distance b c) 4))
      (:goal (and)))""", "line", d)
    m = distance_matrix(p, ["a", "b", "c", "z"])
    assert m[0][2] == 7 and m[2][0] == 7 and m[0][3] is None
    assert distance_matrix(p, ["a", "b", "c"], complete=False)[0][2] is None


def test_shortest_paths_is_the_same_in_python_and_numpy(monkeypatch):
    import math
    import random
    from dhrta.alloc import positions
    rng = random.Random(3)
    n = 12
    d = [[0.0 if i == j else (rng.uniform(1, 10) if rng.random() < 0.3 else math.inf) for j in range(n)]
         for i in range(n)]
    small = positions.shortest_paths(d)
    monkeypatch.setattr(positions, "SMALL_GRAPH", 0)
    big = positions.shortest_paths(d)
    assert any(v is None for row in small for v in row) and any(v is not None for row in small for v in row)
    for a, b in zip(small, big):
        assert [None if x is None else round(x, 9) for x in a] == [None if y is None else round(y, 9) for y in b]
    # a path never costs more than its direct edge
    assert all(small[i][j] <= d[i][j] for i in range(n) for j in range(n) if d[i][j] != math.inf)
