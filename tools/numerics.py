"""The numerics the studies share, from the library (`eggscene.normals`): the derivative
estimators (`METHODS`: forward, central, central4, richardson, complex step), the exact
references (mpmath, `EXACT_DIGITS` digits; their limits at the poles) and the angles and
failures they are measured by. Named here as the tools and their tests have always used them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import DTypeLike

from eggscene.normals.angles import (  # noqa: F401
    FAILURE_KINDS,
    Reference,
    angle_between,
    angle_to_reference,
    classify,
)
from eggscene.normals.check import TOLERANCE_ULPS
from eggscene.normals.estimators import (  # noqa: F401
    METHODS,
    Method,
    Position,
    complex_dtype,
    normal_from_partials,
    numerical_normal,
    partials,
)
from eggscene.normals.exact import EXACT_DIGITS, POLE_OFFSET, exact_egg, exact_teapot  # noqa: F401

ANALYTIC_TOLERANCE_ULPS = TOLERANCE_ULPS["egg"]
"""The egg's analytic normals' stated accuracy: within 4 ulps of 1 radian of the exact normal
(tests/unit/test_geometry_egg.py's ANGLE_ULPS), everywhere, poles included."""


def tolerance(dtype: DTypeLike) -> float:
    """Radians the analytic normals of `dtype` may be off by (`ANALYTIC_TOLERANCE_ULPS`)."""
    return ANALYTIC_TOLERANCE_ULPS * float(np.finfo(np.dtype(dtype)).eps)
