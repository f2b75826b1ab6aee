"""The Python tests' shared parts: scripts/ on the path (the source folder is argv[1]), check()
printing each case, and done() exiting non-zero if any failed."""
import os
import sys

fails = []
sys.path.insert(0, os.path.join(sys.argv[1] if len(sys.argv) > 1 else ".", "scripts"))


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        fails.append(what)


def done(name, ok_text):
    if fails:
        sys.exit(f"{name}: {len(fails)} case(s) failed")
    print(f"{name}: {ok_text}")
