"""The numeric array type and the one pydrake conversion every numeric module shares.

Plain numpy: importing it loads no pydrake, so the domain's neighbours may use it too.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]
"""A float array (a vector, a matrix, a stack of joint vectors)."""


def vec(values: Iterable[float] | Array) -> Any:
    """A float vector for pydrake (whose stubs mistype numpy vectors)."""
    return np.asarray(list(values) if not isinstance(values, np.ndarray) else values, float)
