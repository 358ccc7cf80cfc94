"""Waypoint positions: from a ``name,x,y,z`` CSV, or recovered from a problem's
``distance`` function by classical multidimensional scaling (Torgerson), so a
bare PDDL problem is enough.  Also the travel matrix the allocation core takes.
"""
from __future__ import annotations

import csv
import math
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.pddl.model import Domain, Problem, function_terms

Position = Tuple[float, float, float]


class PositionError(ValueError):
    """Bad waypoint data; the message names ``FILE:LINE`` where it can."""


def read_waypoints_csv(path: str) -> Dict[str, Position]:
    """``{name: (x, y, z)}`` from a CSV with header ``name,x,y,z`` (``z`` optional)."""
    try:
        fh = open(path, newline="", encoding="utf-8")
    except OSError as exc:
        raise PositionError(f"{path}: cannot read waypoints: {exc.strerror}") from exc
    out: Dict[str, Position] = {}
    with fh:
        rows = csv.reader(fh)
        header = None
        for lineno, row in enumerate(rows, start=1):
            if not row or all(not c.strip() for c in row) or row[0].lstrip().startswith("#"):
                continue
            cells = [c.strip() for c in row]
            if header is None:
                header = [c.lower() for c in cells]
                if header[:3] != ["name", "x", "y"] or (len(header) > 3 and header[3] != "z"):
                    raise PositionError(f"{path}:{lineno}: expected the header 'name,x,y,z', "
                                        f"found {','.join(cells)!r}")
                continue
            if len(cells) != len(header):
                raise PositionError(f"{path}:{lineno}: expected {len(header)} fields "
                                    f"({','.join(header)}), found {len(cells)}")
            name = cells[0].lower()
            if not name:
                raise PositionError(f"{path}:{lineno}: empty waypoint name")
            try:
                xyz = [float(c) for c in cells[1:]]
            except ValueError:
                raise PositionError(f"{path}:{lineno}: coordinates of {name!r} are not numbers: "
                                    f"{','.join(cells[1:])!r}") from None
            if not all(math.isfinite(v) for v in xyz):
                raise PositionError(f"{path}:{lineno}: coordinates of {name!r} are not finite")
            if name in out:
                raise PositionError(f"{path}:{lineno}: waypoint {name!r} listed twice")
            while len(xyz) < 3:
                xyz.append(0.0)
            out[name] = (xyz[0], xyz[1], xyz[2])
        if header is None:
            raise PositionError(f"{path}:1: empty file, expected the header 'name,x,y,z'")
    return out


def distance_function(domain: Domain, location_type: Optional[str],
                      mover: Optional[str] = None) -> Optional[str]:
    """The function over two locations holding their distance: ``distance`` when it
    exists, else the binary function over the location type that the ``mover``
    action's duration reads (DriverLog's trucks drive ``time-to-drive``, its
    drivers walk ``time-to-walk``), else the first binary function over the
    location type."""
    if "distance" in domain.functions and domain.functions["distance"].arity == 2:
        return "distance"

    def over_locations(f) -> bool:
        return f.arity == 2 and bool(location_type) and all(
            domain.is_subtype(location_type, t) or t == location_type for _, t in f.params)

    a = domain.action(mover) if mover else None
    if a is not None:
        for term in function_terms(a.duration, domain.functions):
            if over_locations(domain.functions[term[0]]):
                return term[0]
    for f in domain.functions.values():
        if over_locations(f):
            return f.name
    return None


def distance_matrix(problem: Problem, names: Sequence[str], function: str = "distance",
                    complete: bool = True) -> List[List[Optional[float]]]:
    """Pairwise distances between ``names`` from the ``(= (function a b) v)`` of :init.
    A missing pair takes the reverse one; with ``complete`` the rest are shortest
    paths over the known pairs; still unknown pairs are None (unreachable)."""
    idx = {n: i for i, n in enumerate(names)}
    n = len(names)
    inf = math.inf
    d = [[0.0 if i == j else inf for j in range(n)] for i in range(n)]
    for key, v in problem.fluents().items():
        if len(key) == 3 and key[0] == function and key[1] in idx and key[2] in idx:
            d[idx[key[1]]][idx[key[2]]] = v
    for i in range(n):
        for j in range(n):
            if d[i][j] == inf and d[j][i] != inf:
                d[i][j] = d[j][i]
    if complete:
        return shortest_paths(d)
    return [[None if v == inf else v for v in row] for row in d]


