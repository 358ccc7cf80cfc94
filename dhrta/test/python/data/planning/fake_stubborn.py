"""Fake planner that ignores SIGTERM (so only SIGKILL stops it)."""
import signal
import sys
import time

signal.signal(signal.SIGTERM, signal.SIG_IGN)
with open(sys.argv[1], "w") as f:
    f.write("started\n")
time.sleep(120)
