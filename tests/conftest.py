"""Shared fixtures: a headless OpenGL context, and meshes and scenes that tests can reason
about analytically (a sphere of radius 5 at the origin, seen from (0, 0, 20))."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import ClassVar

import hypothesis
import numpy as np
import pytest

from eggscene.geometry.mesh import Mesh
from eggscene.gl import headless
from eggscene.scene.shape import Shape

# Before any test module imports pyglet.gl (eggscene.gl.renderer does): GL tests run headless.
headless.select_headless()

# No per-example deadline for the @given tests that set none (hypothesis's default is 200 ms):
# a deadline is a timing assert, which a loaded machine fails; `max_examples` bounds a run.
hypothesis.settings.register_profile("eggscene", deadline=None)
hypothesis.settings.load_profile("eggscene")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):
    """With EGGSCENE_NO_SKIPS=1 (as CI sets it) a skipped test fails, with its reason: CI has
    every package installed, so a skip there means a test that did not run (no Xvfb, no
    compatibility context), and a run must not pass on tests that did not run."""
    outcome = yield
    report = outcome.get_result()
    if (
        os.environ.get("EGGSCENE_NO_SKIPS") == "1"
        and report.skipped
        and not hasattr(report, "wasxfail")
    ):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped ({reason}), but EGGSCENE_NO_SKIPS=1 allows no skips"


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector: pytest.Collector):
    """The same for a whole module skipped at import (pytest.importorskip at its top)."""
    outcome = yield
    report = outcome.get_result()
    if os.environ.get("EGGSCENE_NO_SKIPS") == "1" and report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped ({reason}), but EGGSCENE_NO_SKIPS=1 allows no skips"


@pytest.fixture(scope="session")
def gl_context() -> None:
    """A current headless (EGL) OpenGL 3.3 context for the whole session.

    Skips the test, with the reason, only when no such context can be created here (and
    under EGGSCENE_NO_SKIPS=1, as in CI, that skip fails the test).
    """
    try:
        headless.ensure_context()
    except headless.HeadlessUnavailable as error:
        pytest.skip(f"no headless OpenGL context (EGL): {error}")


@dataclass(frozen=True)
class StandIn(Shape):
    """A shape that a test draws with a mesh it gives the renderer (`Renderer(meshes=...)`),
    never built: only a key, `name` and `resolution` telling stand-ins apart."""

    kind: ClassVar[str] = "stand-in"
    name: str = ""
    resolution: int = 0

    def vertex_count(self) -> int:
        return 0  # its mesh is the test's, not budgeted

    def build(self, dtype: type) -> Mesh:
        raise AssertionError("a stand-in is drawn with the mesh its test gives, never built")


def uv_sphere(radius: float = 5.0, stacks: int = 64, slices: int = 128) -> Mesh:
    """A UV sphere around the origin with its poles on the z axis, so that the pole (0, 0, r)
    is a vertex facing a camera on +z; normals exact (p / r); triangles counter-clockwise
    from outside. Rotating it about z by a multiple of 2 pi / slices maps it to itself."""
    theta = np.linspace(0.0, np.pi, stacks + 1)  # from +z
    phi = np.linspace(0.0, 2 * np.pi, slices + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")  # (stacks + 1, slices + 1)
    normals = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], axis=-1)
    normals = normals.reshape(-1, 3)
    normals[np.abs(normals) < 1e-15] = 0.0
    index = np.arange((stacks + 1) * (slices + 1)).reshape(stacks + 1, slices + 1)
    a, b = index[:-1, :-1], index[1:, :-1]
    c, d = index[1:, 1:], index[:-1, 1:]
    triangles = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    # Drop the degenerate triangles at the poles (two equal corners).
    p0, p1, p2 = (normals[triangles[:, i]] for i in range(3))
    keep = np.linalg.norm(np.cross(p1 - p0, p2 - p0), axis=1) > 1e-12
    return Mesh(
        (normals * radius).astype(np.float32),
        normals.astype(np.float32),
        triangles[keep].astype(np.uint32),
    )


@pytest.fixture(scope="session")
def sphere() -> Mesh:
    """uv_sphere(): radius 5, 64 stacks, 128 slices."""
    return uv_sphere()
