"""What the run's figures depend on, printed at the top: the machine, the versions, the GL
renderer and the commit."""

from __future__ import annotations

import os
import platform
import subprocess
from pathlib import Path

import numpy as np

from tools.bench.figures import ROOT


def machine() -> dict[str, str]:
    import pyglet

    info = {
        "machine": platform.machine(),
        "cpu": _cpu_model(),
        "cores": str(os.cpu_count()),
        "system": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "pyglet": pyglet.version,
        "commit": _commit(),
        "load_average": " ".join(f"{x:.2f}" for x in os.getloadavg()),
        "MESA_SHADER_CACHE_DISABLE": os.environ.get("MESA_SHADER_CACHE_DISABLE", "unset"),
    }
    try:
        from eggscene.gl import headless

        headless.ensure_context()
        from pyglet.gl import gl_info

        info["gl_renderer"] = gl_info.get_renderer()
        info["gl_version"] = gl_info.get_version_string()
    except Exception as error:  # headless sections are skipped below with the reason
        info["gl_renderer"] = f"unavailable: {error}"
    return info


def _commit() -> str:
    """The checkout's commit, with "+changes" when the tree differs from it."""
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=ROOT, capture_output=True, text=True,
        ).stdout.strip()  # fmt: skip
    except OSError:
        return "unknown"
    return f"{head}+changes" if head and dirty else (head or "unknown")


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"
