"""Waypoint positions: CSV reading with file:line errors, MDS from distances."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from dhrta.pddl import read_domain, read_problem
from dhrta.alloc import positions
from dhrta.alloc.positions import (PositionError, classical_mds, distance_matrix,
                             positions_from_distances, read_waypoints_csv, symmetric_eigen)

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


@pytest.mark.parametrize("n", [1, 2, 9, 30])
def test_symmetric_eigen_agrees_with_numpy(n):
    a = np.random.default_rng(n).normal(size=(n, n))
    a = a + a.T
    a[0, :] = a[:, 0] = 0.0  # a zero row: the reduction's zero-scale branch
    vals, vecs = symmetric_eigen(a.tolist())
    assert vals == pytest.approx(np.linalg.eigvalsh(a).tolist(), abs=1e-9)
    v = np.array(vecs)
    assert np.abs(v.T @ v - np.eye(n)).max() < 1e-12           # orthonormal columns
    assert np.abs(v @ np.diag(vals) @ v.T - a).max() < 1e-9    # that decompose a


def test_mds_is_the_same_in_plain_python_and_over_numpy(monkeypatch):
    """Small matrices are decomposed in plain Python, large ones by numpy: the
    points are the same (each axis turned the same way)."""
    d = np.random.default_rng(7).uniform(1.0, 100.0, size=(12, 12))
    d = (d + d.T).tolist()  # not Euclidean: negative eigenvalues too
    for i in range(12):
        d[i][i] = 0.0
    plain = classical_mds(d, 3)
    monkeypatch.setattr(positions, "SMALL_GRAPH", 0)
    over_numpy = classical_mds(d, 3)
    assert np.abs(np.array(plain) - np.array(over_numpy)).max() < 1e-9
    assert all(max(col, key=abs) > 0 for col in zip(*plain))


def test_positions_of_a_small_problem_need_no_numpy():
    code = ("import sys; sys.modules['numpy'] = None\n"
            "from dhrta.pddl import read_domain, read_problem\n"
            "from dhrta.alloc.positions import positions_from_distances\n"
            "d = read_domain(%r); p = read_problem(%r, d)\n"
            "pos = positions_from_distances(p, p.objects_of_type(d, 'waypoint'))\n"
            "assert len(pos) == %d, pos\n")
    d = read_domain(os.path.join(ROOT, "pddl", "dhrta_auv.pddl"))
    p = read_problem(os.path.join(ROOT, "pddl", "examples", "small.pddl"), d)
    n = len(p.objects_of_type(d, "waypoint"))
    assert 2 < n <= positions.SMALL_GRAPH
    src = os.path.join(ROOT, "dhrta", "src")
    res = subprocess.run([sys.executable, "-c", code % (os.path.join(ROOT, "pddl", "dhrta_auv.pddl"),
                                                        os.path.join(ROOT, "pddl", "examples", "small.pddl"), n)],
                         env=dict(os.environ, PYTHONPATH=src), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, timeout=60)
    assert res.returncode == 0, res.stdout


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


def test_distance_function_is_the_one_the_mover_drives_by():
    """DriverLog has two functions over two locations; its trucks' mover reads
    time-to-drive, so that is the distance (not the first one declared)."""
    d = read_domain(os.path.join(os.path.dirname(__file__), "data", "ipc2002", "driverlog", "domain.pddl"))
    assert positions.distance_function(d, "location") == "time-to-walk"
    assert positions.distance_function(d, "location", "drive-truck") == "time-to-drive"
    assert positions.distance_function(d, "location", "walk") == "time-to-walk"
