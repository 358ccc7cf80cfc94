"""Child processes in their own process group (no ROS inside): the one place
that signals, kills and reaps them.

:func:`run_child` runs an external program (a planner, a validator) with a hard
deadline: started from an argv list (never a shell) in a new session, so it
leads its own process group; when the deadline passes the whole group gets
SIGTERM, then SIGKILL after a grace period, and is reaped. Output goes to
files (no pipe can fill up and stall the child). Should our process be killed
before it can do that (SIGKILL), the child gets SIGKILL too (Linux
PR_SET_PDEATHSIG): no planner outlives the process that started it.

:func:`stop_groups` stops long-running children started with
``start_new_session=True`` (a roscore, a roslaunch, a mission run): a sequence
of signals to their whole groups, each followed by a bounded wait, and SIGKILL
for whatever a leader left behind in its group; :func:`run_logged` runs one such
child to its end, or stops it that way at a wall-clock limit.
"""
from __future__ import annotations

import math
import os
import select
import signal
import subprocess
import time
from dataclasses import dataclass
from typing import Callable, List, Mapping, Optional, Sequence, Tuple

__all__ = ["ChildResult", "run_child", "run_logged", "tail", "stop_groups", "wait_exit", "STOP_STEPS"]

#: seconds between SIGTERM and SIGKILL of a timed-out process group
KILL_GRACE_S = 1.0


def _find_prctl():
    try:
        import ctypes
        return ctypes.CDLL(None, use_errno=True).prctl      # looked up once, before any fork
    except (OSError, AttributeError):
        return None


_PRCTL = _find_prctl()


def _die_with_parent(parent: int):
    """A ``preexec_fn`` (Linux) that makes the child get SIGKILL when the thread that
    started it ends -- in :func:`run_child` that thread waits for the child, so this
    happens only when our process (``parent``) is killed (SIGKILL, or a signal whose
    default action ends it) before it could kill the child's group itself."""
    if _PRCTL is None:
        return None

    def preexec():
        _PRCTL(1, int(signal.SIGKILL), 0, 0, 0)     # PR_SET_PDEATHSIG
        if os.getppid() != parent:      # the parent died before the call: nobody would kill us
            os._exit(1)
    return preexec


@dataclass
class ChildResult:
    """What a child run left behind."""

    returncode: Optional[int]  # None when it could not start
    timed_out: bool
    stdout: str
    stderr: str
    time_s: float
    error: str = ""  # why it could not start (missing binary, ...)
    pid: int = 0


def tail(text: str, lines: int = 20) -> str:
    """The last ``lines`` lines of ``text``."""
    return "\n".join(text.rstrip("\n").splitlines()[-lines:])


def _kill_group(pgid: int, sig: int) -> bool:
    try:
        os.killpg(pgid, sig)
        return True
    except (ProcessLookupError, PermissionError):
        return False


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


#: the usual way to stop a child that handles SIGINT (roslaunch, roscore): (signal, wall s to wait)
STOP_STEPS: Tuple[Tuple[int, float], ...] = ((signal.SIGINT, 15.0), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0))


def wait_exit(proc: subprocess.Popen, timeout_s: Optional[float] = None) -> int:
    """``proc.wait(timeout_s)`` that returns as soon as the child has exited.
    ``Popen.wait`` with a timeout sleeps in steps that grow to 50 ms, so it saw a
    child's end up to 50 ms late (a validator or a planner that took 30 ms); here
    the wait is a poll of the child's pidfd (Linux), ``Popen.wait`` elsewhere.
    Raises ``subprocess.TimeoutExpired`` as ``Popen.wait`` does."""
    if proc.returncode is not None or timeout_s is None or timeout_s == math.inf:
        return proc.wait()
    fd = None
    if hasattr(os, "pidfd_open"):
        try:
            fd = os.pidfd_open(proc.pid)
        except OSError:  # no pidfd here, or the child was reaped already
            fd = None
    if fd is None:
        return proc.wait(timeout=max(0.0, timeout_s))
    try:
        poller = select.poll()
        poller.register(fd, select.POLLIN)
        if not poller.poll(min(2 ** 31 - 1, max(0, int(math.ceil(timeout_s * 1000.0))))):
            raise subprocess.TimeoutExpired(proc.args, timeout_s)
    finally:
        os.close(fd)
    return proc.wait()


def stop_groups(procs: Sequence[subprocess.Popen], steps: Sequence[Tuple[int, float]] = STOP_STEPS,
                still_running: Optional[Callable[[List[subprocess.Popen], int], None]] = None) -> None:
    """Stop every child of ``procs`` (each the leader of its own process group,
    i.e. started with ``start_new_session=True``), all at once.

    For each ``(signal, wait)`` of ``steps`` in turn, the signal goes to the group
    of every leader still running, then up to ``wait`` wall seconds pass until
    they have exited; ``still_running(procs, signal)`` hears about those that
    outlived a step.  Once every leader is gone (or the steps are used up), each
    group gets SIGKILL, so nothing a leader started stays behind, and every
    leader is reaped."""
    live = [p for p in procs if p.poll() is None]
    for sig, wait in steps:
        if not live:
            break
        for p in live:
            _kill_group(p.pid, sig)
        deadline = time.monotonic() + wait
        while live and time.monotonic() < deadline:
            live = [p for p in live if p.poll() is None]
            if live:
                time.sleep(0.05)
        if live and still_running is not None:
            still_running(list(live), sig)
    for p in procs:
        _kill_group(p.pid, signal.SIGKILL)
        if p.poll() is None:
            try:
                p.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                pass


