"""Shared by the cli_*.py end-to-end tests: argument parsing, running tools, checks."""
import argparse
import json
import os
import shutil
import subprocess
import sys

FAILURES = []


def args():
    p = argparse.ArgumentParser()
    for name in ("--bin", "--data", "--test-data", "--shared-data", "--work"):
        p.add_argument(name, required=True)
    a = p.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    return a


def run(a, tool, *argv, expect_ok=True):
    """Runs a tool; returns (exit code, stdout, stderr)."""
    cmd = [os.path.join(a.bin, tool), *map(str, argv)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if expect_ok and r.returncode != 0:
        check(False, f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r.returncode, r.stdout, r.stderr


def check(cond, message):
    if not cond:
        FAILURES.append(message)
        print("FAIL:", message)
    return cond


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)
    return path


def finish(passed_checks_name):
    if FAILURES:
        print(f"{passed_checks_name}: {len(FAILURES)} check(s) failed")
        sys.exit(1)
    print(f"{passed_checks_name}: all checks passed")
