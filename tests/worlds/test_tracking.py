"""Which perceived blob is which known one, and where a dropped piece is found again."""

from __future__ import annotations

from tamp.perception.observation import PerceivedBlob, resting_point
from tamp.worlds.drake.tracking import RELOCATE_DISTANCE, Tracked, assign, unclaimed


def _blob(colour: str, x: float, y: float) -> PerceivedBlob:
    return PerceivedBlob(colour, (x, y, 0.75), (x, y, 0.76), (0.0, 0.0), 100, ())


def _known(colour: str, x: float, y: float) -> Tracked:
    b = _blob(colour, x, y)
    return Tracked(colour, [resting_point(b)], b)


def test_a_piece_dropped_far_away_is_the_blob_no_other_accounts_for() -> None:
    known = {
        "d1": _known("red", 0.6, 0.0),
        "d2": _known("red", 0.7, 0.2),
        "d3": _known("blue", 0.8, 0.0),
    }
    # d1 fell from the SHOW pose, farther than RELOCATE_DISTANCE from where it was picked.
    seen = [_blob("red", 0.7, 0.2), _blob("red", 1.0, 0.1), _blob("blue", 0.8, 0.0)]
    assert abs(1.0 - 0.6) > RELOCATE_DISTANCE
    assert "d1" not in assign(seen, known)
    assert unclaimed(seen, known, "d1") is seen[1]
    # The other red blob is d2's, so it is never taken for d1; a blue one never is either.
    assert unclaimed(seen[::2], known, "d1") is None


def test_of_several_unclaimed_blobs_the_nearest_is_taken() -> None:
    known = {"d1": _known("yellow", 0.6, 0.0)}
    seen = [_blob("yellow", 1.1, 0.3), _blob("yellow", 0.9, 0.0)]
    assert unclaimed(seen, known, "d1") is seen[1]
