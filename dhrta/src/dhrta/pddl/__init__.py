"""PDDL 2.1 reader/writer (no dependencies): levels 1-3 and timed initial literals, as VAL
reads them; PDDL 3, derived predicates and PDDL+ are refused with :class:`PddlUnsupported`.

>>> from dhrta.pddl import read_domain, read_problem, write_problem
"""
from dhrta.pddl.model import (Action, Domain, Function, Predicate, Problem, check_name, conjuncts,
                    is_valid_name)
from dhrta.pddl.parser import parse_domain, parse_problem, read_domain, read_problem
from dhrta.pddl.sexpr import PddlError, PddlUnsupported
from dhrta.pddl.writer import atomic_write, write_domain, write_problem

__all__ = ["Action", "Domain", "Function", "Predicate", "Problem", "PddlError", "PddlUnsupported",
           "check_name", "conjuncts", "is_valid_name", "parse_domain", "parse_problem",
           "read_domain", "read_problem", "write_domain", "write_problem", "atomic_write"]
