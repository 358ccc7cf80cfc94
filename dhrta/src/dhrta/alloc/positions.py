"""Waypoint positions: from a ``name,x,y,z`` CSV, or recovered from a problem's
``distance`` function by classical multidimensional scaling (Torgerson), so a
bare PDDL problem is enough.  Also the travel matrix the allocation core takes.
"""
from __future__ import annotations

import csv
import math
from typing import Dict, List, Optional, Sequence, Tuple

from dhrta.pddl.model import Domain, Problem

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


def distance_function(domain: Domain, location_type: Optional[str]) -> Optional[str]:
    """The function over two locations holding their distance: ``distance`` when it
    exists, else the first binary function over the location type."""
    if "distance" in domain.functions and domain.functions["distance"].arity == 2:
        return "distance"
    for f in domain.functions.values():
        if f.arity == 2 and location_type and all(domain.is_subtype(location_type, t) or t == location_type
                                                  for _, t in f.params):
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


def classical_mds(dist: Sequence[Sequence[float]], dims: int = 3):
    """Points (n x dims numpy array) whose Euclidean distances approximate ``dist``
    (classical MDS: double centring of the squared distances, top eigenvectors)."""
    import numpy as np

    D = np.asarray(dist, dtype=float)
    n = D.shape[0]
    if n == 0:
        return np.zeros((0, dims))
    D = 0.5 * (D + D.T)
    J = np.eye(n) - np.ones((n, n)) / n
    B = -0.5 * J @ (D ** 2) @ J
    vals, vecs = np.linalg.eigh(B)
    order = np.argsort(vals)[::-1][:dims]
    vals = np.clip(vals[order], 0.0, None)
    X = vecs[:, order] * np.sqrt(vals)
    if X.shape[1] < dims:
        X = np.hstack([X, np.zeros((n, dims - X.shape[1]))])
    return X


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
    return {n: (float(X[i, 0]), float(X[i, 1]), float(X[i, 2])) for i, n in enumerate(names)}