#: up to this many points the shortest paths are computed in plain Python: importing
#: numpy costs more CPU (0.1-0.2 s) than Floyd-Warshall over them
SMALL_GRAPH = 48


def shortest_paths(d: Sequence[Sequence[float]]) -> List[List[Optional[float]]]:
    """All-pairs shortest paths (Floyd-Warshall) of the edge costs ``d`` (``math.inf``:
    no edge); None where no path exists.  The one implementation: numpy for large
    graphs, plain Python for small ones."""
    n = len(d)
    inf = math.inf
    if n > SMALL_GRAPH:
        import numpy as np
        D = np.array(d, dtype=float).reshape(n, n)
        for k in range(n):  # one row/column at a time
            D = np.minimum(D, D[:, k:k + 1] + D[k:k + 1, :])
        return [[None if not math.isfinite(v) else v for v in row] for row in D.tolist()]
    out = [list(row) for row in d]
    for k in range(n):
        dk = out[k]
        for i in range(n):
            dik = out[i][k]
            if dik == inf:
                continue
            di = out[i]
            for j in range(n):
                if dik + dk[j] < di[j]:
                    di[j] = dik + dk[j]
    return [[None if v == inf else v for v in row] for row in out]



def symmetric_eigen(a: Sequence[Sequence[float]]) -> Tuple[List[float], List[List[float]]]:
    """Eigenvalues (ascending) and eigenvectors (columns of the returned matrix) of the
    symmetric matrix ``a``: Householder tridiagonalisation, then the implicit QL
    method (EISPACK's tred2 and tql2, as in JAMA).  Plain Python, O(n^3): for
    matrices up to :data:`SMALL_GRAPH` rows, where importing numpy costs more CPU
    than the decomposition (10 ms at 30 rows, 36 ms at 48)."""
    n = len(a)
    V = [list(map(float, row)) for row in a]
    d = [0.0] * n
    e = [0.0] * n
    if n == 0:
        return d, V
    # tred2
    d[:] = V[n - 1]
    for i in range(n - 1, 0, -1):
        scale = sum(abs(x) for x in d[:i])
        h = 0.0
        if scale == 0.0:
            e[i] = d[i - 1]
            for j in range(i):
                d[j] = V[i - 1][j]
                V[i][j] = 0.0
                V[j][i] = 0.0
        else:
            for k in range(i):
                d[k] /= scale
                h += d[k] * d[k]
            f = d[i - 1]
            g = math.sqrt(h)
            if f > 0:
                g = -g
            e[i] = scale * g
            h -= f * g
            d[i - 1] = f - g
            for j in range(i):
                e[j] = 0.0
            for j in range(i):
                f = d[j]
                V[j][i] = f
                g = e[j] + V[j][j] * f
                for k in range(j + 1, i):
                    vkj = V[k][j]
                    g += vkj * d[k]
                    e[k] += vkj * f
                e[j] = g
            f = 0.0
            for j in range(i):
                e[j] /= h
                f += e[j] * d[j]
            hh = f / (h + h)
            for j in range(i):
                e[j] -= hh * d[j]
            for j in range(i):
                f = d[j]
                g = e[j]
                for k in range(j, i):
                    V[k][j] -= f * e[k] + g * d[k]
                d[j] = V[i - 1][j]
                V[i][j] = 0.0
        d[i] = h
    for i in range(n - 1):
        V[n - 1][i] = V[i][i]
        V[i][i] = 1.0
        h = d[i + 1]
        if h != 0.0:
            for k in range(i + 1):
                d[k] = V[k][i + 1] / h
            for j in range(i + 1):
                g = 0.0
                for k in range(i + 1):
                    g += V[k][i + 1] * V[k][j]
                for k in range(i + 1):
                    V[k][j] -= g * d[k]
        for k in range(i + 1):
            V[k][i + 1] = 0.0
    for j in range(n):
        d[j] = V[n - 1][j]
        V[n - 1][j] = 0.0
    V[n - 1][n - 1] = 1.0
    e[0] = 0.0
    # tql2
    for i in range(1, n):
        e[i - 1] = e[i]
    e[n - 1] = 0.0
    f = 0.0
    tst1 = 0.0
    eps = 2.0 ** -52
    for l in range(n):
        tst1 = max(tst1, abs(d[l]) + abs(e[l]))
        m = l
        while m < n - 1 and abs(e[m]) > eps * tst1:
            m += 1
        if m > l:
            while True:
                g = d[l]
                p = (d[l + 1] - g) / (2.0 * e[l])
                r = math.hypot(p, 1.0)
                if p < 0:
                    r = -r
                d[l] = e[l] / (p + r)
                d[l + 1] = e[l] * (p + r)
                dl1 = d[l + 1]
                h = g - d[l]
                for i in range(l + 2, n):
                    d[i] -= h
                f += h
                p = d[m]
                c = c2 = c3 = 1.0
                el1 = e[l + 1]
                s = s2 = 0.0
                for i in range(m - 1, l - 1, -1):
                    c3 = c2
                    c2 = c
                    s2 = s
                    g = c * e[i]
                    h = c * p
                    r = math.hypot(p, e[i])
                    e[i + 1] = s * r
                    s = e[i] / r
                    c = p / r
                    p = c * d[i] - s * g
                    d[i + 1] = h + s * (c * g + s * d[i])
                    for row in V:
                        h = row[i + 1]
                        row[i + 1] = s * row[i] + c * h
                        row[i] = c * row[i] - s * h
                p = -s * s2 * c3 * el1 * e[l] / dl1
                e[l] = s * p
                d[l] = c * p
                if abs(e[l]) <= eps * tst1:
                    break
        d[l] += f
        e[l] = 0.0
    order = sorted(range(n), key=lambda i: d[i])
    return [d[i] for i in order], [[row[i] for i in order] for row in V]


