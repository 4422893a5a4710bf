"""The command line as the tests call it: in this process through ``main`` (the default: no
interpreter start-up, the kernels already compiled), or in a Python process of its own where
what is tested is the process (its environment, signals, exit)."""
import contextlib
import io
import subprocess
import sys

from arso_bench.cli.main import main


def in_process(*args: str) -> subprocess.CompletedProcess:
    """``python -m arso_bench ARGS`` run through ``main``: its exit status and what it
    printed, as a process would give them."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(list(args))
        except SystemExit as exc:  # --help, and argparse's own exits
            status = exc.code if isinstance(exc.code, int) else 0 if exc.code is None else 1
    return subprocess.CompletedProcess(["arso-bench", *args], status, out.getvalue(),
                                       err.getvalue())


def in_a_process(*args: str, env=None, cwd=None, timeout=300) -> subprocess.CompletedProcess:
    """``python -P -m arso_bench ARGS`` in a process of its own (-P: the installed package,
    never a checkout in the working directory)."""
    return subprocess.run([sys.executable, "-P", "-m", "arso_bench", *args], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=timeout)


def said(stderr: str) -> list[str]:
    """The lines a command wrote to stderr, less the package's notice of a first compile
    (which a cold kernel cache prints, and a warm one does not)."""
    return [line for line in stderr.splitlines() if not line.startswith("arso-bench: compil")]
