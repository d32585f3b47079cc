"""The machine the report is built on: host name, CPU model, cores, memory, OS.

The records do not name their machine (unless they carry a `host` key); the front page says
so and shows this machine, which for ci/quick, ci/report and ci/nightly is the one that ran
the cases.
"""
import os
import platform
import socket


def _cpuinfo(path="/proc/cpuinfo"):
    model, physical = "", set()
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            phys = core = None
            for line in f:
                key, _, value = line.partition(":")
                key, value = key.strip(), value.strip()
                if key == "model name" and not model:
                    model = value
                elif key == "physical id":
                    phys = value
                elif key == "core id":
                    core = value
                elif not key and phys is not None and core is not None:
                    physical.add((phys, core))
                    phys = core = None
            if phys is not None and core is not None:
                physical.add((phys, core))
    except OSError:
        pass
    return model or platform.processor() or "unknown", len(physical) or None


def _memory_gib(path="/proc/meminfo"):
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) / 1024 ** 2
    except (OSError, ValueError, IndexError):
        pass
    return None


def machine_info():
    """{'hostname', 'cpu', 'logical_cpus', 'physical_cores', 'memory_gib', 'os', 'python'}."""
    model, physical = _cpuinfo()
    return {"hostname": socket.gethostname(), "cpu": model,
            "logical_cpus": os.cpu_count(), "physical_cores": physical,
            "memory_gib": _memory_gib(),
            "os": f"{platform.system()} {platform.release()}",
            "python": platform.python_version()}
