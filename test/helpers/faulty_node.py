"""Test helper: a process that exits badly, to show the post-shutdown checks can fail.

usage: faulty_node.py traceback|exit3|ignore_sigint
"""
import signal
import sys
import time

mode = sys.argv[1]
print("faulty_node ready", flush=True)
if mode == "traceback":
    time.sleep(0.2)
    raise RuntimeError("deliberate failure")
if mode == "exit3":
    time.sleep(0.2)
    sys.exit(3)
if mode == "ignore_sigint":
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        time.sleep(0.1)
