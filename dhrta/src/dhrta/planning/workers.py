"""Warm planner workers: processes that have kairos imported and plan in-process
through its Python API, so a planner call costs neither a process start nor an
import (no ROS inside).

A worker is this file run as a script (``python .../workers.py``: the
package's other modules are not imported, only kairos) in its own session (it
leads its own process group). It reads one JSON request per line on stdin::

    {"domain": PATH, "problem": PATH, "search": NAME|null, "timeout": S, "seed": N|null}

and answers one JSON line on stdout::

    {"status": "solved"|"timeout"|"unsolvable"|"error", "plan": [[start, name, [args], dur], ...],
     "message": TEXT, "load_s": S, "solve_s": S}

or, for ``{"op": "validate", "domain": PATH, "problem": PATH, "plan": TEXT}``,
``{"valid": BOOL, "message": TEXT}`` from kairos' own validator.

Domains are parsed once per worker (cached by path and modification time).
The hard deadline stays with the caller: :meth:`WorkerPool.solve` waits for the
answer until its deadline, then kills the worker's whole process group, reaps
it and starts a replacement in the background.  The pool is sized to the cores
and started lazily (:func:`shared_pool`), or early with :meth:`WorkerPool.warm`
so that the workers import kairos while the caller does something else.
"""
from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
import threading
import time
from typing import Dict, List, Optional

__all__ = ["WorkerPool", "shared_pool", "available"]

#: seconds a worker may take beyond the planner's own time limit before it is killed
DEADLINE_GRACE_S = 0.5


def available() -> bool:
    """Whether kairos' Python API can be imported (without importing it here)."""
    import importlib.util
    try:
        return importlib.util.find_spec("kairos") is not None
    except (ImportError, ValueError):
        return False


# the file itself, not ``-m dhrta.planning.workers``: that would import the package
# (its planners, validators, ...) in every worker first; the worker needs kairos only
WORKER_ARGV = (sys.executable, os.path.abspath(__file__))


