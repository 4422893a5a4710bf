"""The machine a measurement was made on, as a file of figures records it."""
from __future__ import annotations

import os
import platform
import socket
from datetime import datetime, timezone
from importlib import metadata


def cpu_model() -> str:
    """The CPU's name from /proc/cpuinfo (Linux), else what :mod:`platform` says."""
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.partition(":")[2].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict:
    """Host, cores, CPU, load, Python and the numerical stack's versions, and the time (UTC).

    The load (``os.getloadavg``, where the system has one) says how quiet the machine was:
    timings made beside other work are slower.
    """
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    return {"host": socket.gethostname(), "cores": os.cpu_count(), "cpu": cpu_model(),
            "load_average": list(load) if load else None,
            "python": platform.python_version(), "platform": platform.platform(),
            **{name: metadata.version(name) for name in ("arso-bench", "numba", "llvmlite",
                                                         "numpy")},
            "date": datetime.now(timezone.utc).isoformat(timespec="seconds")}