def run_child(argv: Sequence[str], timeout_s: float, out_dir: str, label: str = "child",
              cwd: Optional[str] = None, grace_s: float = KILL_GRACE_S,
              env: Optional[Mapping[str, str]] = None) -> ChildResult:
    """Run ``argv`` with a hard deadline of ``timeout_s`` seconds.

    stdout/stderr are kept in ``out_dir/<label>.stdout|.stderr``. On timeout the
    child's whole process group is terminated, then killed, and reaped;
    ``timed_out`` is then True. Processes the child left behind in its group
    after a normal exit are killed too.
    """
    argv = [str(a) for a in argv]
    os.makedirs(out_dir, exist_ok=True)
    out_path = os.path.join(out_dir, label + ".stdout")
    err_path = os.path.join(out_dir, label + ".stderr")
    t0 = time.monotonic()
    with open(out_path, "wb") as out_f, open(err_path, "wb") as err_f:
        try:
            proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=out_f, stderr=err_f,
                                    cwd=cwd or out_dir, start_new_session=True, close_fds=True,
                                    env=dict(env) if env is not None else None,
                                    preexec_fn=_die_with_parent(os.getpid()))
        except OSError as exc:
            what = "not found" if isinstance(exc, FileNotFoundError) else "cannot be run"
            return ChildResult(None, False, "", "", time.monotonic() - t0,
                               error="program %r %s: %s" % (argv[0] if argv else "", what, exc))
        pgid = proc.pid  # start_new_session: the child leads its own group
        timed_out = False
        try:
            wait_exit(proc, timeout_s)
        except BaseException as exc:  # timeout, or we are interrupted ourselves
            if not isinstance(exc, subprocess.TimeoutExpired):
                # KeyboardInterrupt/SystemExit: our own child's group must not outlive us.
                _kill_group(pgid, signal.SIGKILL)
                proc.wait()
                raise
            timed_out = True
            _kill_group(pgid, signal.SIGTERM)
            try:
                wait_exit(proc, grace_s)
            except subprocess.TimeoutExpired:
                pass
        finally:
            # Whatever is left in the group (the leader on timeout, or
            # grandchildren the planner forgot) is killed and the leader reaped.
            if _group_alive(pgid):
                if not timed_out:
                    _kill_group(pgid, signal.SIGTERM)
                    deadline = time.monotonic() + grace_s
                    while _group_alive(pgid) and time.monotonic() < deadline:
                        time.sleep(0.02)
                _kill_group(pgid, signal.SIGKILL)
            proc.wait()
    elapsed = time.monotonic() - t0
    with open(out_path, "r", encoding="utf-8", errors="replace") as f:
        stdout = f.read()
    with open(err_path, "r", encoding="utf-8", errors="replace") as f:
        stderr = f.read()
    return ChildResult(proc.returncode, timed_out, stdout, stderr, elapsed, pid=proc.pid)


def run_logged(argv: Sequence[str], log_path: str, err_path: str, timeout_s: float,
               steps: Sequence[Tuple[int, float]] = STOP_STEPS, env: Optional[Mapping[str, str]] = None,
               started: Optional[Callable[[subprocess.Popen], None]] = None,
               ended: Optional[Callable[[subprocess.Popen], None]] = None) -> Tuple[Optional[int], float, str]:
    """Run a long child (a mission, a coordinator) in its own session, stdout to
    ``log_path`` and stderr to ``err_path``, for at most ``timeout_s`` wall s; past
    that its group is stopped with ``steps`` (:func:`stop_groups`). ``started`` and
    ``ended`` see the process (to stop it from elsewhere meanwhile). Returns (exit
    status, None when the limit passed; wall s; the last non-blank line of its
    stderr). An empty stderr file is removed."""
    t0 = time.monotonic()
    with open(log_path, "wb") as log, open(err_path, "wb") as err:
        p = subprocess.Popen(list(argv), env=dict(env) if env is not None else None, stdout=log, stderr=err,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        if started is not None:
            started(p)
        try:
            wait_exit(p, timeout_s)
        except subprocess.TimeoutExpired:
            stop_groups([p], steps)
            return None, time.monotonic() - t0, ""
        finally:
            if ended is not None:
                ended(p)
    with open(err_path, encoding="utf-8", errors="replace") as fh:
        lines = [ln for ln in fh.read().splitlines() if ln.strip()]
    if not lines:
        os.remove(err_path)
    return p.returncode, time.monotonic() - t0, lines[-1] if lines else ""
