"""Fake planner that hangs: writes its own pid to argv[1], then sleeps."""
import os
import sys
import time

with open(sys.argv[1] + ".tmp", "w") as f:
    f.write("%d\n" % os.getpid())
os.replace(sys.argv[1] + ".tmp", sys.argv[1])
time.sleep(600)
