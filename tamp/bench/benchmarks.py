"""What each committed benchmark of bench/ runs: its suite or its episode specs.

They live in the package, so the scripts stay thin (options and report) and the tests
rerun a small part of each committed result without loading a script
(tests/bench/test_committed_results.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tamp.bench.episodes import EpisodeSpec, default_encoding
from tamp.bench.suite import GridPoint, Suite
from tamp.domain.examples import EXAMPLES
from tamp.domain.params import FeedbackGuess, Params
from tamp.executive.loop import ForcedFailures
from tamp.planners.registry import ENCODINGS, PLANNERS
from tamp.worlds.abstract import FaultConfig

# ----------------------------------------------------------------------------- planner suites


def planners_suite(timeout: float) -> Suite:
    """bench/planners.py: the five examples (``tamp.domain.examples``: generated with all
    defaults), every planner that plans."""
    points = tuple(GridPoint.generated(pieces, seed) for pieces, seed in EXAMPLES.values())
    return Suite(
        source="bench/planners.py",
        name="planners",
        description="every planner on the five shipped examples",
        points=points,
        planners=tuple(PLANNERS),
        encodings=ENCODINGS,
        timeout=timeout,
        memory_mb=None,
    )


HTN_ENGINE_PLANNERS = (
    ("tamp-htn", "htn"),
    ("aries-opt", "htn"),
    ("fast-downward-opt", "classical"),
    ("fast-downward", "classical"),
)
"""bench/htn_engine.py's planners, each with the one encoding it takes."""


def htn_engine_suite(sizes: list[int], seeds: int, timeout: float) -> Suite:
    """bench/htn_engine.py: size n, seed s is ``generate(n, 100 + s)``. Each planner takes one
    encoding, so planners x encodings is exactly ``HTN_ENGINE_PLANNERS``."""
    return Suite(
        source="bench/htn_engine.py",
        name="htn-engine",
        description="the native HTN engine against the other optimal planners",
        points=tuple(GridPoint.generated(n, 100 + seed) for n in sizes for seed in range(seeds)),
        planners=tuple(p for p, _ in HTN_ENGINE_PLANNERS),
        encodings=("htn", "classical"),
        timeout=timeout,
        memory_mb=None,
    )


def aries_suite(instances: int, timeout: float) -> Suite:
    """bench/aries_suite.py: ``generate(1 + i % 3, 1000 + i)``; fast-downward-opt takes only
    the classical encoding, aries-opt only the HTN."""
    return Suite(
        source="bench/aries_suite.py",
        name="aries-opt",
        description="aries-opt (HTN) versus fast-downward-opt (classical)",
        points=tuple(GridPoint.generated(1 + i % 3, 1000 + i) for i in range(instances)),
        planners=("fast-downward-opt", "aries-opt"),
        encodings=("classical", "htn"),
        timeout=timeout,
        memory_mb=None,
    )


# ----------------------------------------------------------------------------- chapter 6

# The contingencies the thesis met (section 6.2): precarious grasps, misses, a fallible user.
CHAPTER6_FAULTS = FaultConfig(wrong_answer_rate=0.05, grasp_failure_rate=0.05, poor_grasp_rate=0.1)
# Optimal within a minute up to six pieces (fast-downward-opt: four); lama alone beyond.
CHAPTER6_OPTIMAL = "tamp-htn"
# A poor grasp as in the thesis's figure 6.1 (0.78 -> 0.45): our good-grasp similarity is
# about 1, so the factor that lands near 0.45 is lower than the thesis's ratio.
POOR_GRASPS = FaultConfig(
    wrong_answer_rate=0.05, grasp_failure_rate=0.05, poor_grasp_rate=0.5,
    poor_grasp_factor=(0.35, 0.55),
)  # fmt: skip


@dataclass(frozen=True)
class Setting:
    """One setting of bench/chapter6.py: an experiment of the thesis, its planners and world."""

    experiment: str
    pieces: int
    planners: tuple[str, ...]
    colours: tuple[str, ...] | None = None
    one_per_colour: bool = False
    params: Params = field(default_factory=Params)
    faults: FaultConfig = CHAPTER6_FAULTS
    guesses: tuple[FeedbackGuess, ...] = ("ml",)
    forced: ForcedFailures = "thesis"


def chapter6_settings(lama: str, optimal: str | None) -> list[Setting]:
    """The settings, with ``lama`` the satisficing planner and ``optimal`` the optimal one
    of the small experiments (None: none)."""
    small = (lama, optimal) if optimal else (lama,)
    both: tuple[FeedbackGuess, ...] = ("ml", "any")
    return [
        Setting("1. one piece", 1, small),
        Setting("1. one piece, b_min = 0", 1, small, params=Params(b_min=0.0)),
        Setting("1. one piece, b_min = 1", 1, small, params=Params(b_min=1.0)),
        Setting("1. one piece, rho = 300", 1, small, params=Params(rho=300.0)),
        Setting("1. one piece, poor grasps 50%", 1, small, faults=POOR_GRASPS),
        Setting("2. one piece per colour", 4, small, one_per_colour=True),
        Setting("3. three blue pieces", 3, small, colours=("blue",), guesses=both),
        Setting("3. three red pieces", 3, small, colours=("red",), guesses=both),
        # Without the thesis's forced failures a cost-blind planner never asks:
        Setting(
            "3. three blue pieces, forced failures rise",
            3,
            (lama,),
            colours=("blue",),
            forced="rise",
        ),
        Setting(
            "3. three red pieces, forced failures rise", 3, (lama,), colours=("red",), forced="rise"
        ),
        Setting("4. blue and red, six pieces", 6, small, colours=("blue", "red"), guesses=both),
        Setting("4. all ten pieces", 10, (lama,), guesses=both),
    ]


def chapter6_specs(s: Setting, episodes: int, timeout_s: float) -> list[EpisodeSpec]:
    """The episodes of one setting: seeds 0..episodes-1 for each planner and guess."""
    return [
        EpisodeSpec(
            pieces=s.pieces,
            seed=seed,
            planner=planner,
            encoding=default_encoding(planner),
            faults=s.faults,
            feedback_guess=guess,
            params=s.params,
            colours=s.colours,
            one_per_colour=s.one_per_colour,
            timeout_s=timeout_s,
            experiment=s.experiment,
            forced_failures=s.forced,
        )
        for planner in s.planners
        for guess in s.guesses
        for seed in range(episodes)
    ]


# ----------------------------------------------------------------------------- ten pieces

TEN_PIECE_PLANNERS = ("fast-downward", "tamp-htn")
TEN_PIECE_FAULTS = FaultConfig(wrong_answer_rate=0.05, pose_failures=True)


def ten_piece_specs(episodes: int, timeout_s: float) -> list[EpisodeSpec]:
    """bench/evaluate_10pieces.py: ten pieces, seeds 0..episodes-1, both planners."""
    return [
        EpisodeSpec(
            pieces=10,
            seed=seed,
            planner=planner,
            encoding=default_encoding(planner),
            faults=TEN_PIECE_FAULTS,
            timeout_s=timeout_s,
            experiment="ten pieces",
        )
        for planner in TEN_PIECE_PLANNERS
        for seed in range(episodes)
    ]