def classical_mds(dist: Sequence[Sequence[float]], dims: int = 3) -> List[List[float]]:
    """Points (``n`` rows of ``dims`` coordinates) whose Euclidean distances
    approximate ``dist`` (classical MDS: double centring of the squared distances,
    the eigenvectors of the largest eigenvalues).  Each axis is turned so that its
    largest coordinate (the first of equal ones) is positive: the same points
    whichever eigensolver found them."""
    n = len(dist)
    if n == 0:
        return []
    sq = [[(0.5 * (dist[i][j] + dist[j][i])) ** 2 for j in range(n)] for i in range(n)]
    rows = [sum(r) / n for r in sq]
    total = sum(rows) / n
    B = [[-0.5 * (sq[i][j] - rows[i] - rows[j] + total) for j in range(n)] for i in range(n)]
    if n > SMALL_GRAPH:
        import numpy as np
        vals, vecs = np.linalg.eigh(np.array(B))
        vals, vecs = vals.tolist(), vecs.tolist()
    else:
        vals, vecs = symmetric_eigen(B)
    out = [[0.0] * dims for _ in range(n)]
    for axis, k in enumerate(sorted(range(n), key=lambda k: -vals[k])[:dims]):
        scale = math.sqrt(max(vals[k], 0.0))
        col = [vecs[i][k] for i in range(n)]
        big = max(range(n), key=lambda i: (abs(col[i]), -i))
        sign = -1.0 if col[big] < 0 else 1.0
        for i in range(n):
            out[i][axis] = sign * scale * col[i]
    return out


def positions_from_distances(problem: Problem, names: Sequence[str],
                             function: str = "distance") -> Dict[str, Position]:
    """Positions of ``names`` recovered from the problem's distance function by MDS
    (up to a rigid motion).  Unreachable pairs count as the largest known
    distance times two.  Raises PositionError when no distance is given."""
    m = distance_matrix(problem, names, function, complete=True)
    known = [v for row in m for v in row if v is not None and v > 0]
    if len(names) > 1 and not known:
        raise PositionError(f"problem {problem.name!r} gives no ({function} a b) values: "
                            "give waypoint positions with --waypoints W.csv")
    far = 2.0 * max(known) if known else 1.0
    full = [[far if v is None else v for v in row] for row in m]
    X = classical_mds(full, 3)
    return {n: (X[i][0], X[i][1], X[i][2]) for i, n in enumerate(names)}
