"""Checker of notebook 05's question 7 (beyond one map: the family of random maps).

* ``q7``: predict, then run: is the median TRA/SBA ratio over the family's 25x25 maps
  ``"larger"`` or ``"smaller"`` than over its 10x10 maps (the paper's "greater as the state
  space size was increased")?

The family is the notebook's: :data:`FAMILY` (a few maps per size and a few runs, so that the
whole notebook runs in well under a minute), base seed :data:`FAMILY_SEED` and the notebook's
``config``. The checker reruns it with the library through its memo
(:func:`~priorlab.experiments.mapfamily.run_family_cached`), so the notebook and the check run
the family once, and recomputes each size's median of the per-map ratios
(:func:`~priorlab.experiments.mapfamily.per_map`). The answer is read as
:func:`~priorlab.exercises.answers.choice` reads it: spaces around it and case are ignored
(``"LARGER "`` reads as ``"larger"``); anything else gets a hint. Like every checker of the
course it prints one verdict, ``Correct! ...`` or ``Not yet: ...``, returns ``True`` or
``False``, and never raises.
"""

from __future__ import annotations

from typing import Any

from priorlab.exercises.answers import choice, describe, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mapfamily as mf

__all__ = ["FAMILY", "FAMILY_SEED", "family_medians", "q7"]

#: The notebook's family: 10 random maps per size (the paper's counts), 3 runs per agent per
#: map. The full study (``priorlab reproduce mapfamily``) has 30 maps and 10 runs; this one
#: runs in a few seconds on two cores.
FAMILY = mf.FamilyConfig(maps=10, runs=3)
#: Base seed of the notebook's family (the ``seed=0`` of every library call of the notebook).
FAMILY_SEED = 0

_ANSWERS = ("larger", "smaller")


def family_medians(config: gw.GridConfig) -> dict[str, float]:
    """The median over maps of the per-map TRA/SBA ratio, per size, of the notebook's family.

    Args:
        config: The grid-world settings (the notebook's ``config``).

    Returns:
        ``{size: median ratio}`` for the sizes of :data:`FAMILY`.

    Raises:
        ValueError: If the runner refuses ``config`` (the checker turns this into a hint).
    """
    runs, _ = mf.run_family_cached(FAMILY, config, FAMILY_SEED)
    table = mf.per_map(runs)
    medians = table.groupby("size", sort=False)["ratio"].median()
    return {size: float(medians[size]) for size in FAMILY.sizes}


@graded()
def q7(answer: Any, config: Any = None) -> bool:
    """Question 7 (predict, then run): the family's 25x25 median ratio against its 10x10 one.

    The truth is ``"larger"`` if the median ratio over the 25x25 maps exceeds the one over the
    10x10 maps, else ``"smaller"`` (a tie would not be the paper's "greater").

    Args:
        answer: ``"larger"`` or ``"smaller"`` (case and surrounding spaces ignored).
        config: The notebook's ``GridConfig``; default ``GridConfig()``.

    Returns:
        Whether the prediction is right.
    """
    config = gw.GridConfig() if config is None else config
    if not isinstance(config, gw.GridConfig):
        return not_yet("pass the notebook's `config` (a GridConfig) as the second argument.")
    text = choice(answer, _ANSWERS)
    if text is None:
        shown = "None (replace the None in the answer cell)" if answer is None else describe(answer)
        return not_yet(f'predict "larger" or "smaller", not {shown}.')
    try:
        medians = family_medians(config)
    except Exception as err:  # a config the runner refuses: say so, never raise
        return not_yet(f"the library could not run the family with this config ({err}).")
    small, large = medians["10x10"], medians["25x25"]
    truth = "larger" if large > small else "smaller"
    if text == truth:
        say(
            f"Correct! Over the family's {FAMILY.maps} maps per size ({FAMILY.runs} runs per "
            f"agent per map), the median TRA/SBA ratio is {large:.1f} at 25x25 against "
            f"{small:.1f} at 10x10: {truth}."
        )
        return True
    return not_yet(
        f"the family's 25x25 median ratio is not {text} than its 10x10 one. Run the family "
        "below and compare the two medians; then ask whether one hand-drawn map per size "
        "(notebook 04) says what a typical map does."
    )
