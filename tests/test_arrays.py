"""tamp.arrays: the one float vector for pydrake, from any iterable of numbers."""

from __future__ import annotations

import numpy as np

from tamp.arrays import vec


def test_vec_makes_a_float_vector_of_lists_tuples_generators_and_arrays() -> None:
    for values in ([1, 2, 3], (1.0, 2.0, 3.0), (x for x in (1, 2, 3)), np.arange(1, 4)):
        v = vec(values)
        assert v.dtype == np.float64 and v.tolist() == [1.0, 2.0, 3.0]
    same = np.array([0.5, 1.5])
    assert vec(same) is same  # a float array passes through uncopied
