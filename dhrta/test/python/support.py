"""Helpers several test modules share (not tests themselves)."""
import os

from dhrta.pddl import read_domain, read_problem
from dhrta.rosplan.kb import KnowledgeBase

HERE = os.path.dirname(os.path.abspath(__file__))
DOMAIN = os.path.normpath(os.path.join(HERE, "..", "..", "..", "pddl", "dhrta_auv.pddl"))
#: one AUV's problem of the small mission, as its knowledge base would hold it
KB_PROBLEM = os.path.join(HERE, "data", "rosplan", "auv1_small.pddl")


def small_kb() -> KnowledgeBase:
    """A knowledge base of our domain loaded with :data:`KB_PROBLEM`."""
    dom = read_domain(DOMAIN)
    kb = KnowledgeBase(dom)
    kb.load_problem(read_problem(KB_PROBLEM, dom))
    return kb


def pid_alive(pid: int) -> bool:
    """Whether process ``pid`` still runs (a zombie does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False
