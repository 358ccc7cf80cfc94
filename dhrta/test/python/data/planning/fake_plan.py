"""Fake planner: records its argv as JSON in argv[1], then prints a plan.

Usage: fake_plan.py ARGV_JSON DOMAIN PROBLEM [PLAN_FILE]
With PLAN_FILE the plan is written there, else printed on stdout (twice, an
anytime planner's worse first plan, then a better one)."""
import json
import sys

with open(sys.argv[1], "w") as f:
    json.dump(sys.argv[1:], f)
worse = "0.000: (navigate r1 w0 w3) [30.000]\n30.000: (take-image r1 w3) [10.000]\n"
better = "0.000: (navigate r1 w0 w1) [10.000]\n10.000: (take-image r1 w1) [10.000]\n"
if len(sys.argv) > 4:
    with open(sys.argv[4], "w") as f:
        f.write("; from file\n" + better)
else:
    sys.stdout.write("; Plan found with metric 40.000\n" + worse + "; States evaluated: 12\n")
    sys.stdout.write("; Plan found with metric 20.000\n" + better + "; Time 0.01\n")
