"""Fake planner that crashes after printing a long stderr."""
import sys

for i in range(40):
    sys.stderr.write("diagnostic line %d\n" % i)
sys.stderr.write("fatal: planner exploded\n")
sys.exit(3)
