"""PDDL 2.1 reader/writer (no dependencies).

>>> from dhrta.pddl import read_domain, read_problem, write_problem
"""
from dhrta.pddl.model import (Action, Domain, Function, Predicate, Problem, check_name, conjuncts,
                    is_valid_name)
from dhrta.pddl.parser import parse_domain, parse_problem, read_domain, read_problem
from dhrta.pddl.sexpr import PddlError
from dhrta.pddl.writer import atomic_write, write_domain, write_problem

__all__ = ["Action", "Domain", "Function", "Predicate", "Problem", "PddlError",
           "check_name", "conjuncts", "is_valid_name", "parse_domain", "parse_problem",
           "read_domain", "read_problem", "write_domain", "write_problem", "atomic_write"]
