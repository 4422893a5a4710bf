"""Run a session's surviving mutants again against the tests as they are now.

    python mutation/recheck.py scoring        (after bash mutation/run.sh scoring)
    python mutation/recheck.py scoring 28 60  (only the survivors on those lines)
    python mutation/recheck.py scoring --timeouts  (the mutants that timed out, instead)

Each survivor's diff (except those of operators the config now excludes) is applied in a scratch copy of the tracked files, the config's test
command runs there, and the outcome is printed: killed (a test now fails), survived, or
timeout (still running after three times the config's timeout); or stale, if the code it
mutated has changed since the session was made (run the module's session anew).
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

repo = Path(subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True,
                           text=True, check=True).stdout.strip())
name, args = sys.argv[1], sys.argv[2:]
timeouts = "--timeouts" in args
lines = {int(a) for a in args if a != "--timeouts"}
config = tomllib.loads((repo / "mutation" / f"{name}.toml").read_text())["cosmic-ray"]
excluded = config.get("filters", {}).get("operators-filter", {}).get("exclude-operators", [])
dump = subprocess.run(["cosmic-ray", "dump", str(repo / "mutation" / f"{name}.sqlite")],
                      capture_output=True, text=True, check=True).stdout
files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=repo,
                       capture_output=True, text=True, check=True).stdout.split()


def at_end(diff: str) -> str:
    """The diff with its last context line dropped if it is the empty line cosmic-ray adds
    after a module's last line (patch cannot find it), its hunk header counted to match."""
    if not diff.endswith("\n "):
        return diff + "\n"
    head, _, body = diff.rpartition("\n@@ ")
    counts, _, rest = body.partition(" @@")
    old, new = (f"{a},{int(b) - 1}" for a, b in (c.split(",") for c in counts.split()))
    return f"{head}\n@@ {old} {new} @@{rest[:-2]}\n"


for line in dump.splitlines():
    item, result = json.loads(line)
    if not result or result.get("worker_outcome") != "normal":
        continue
    timed_out = result.get("test_outcome") == "killed" and result.get("output") == "timeout"
    if not (timed_out if timeouts else result.get("test_outcome") == "survived"):
        continue
    m = item["mutations"][0]
    if lines and m["start_pos"][0] not in lines:
        continue
    if any(re.match(pattern, m["operator_name"]) for pattern in excluded):
        print(f"excluded {m['operator_name']} #{m['occurrence']} line {m['start_pos'][0]}")
        continue
    with tempfile.TemporaryDirectory() as scratch:
        subprocess.run(["cp", "-P", "--parents", "-t", scratch, *files], cwd=repo, check=True)
        applied = subprocess.run(["patch", "-s", "-p1", "--dry-run"], cwd=scratch,
                                 input=at_end(result["diff"]), text=True, capture_output=True)
        if applied.returncode != 0:  # the code there has changed since the session was made
            print(f"stale    {m['operator_name']} #{m['occurrence']} line {m['start_pos'][0]}")
            continue
        subprocess.run(["patch", "-s", "-p1"], cwd=scratch, input=at_end(result["diff"]),
                       text=True, check=True)
        try:
            run = subprocess.run(shlex.split(config["test-command"]), cwd=scratch,
                                 env={**os.environ, "PYTHONPATH": scratch, "PYTEST_ADDOPTS": "-m ''"}, capture_output=True,
                                 timeout=config["timeout"] * 3)
            verdict = "survived" if run.returncode == 0 else "killed"
        except subprocess.TimeoutExpired:
            verdict = "timeout"
    print(f"{verdict:8} {m['operator_name']} #{m['occurrence']} line {m['start_pos'][0]}")
