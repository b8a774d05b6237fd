"""Runs one bsolid tool for a workflow job: its stdout (the tool's --json report) into --stdout, or
into --log with the tool's stderr where there is no --stdout (a tool that writes files and a text
summary: bsfibres, bsrender). --status FILE is written in any case: {"failed": false, "tool",
"exit"} when the tool succeeded. An exit code outside --ok is the subject's failure: with
--record-failures the report (--stdout and --status) becomes {"failed": true, "tool", "exit",
"error"} and every --placeholder output an empty file, so that the job succeeds and the cohort
table says what went wrong; without it the job fails with the tool's code. --after REPORT skips
the tool (recording why) when an earlier job's REPORT (a tool's report or a --status file)
recorded a failure; a skip after a skip passes the first reason on."""
import argparse
import json
import os
import subprocess
import sys


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--stdout")
    p.add_argument("--status")
    p.add_argument("--log", required=True)
    p.add_argument("--ok", default="0", help="exit codes that are success, e.g. 0,3")
    p.add_argument("--placeholder", action="append", default=[])
    p.add_argument("--after", action="append", default=[])
    p.add_argument("--record-failures", action="store_true")
    p.add_argument("command", nargs=argparse.REMAINDER)
    a = p.parse_args()
    command = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not command:
        sys.exit("run_tool.py: no command")
    tool = os.path.basename(command[0])
    os.makedirs(os.path.dirname(os.path.abspath(a.log)), exist_ok=True)

    if not (a.stdout or a.status):
        sys.exit("run_tool.py: --stdout or --status")

    def write(report):
        for path in (a.stdout, a.status):
            if path:
                with open(path, "w") as f:
                    json.dump(report, f, indent=1)

    def record(failure):
        for path in a.placeholder:
            open(path, "w").close()
        write({"failed": True, "tool": tool, **failure})

    for earlier in a.after:
        with open(earlier) as f:
            text = f.read()
        report = json.loads(text) if text.strip() else {"failed": True, "error": "empty report"}
        if report.get("failed"):
            why = report.get("error", "") if report.get("skipped") else \
                f"not run: {report.get('tool', 'an earlier tool')} failed: {report.get('error', '')}"
            with open(a.log, "w") as log:
                log.write(why + "\n")
            record({"exit": None, "error": why, "skipped": True})
            return 0

    with open(a.log, "w") as log:
        log.write("$ " + " ".join(command) + "\n")
        log.flush()
        if a.stdout:
            with open(a.stdout, "w") as out:
                r = subprocess.run(command, stdout=out, stderr=subprocess.PIPE, text=True)
        else:
            r = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            log.write(r.stdout)
        log.write(r.stderr)
        log.write(f"exit {r.returncode}\n")
    if r.returncode in {int(c) for c in a.ok.split(",")}:
        if a.status:
            with open(a.status, "w") as f:
                json.dump({"failed": False, "tool": tool, "exit": r.returncode}, f, indent=1)
        return 0
    error = r.stderr.strip().splitlines()
    error = error[-1] if error else f"exit {r.returncode} with no message"
    if not a.record_failures:
        print(f"run_tool.py: {tool} failed (exit {r.returncode}): {error}", file=sys.stderr)
        return r.returncode if r.returncode > 0 else 1
    record({"exit": r.returncode, "error": error})
    return 0


if __name__ == "__main__":
    sys.exit(main())
