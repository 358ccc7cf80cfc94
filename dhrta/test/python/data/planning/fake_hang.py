"""Fake planner that hangs: appends its own pid to the file argv[1] (one line per
planner, so several can share it), then sleeps."""
import os
import sys
import time

fd = os.open(sys.argv[1], os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
os.write(fd, b"%d\n" % os.getpid())
os.close(fd)
time.sleep(600)
