"""Questions 5 and 6 of notebook 06: a plain-function skill on Gymnasium's CliffWalking.

* :func:`q5`: a plain-function CliffWalking skill that takes the 13-step path along the cliff
  (run in Gymnasium's own environment); the same for everyone;
* :func:`q6`: predict, then run: which skill, mixed 1:1 with fixed weights, gives the better
  first 10 CliffWalking episodes: the safe 17-step path or the 13-step edge path. The check cell
  records the prediction; the run's cell reveals the verdict (``check.reveal("q6",
  cliff_seeds)``), recomputed with
  :func:`~priorlab.experiments.ablations.cliff_walking_comparison` in the stated setting (4 runs
  per agent), with the notebook's safe path and the edge path derived inside the computation
  (:func:`_early_returns`).

**No answer one call away** (issue 22): no function here returns a skill that answers question
5. The edge path q6 needs is CliffWalking's optimal policy, computed with
:meth:`~priorlab.mdp.FiniteMDP.from_gymnasium` and :func:`~priorlab.mdp.value_iteration`, its
ties broken toward DOWN (so that it keeps to the cliff's edge), and it never leaves
:func:`_early_returns`, which returns mean returns.

:func:`edge_path_note` prints a note where the student's ``edge_path`` is not yet the edge path,
so that the notebook's runs labelled "edge" are not mistaken for the reference's.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import gymnasium
import numpy as np

from priorlab.exercises.answers import (
    choice,
    describe,
    never_raises,
    not_yet,
    say,
    verdict,
    whole_number,
)
from priorlab.exercises.data import Probe
from priorlab.exercises.questions import graded
from priorlab.experiments import ablations as ab
from priorlab.mdp import FiniteMDP, greedy_policy, value_iteration

#: The two CliffWalking skills of question 6.
CLIFF_SKILLS = ("safe", "edge")
#: The runs per agent of question 6's stated setting (the notebook's ``cliff_seeds``).
CLIFF_SEEDS = 4
#: CliffWalking: columns per row, and the start state (the agent is never below its row).
_COLS, _START = 12, 36
_UP, _RIGHT, _DOWN = 0, 1, 2


def cliff_probe(rng: np.random.Generator, variant: int | None = None) -> Probe:
    """The observations question 5 asks the skill: all 48 cells of CliffWalking.

    Args:
        rng: Unused (every state is asked); a probe's signature.
        variant: Unused (the states are the same for every variant).

    Returns:
        The probe.
    """
    return Probe(tuple(range(4 * _COLS)), 1.0, 10.0)


def _safe_path(obs: int) -> int:
    """The notebook's safe CliffWalking skill: up to the top row, right, down the last column."""
    row, col = divmod(int(obs), _COLS)
    if col == _COLS - 1:
        return _DOWN
    return _UP if row > 0 else _RIGHT


@lru_cache(maxsize=2)
def _early_returns(seeds: int, episodes: int = 10) -> dict[str, float]:
    """Mean return of the fixed 1:1 agent over the first ``episodes`` episodes, per skill.

    The fixed agent of :func:`~priorlab.experiments.ablations.cliff_walking_comparison` with
    its defaults (seed ``k`` uses ``default_rng(k)``), run for ``episodes`` episodes only: its
    first episodes are exactly those of the notebook's longer runs with the same seeds. The
    skills: the notebook's safe path, and the edge path, CliffWalking's optimal policy with
    its ties broken toward DOWN (in rows 0-1 down and right are equally short; down keeps to
    the edge): up from the start, right along the cliff, down into G.
    """
    model = FiniteMDP.from_gymnasium(gymnasium.make("CliffWalking-v1"), 1.0)
    greedy = greedy_policy(value_iteration(model).q)
    edge = np.where(greedy.ties[:, _DOWN], _DOWN, greedy.actions)
    out = {}
    for name, fn in (("safe", _safe_path), ("edge", lambda obs: int(edge[int(obs)]))):
        frame = ab.cliff_walking_comparison(
            fn, episodes=episodes, seeds=seeds, agents=("fixed 1:1",)
        )
        out[name] = float(frame["return"].mean())
    return out


def _edge_verdict(skill: Any) -> tuple[bool, str]:
    """Whether ``skill`` is a 13-step edge path (see :func:`q5`), and the verdict to print."""
    if not callable(skill):
        return False, f"Not yet: give a function obs -> action, not {describe(skill)}."
    for obs in range(_START + 1):
        try:
            a = skill(obs)
        except Exception as error:  # noqa: BLE001 -- the student's code may raise anything
            return False, f"Not yet: your function raised {type(error).__name__} in state {obs}."
        action = whole_number(a)
        if action is None or not 0 <= action <= 3:
            return False, f"Not yet: in state {obs} it returned {describe(a)}, not an action 0-3."
    env = gymnasium.make("CliffWalking-v1")
    obs, _ = env.reset(seed=0)
    for step in range(1, 101):
        obs, reward, terminated, _, _ = env.step(int(whole_number(skill(int(obs)))))
        if reward <= -100:
            fall = f"Not yet: followed from the start, it falls off the cliff at step {step}."
            return False, fall
        if terminated:
            if step == 13:
                right = "Correct! 13 steps to G along the cliff edge, no fall: the optimal path."
                return True, right
            extra = " (the safe path)" if step == 17 else ""
            return False, (
                f"Not yet: it reaches G in {step} steps{extra}; the shortest path takes 13."
            )
    return False, "Not yet: followed from the start, it does not reach G within 100 steps."


