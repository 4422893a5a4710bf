"""No process of a sweep outlives it: ``kill -9`` of ``run`` takes its forkserver, workers and
resource tracker (local), or its Dask workers, with it within seconds; a sweep that ends,
normally or by Ctrl-C, says nothing of leaked semaphores.

Each sweep runs in a session of its own, so its process group finds every process it
started, reparented or not.
"""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from commands import said

# Runs that would take minutes: the sweep is killed in the middle of its first two.
LONG = ["run", "--optimizers", "arso", "--option", "arso:restart=random", "--problems",
        "oscillator", "--params", "1", "--seeds", "2", "--budget", "100000000", "--jobs", "2",
        "--quiet"]


def group(pgid: int) -> dict[int, tuple[int, str]]:
    """The live processes of process group ``pgid``: pid -> (parent pid, command line)."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:  # ended meanwhile
            continue
        # Fields after the command name, which is in parentheses and may hold spaces.
        state, ppid, pg = stat[stat.rindex(")") + 2:].split()[:3]
        if int(pg) == pgid and state != "Z":
            out[int(entry.name)] = (int(ppid), cmdline)
    return out


def wait_for(condition, seconds: float):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.1)
    return condition()


def start(argv, tmp_path):
    with open(tmp_path / "stderr", "w") as err:
        # SIGINT as at a terminal, whatever this process was given.
        return subprocess.Popen([sys.executable, "-P", "-m", "arso_bench", *argv],
                                stdout=subprocess.DEVNULL, stderr=err, start_new_session=True,
                                preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def forkserver_children(sweep):
    """The local workers: the forkserver's children, the sweep's grandchildren."""
    return lambda procs: [p for p, (ppid, _) in procs.items()
                          if ppid not in (sweep.pid, 1) and ppid in procs]


def kill_and_count_survivors(sweep, workers, signum=signal.SIGKILL) -> dict:
    """Send ``signum`` to ``sweep`` alone once ``workers(processes)`` lists two, two seconds
    into their runs; the processes of its group still alive 10 s after it ended."""
    try:
        assert wait_for(lambda: len(workers(group(sweep.pid))) >= 2, 120), group(sweep.pid)
        time.sleep(2)
        os.kill(sweep.pid, signum)
        sweep.wait(60)
        wait_for(lambda: not group(sweep.pid), 10)
        return group(sweep.pid)
    finally:
        for pid in group(sweep.pid):  # leave nothing behind, whatever the outcome
            os.kill(pid, signal.SIGKILL)


@pytest.mark.process
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads processes from /proc")
def test_sigkill_of_a_local_sweep_leaves_no_process(tmp_path):
    sweep = start(LONG + ["--out", str(tmp_path / "store")], tmp_path)
    assert kill_and_count_survivors(sweep, forkserver_children(sweep)) == {}
    assert sweep.returncode == -signal.SIGKILL


@pytest.mark.process
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads processes from /proc")
def test_ctrl_c_of_a_local_sweep_stops_every_process_and_leaks_no_semaphore(tmp_path):
    store = tmp_path / "store"
    sweep = start(LONG + ["--out", str(store)], tmp_path)
    assert kill_and_count_survivors(sweep, forkserver_children(sweep), signal.SIGINT) == {}
    assert sweep.returncode == 130
    assert (tmp_path / "stderr").read_text().splitlines() == [
        f"arso-bench: 0 runs are stored in {store}; continue with the same command and --resume",
        "arso-bench: interrupted"]


@pytest.mark.process
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads processes from /proc")
def test_sigkill_of_a_dask_sweep_leaves_no_process(tmp_path):
    pytest.importorskip("distributed")
    sweep = start(LONG + ["--executor", "dask", "--out", str(tmp_path / "store")], tmp_path)
    survivors = kill_and_count_survivors(
        sweep, lambda procs: [p for p, (ppid, cmd) in procs.items()
                              if ppid == sweep.pid and "spawn_main" in cmd])
    assert survivors == {}


@pytest.mark.process
@pytest.mark.slow
def test_a_finished_sweep_leaks_no_semaphore(tmp_path):
    argv = ["run", "--optimizers", "arso,nelder-mead", "--problems", "oscillator", "--params",
            "1", "--seeds", "2", "--budget", "300", "--jobs", "2", "--quiet",
            "--out", str(tmp_path / "store")]
    done = subprocess.run([sys.executable, "-P", "-m", "arso_bench", *argv], capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "leaked" not in done.stderr and "resource_tracker" not in done.stderr, done.stderr
    assert said(done.stderr) == []