class _Worker:
    def __init__(self, argv=WORKER_ARGV):
        env = dict(os.environ)
        here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        env["PYTHONPATH"] = os.pathsep.join([here] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
        self.proc = subprocess.Popen(list(argv), stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, start_new_session=True,
                                     close_fds=True, env=env)
        self.buf = b""
        self.ready = False

    def _readline(self, deadline: Optional[float]) -> Optional[bytes]:
        fd = self.proc.stdout.fileno()
        while b"\n" not in self.buf:
            wait = None if deadline is None else deadline - time.monotonic()
            if wait is not None and wait <= 0:
                return None
            r, _, _ = select.select([fd], [], [], wait)
            if not r:
                return None
            chunk = os.read(fd, 65536)
            if not chunk:
                raise EOFError("planner worker exited")
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return line

    def wait_ready(self, deadline: Optional[float]) -> bool:
        if not self.ready:
            line = self._readline(deadline)
            if line is None:
                return False
            self.ready = json.loads(line).get("ready", False)
        return self.ready

    def request(self, req: dict, deadline: float) -> Optional[dict]:
        """The answer, or None when the deadline passed first."""
        if not self.wait_ready(deadline):
            return None
        self.proc.stdin.write((json.dumps(req) + "\n").encode())
        self.proc.stdin.flush()
        line = self._readline(deadline)
        return None if line is None else json.loads(line)

    def kill(self) -> None:
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        for f in (self.proc.stdin, self.proc.stdout):
            try:
                f.close()
            except OSError:
                pass


class WorkerPool:
    """A fixed number of warm kairos workers shared by threads."""

    def __init__(self, size: Optional[int] = None, argv=WORKER_ARGV):
        self.size = max(1, size or os.cpu_count() or 1)
        self.argv = argv  # the worker command (tests give a stand-in)
        self._idle: List[_Worker] = []
        self._all: List[_Worker] = []  # idle or busy: every one is killed on close
        self._started = 0
        self._cv = threading.Condition()
        self._closed = False
        self.stats = {"calls": 0, "killed": 0, "wait_s": 0.0, "start_s": 0.0}

    def warm(self, n: Optional[int] = None) -> "WorkerPool":
        """Start ``n`` workers (default: all) now; they import kairos in the background."""
        with self._cv:
            while self._started < min(self.size, n or self.size):
                self._idle.append(self._spawn())
        return self

    def _spawn(self) -> _Worker:
        t = time.monotonic()
        w = _Worker(self.argv)
        self._all.append(w)
        self._started += 1
        self.stats["start_s"] += time.monotonic() - t
        return w

    def _acquire(self) -> _Worker:
        with self._cv:
            while not self._idle and self._started >= self.size:
                self._cv.wait()
            if self._idle:
                return self._idle.pop()
            return self._spawn()

    def _release(self, w: Optional[_Worker]) -> None:
        with self._cv:
            if w is None:
                self._started -= 1
                if not self._closed:  # the replacement imports kairos while others plan
                    self._idle.append(self._spawn())
            elif self._closed:
                w.kill()
                self._started -= 1
            else:
                self._idle.append(w)
            self._cv.notify()

    def solve(self, domain: str, problem: str, search: Optional[str], timeout_s: float,
              seed: Optional[int] = 0, grace_s: float = DEADLINE_GRACE_S) -> dict:
        """Plan in a warm worker; the answer dict (see the module doc) plus
        ``wait_s`` (for a free, ready worker) and ``time_s`` (end to end).  Past
        ``timeout_s + grace_s`` the worker is killed and the status is timeout."""
        t0 = time.monotonic()
        deadline = t0 + timeout_s + grace_s
        w = self._acquire()
        try:
            ready = w.wait_ready(deadline)
        except (EOFError, OSError, ValueError):
            ready = False
        wait_s = time.monotonic() - t0
        left = timeout_s - wait_s
        if not ready or left <= 0.05:
            self._discard(w)
            return {"status": "timeout", "plan": [], "message": "no planner worker ready in time",
                    "wait_s": wait_s, "time_s": time.monotonic() - t0}
        req = {"domain": os.path.abspath(domain), "problem": os.path.abspath(problem), "search": search,
               "timeout": max(0.05, left * 0.95 - 0.05), "seed": seed}
        try:
            ans = w.request(req, deadline)
        except (EOFError, OSError, ValueError) as exc:
            self._discard(w)
            return {"status": "error", "plan": [], "message": "planner worker died: %s" % exc,
                    "wait_s": wait_s, "time_s": time.monotonic() - t0}
        with self._cv:
            self.stats["calls"] += 1
            self.stats["wait_s"] += wait_s
        if ans is None:
            self._discard(w)
            with self._cv:
                self.stats["killed"] += 1
            return {"status": "timeout", "plan": [], "wait_s": wait_s, "time_s": time.monotonic() - t0,
                    "message": "no plan within %.1f s (worker process group killed)" % timeout_s}
        self._release(w)
        ans["wait_s"] = wait_s
        ans["time_s"] = time.monotonic() - t0
        return ans

    def validate(self, domain: str, problem: str, plan_text: str, timeout_s: float = 10.0) -> Optional[dict]:
        """``{"valid", "message"}`` from kairos' own validator in a warm worker (a
        quick check between two repairs; the final word stays with every validator),
        or None when no answer came in time."""
        t0 = time.monotonic()
        w = self._acquire()
        req = {"op": "validate", "domain": os.path.abspath(domain), "problem": os.path.abspath(problem),
               "plan": plan_text}
        try:
            ans = w.request(req, t0 + timeout_s)
        except (EOFError, OSError, ValueError):
            ans = None
        if ans is None:
            self._discard(w)
            return None
        self._release(w)
        return ans

    def _discard(self, w: _Worker) -> None:
        w.kill()
        with self._cv:
            if w in self._all:
                self._all.remove(w)
        self._release(None)

    def close(self) -> None:
        """Kill every worker, busy ones too (their callers get a dead-worker error)."""
        with self._cv:
            self._closed = True
            idle, self._idle = self._idle, []
            self._started -= len(idle)
            every, self._all = self._all, []
        for w in every:
            w.kill()


_SHARED: Optional[WorkerPool] = None
_SHARED_LOCK = threading.Lock()


def shared_pool() -> WorkerPool:
    """The process-wide pool (created on first use, closed at exit)."""
    global _SHARED
    with _SHARED_LOCK:
        if _SHARED is None:
            import atexit
            _SHARED = WorkerPool()
            atexit.register(_SHARED.close)
        return _SHARED


# ----------------------------------------------------------------------------
# the worker side

_STATUS = {"SOLVED": "solved", "UNSOLVABLE": "unsolvable", "TIMEOUT": "timeout", "CANCELLED": "timeout"}


def _serve() -> None:
    # the protocol gets its own copy of stdout; whatever the planner prints goes to /dev/null
    out = os.fdopen(os.dup(1), "wb")
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    import kairos
    out.write(b'{"ready": true}\n')
    out.flush()
    domains: Dict[tuple, object] = {}
    texts: Dict[str, str] = {}

    def text(path):
        if path not in texts:
            with open(path, encoding="utf-8", errors="replace") as fh:
                texts[path] = fh.read()
        return texts[path]

    for line in sys.stdin.buffer:
        if not line.strip():
            continue
        try:
            req = json.loads(line)
            t0 = time.monotonic()
            if req.get("op") == "validate":
                rep = kairos.validate_plan(text(req["domain"]), text(req["problem"]), kairos.parse_plan(req["plan"]))
                ans = {"valid": bool(rep.valid), "message": "\n".join(str(d) for d in (rep.diagnostics or [])[:5]),
                       "solve_s": time.monotonic() - t0}
                out.write((json.dumps(ans) + "\n").encode())
                out.flush()
                continue
            key = (req["domain"], os.path.getmtime(req["domain"]))
            dom = domains.get(key)
            if dom is None:
                dom = domains[key] = kairos.load_domain(req["domain"])
            prob = kairos.load_problem(req["problem"], dom)
            t1 = time.monotonic()
            kw = {"anytime": False, "timeout": float(req["timeout"]), "threads": 1}
            if req.get("search"):
                kw["search"] = req["search"]
            if req.get("seed") is not None:
                kw["seed"] = int(req["seed"])
            res = kairos.solve(dom, prob, **kw)
            t2 = time.monotonic()
            name = str(res.status).split(".")[-1]
            plan = []
            if name == "SOLVED" and res.plan is not None:
                plan = [[s.time, s.name, list(s.args), s.duration] for s in res.plan.steps]
            notes = "\n".join(str(d) for d in (res.diagnostics or [])[:5])
            reason = str(getattr(res, "stop_reason", "")).split(".")[-1].lower()
            ans = {"status": _STATUS.get(name, "error"), "plan": plan, "load_s": t1 - t0, "solve_s": t2 - t1,
                   "message": "" if name == "SOLVED" else
                   ("%s\nkairos: %s (%s)" % (notes, name.lower().replace("_", " "), reason)).strip()}
        except Exception as exc:  # bad input is an answer, not a dead worker
            ans = {"status": "error", "plan": [], "message": "%s: %s" % (type(exc).__name__, exc)}
        out.write((json.dumps(ans) + "\n").encode())
        out.flush()


if __name__ == "__main__":
    if sys.path and os.path.abspath(sys.path[0]) == os.path.dirname(os.path.abspath(__file__)):
        del sys.path[0]  # run as a script: this folder's modules must not shadow kairos' imports
    _serve()