@graded(probes={0: cliff_probe})
@never_raises()
def q5(skill: Any) -> bool:
    """Question 5: a CliffWalking skill (a function) that takes the 13-step path along the cliff.

    It must return an action 0-3 in every state the agent can be in (not the cliff, not G), and
    followed from the start in Gymnasium's CliffWalking-v1 it must reach G in 13 steps without
    falling.

    Args:
        skill: The function ``obs -> action``.

    Returns:
        Whether the skill is right.
    """
    ok, verdict = _edge_verdict(skill)
    say(verdict)
    return ok


def edge_path_note(skill: Any) -> bool:
    """Print a note unless ``skill`` is the 13-step edge path of question 5; never raises.

    The notebook runs the student's ``edge_path`` and labels its rows "edge"; with the stub
    (the safe path) or a wrong function those rows are not the edge path's, and the text after
    question 6 describes the reference edge path's runs.

    Args:
        skill: The student's ``edge_path`` (anything).

    Returns:
        Whether ``skill`` is the edge path (nothing is printed then).
    """
    try:
        ok = _edge_verdict(skill)[0]
    except Exception:  # noqa: BLE001 -- a note never raises
        ok = False
    if not ok:
        say(
            "Note: your edge_path is not yet the 13-step edge path (question 5), so the rows "
            'and the figure labelled "edge" below show the runs of your function, and the '
            "text after question 6 describes those of the edge path."
        )
    return ok


def _is_cliff_skill(answer: Any) -> bool:
    """Whether ``answer`` is a prediction of question 6 by its form: ``"safe"`` or ``"edge"``."""
    return choice(answer, CLIFF_SKILLS) is not None


@graded(prediction=_is_cliff_skill)
@never_raises()
def q6(answer: Any, seeds: Any = None, seed: Any = None, variant: int | None = None) -> bool:
    """Question 6 (predict, then run): the skill that gives the fixed mixture the better start.

    Graded against the mean return of the first 10 learning episodes of the fixed 1:1 agent of
    :func:`~priorlab.experiments.ablations.cliff_walking_comparison` with each skill, in the
    stated setting (:data:`CLIFF_SEEDS` runs) and with the checker's own safe and edge paths
    (not the student's ``edge_path``, which may not be right yet; see :func:`_early_returns`).

    Args:
        answer: ``"safe"`` or ``"edge"``.
        seeds: The notebook's ``cliff_seeds`` (only for a note when it is not the stated
            :data:`CLIFF_SEEDS`: the question is about the stated setting); ``None``: not
            passed.
        seed: The notebook's ``seed`` (only for a note when it is not the stated 0, the seed
            the stated runs start from); ``None``: not passed.
        variant: The question's variant (the prediction is the same for every variant; the
            keyword keeps a bound checker's record and reveal of it in step).

    Returns:
        Whether the prediction is right.
    """
    text = choice(answer, CLIFF_SKILLS)
    if text is None:
        return not_yet(f"answer 'safe' or 'edge', not {describe(answer)}.")
    if seeds is not None and (isinstance(seeds, bool) or whole_number(seeds) != CLIFF_SEEDS):
        say(
            f"Note: your cliff_seeds ({describe(seeds)}) is not the notebook's stated "
            f"{CLIFF_SEEDS}; question 6 is about {CLIFF_SEEDS} runs per agent, so it is "
            "checked with those."
        )
    if seed is not None and (isinstance(seed, bool) or whole_number(seed) != 0):
        say(
            f"Note: your seed ({describe(seed)}) is not the notebook's stated 0; question 6 is "
            "about the runs from seed 0, so it is checked with those, and the numbers below are "
            "theirs, not your run's."
        )
    means = _early_returns(CLIFF_SEEDS)
    best = max(CLIFF_SKILLS, key=lambda k: means[k])
    shown = ", ".join(f"{k} {means[k]:.1f}" for k in CLIFF_SKILLS)
    return verdict(
        text == best,
        f"Recomputed in the stated setting with the reference safe and edge paths (fixed 1:1, "
        f"{CLIFF_SEEDS} seeds: 0 to {CLIFF_SEEDS - 1}), mean return of the first 10 episodes: "
        f"{shown}.",
        "compare the fixed 1:1 rows of the two skills in the first 10 episodes. Think of what "
        "half the choices coming from a learner that knows nothing does on each path.",
    )
