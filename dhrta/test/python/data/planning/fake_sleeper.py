"""Fake planner that never finishes: it spawns a grandchild (which also
sleeps), writes the grandchild's pid to argv[1], then sleeps itself."""
import os
import subprocess
import sys
import time

child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
with open(sys.argv[1] + ".tmp", "w") as f:
    f.write("%d\n" % child.pid)
os.replace(sys.argv[1] + ".tmp", sys.argv[1])
time.sleep(120)
