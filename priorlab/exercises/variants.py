"""A student's own numbers: the variant of each question, and a checker bound to them.

Without a roster every student works the published questions (``variant=None``: the numbers the
notebooks print today). With one (``priorlab course student OUT --roster FILE --secret-file
FILE``), each student's edition carries one number, the *notebook seed*, derived from the
instructor's secret and the student's id (:func:`priorlab.course.variants.notebook_seed`); the
student's notebook binds its checker to it::

    from priorlab.exercises import nb01 as check
    check = check.variant(7315920331587)  # your own numbers: keep this line

and every question then draws its givens from its own variant, :func:`question_variant` of the
seed and the question's id. A checker or givens function of a question ``qK`` (``q3``,
``q3_givens``) takes ``variant`` as a keyword; :class:`Checker` passes the bound one. The grader
derives the same variants from the roster and the folder a submission came from, never from
anything in the notebook, so a changed seed line only makes a student answer someone else's
question.
"""

from __future__ import annotations

import hashlib
import inspect
import re
import types
from typing import Any

import numpy as np

from priorlab.checks import check_integer

__all__ = ["MAX_SEED", "question_variant", "variant_rng", "takes_variant", "Checker", "bind"]

#: Notebook seeds lie in ``0..MAX_SEED`` (56 bits: a short number to read in a notebook).
MAX_SEED = 2**56 - 1

_QUESTION = re.compile(r"^(q\d+)(_.*)?$")


def question_variant(seed: int | None, question: str) -> int | None:
    """The variant of ``question`` (``"q3"``) in the notebook whose seed is ``seed``.

    Args:
        seed: The notebook seed, or ``None`` (the published questions).
        question: The question's id.

    Returns:
        An integer in ``0..MAX_SEED``, or ``None`` when ``seed`` is ``None``.

    Raises:
        ValueError: If ``seed`` is not an integer in ``0..MAX_SEED``.
    """
    if seed is None:
        return None
    seed = check_integer("seed", seed, 0, MAX_SEED + 1)
    digest = hashlib.sha256(f"priorlab-variant:{seed}:{question}".encode()).digest()
    return int.from_bytes(digest[:7], "big")


def variant_rng(variant: int) -> np.random.Generator:
    """The generator a question draws its givens from, for one variant."""
    return np.random.default_rng(np.random.SeedSequence([0x5EED, int(variant)]))


def takes_variant(fn: Any) -> bool:
    """Whether the function ``fn`` takes a ``variant`` keyword (it has variants)."""
    try:
        return "variant" in inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return False


class Checker:
    """A notebook's checker module bound to one notebook seed (see the module docstring).

    Every attribute is the module's; a function of question ``qK`` that takes ``variant``
    (``qK``, ``qK_givens``, ``qK_...``) gets ``variant=question_variant(seed, "qK")``.

    Args:
        module: The checker module (``priorlab.exercises.nb01``).
        seed: The notebook seed.

    Raises:
        ValueError: If ``seed`` is not an integer in ``0..MAX_SEED``.
    """

    def __init__(self, module: types.ModuleType, seed: int) -> None:
        self._module = module
        self.seed = check_integer("seed", seed, 0, MAX_SEED + 1)

    def __getattr__(self, name: str) -> Any:
        value = getattr(self._module, name)
        match = _QUESTION.match(name)
        if match and callable(value) and takes_variant(value):
            variant = question_variant(self.seed, match.group(1))

            def bound(*args: Any, **kwargs: Any) -> Any:
                kwargs.setdefault("variant", variant)
                return value(*args, **kwargs)

            bound.__doc__ = value.__doc__
            bound.__name__ = name
            return bound
        return value

    def reveal(self, question: str, *context: Any) -> bool:
        """The experiment of prediction ``question`` has run: its verdict, with my numbers.

        See :func:`priorlab.exercises.questions.reveal`.
        """
        from priorlab.exercises.questions import reveal

        return reveal(
            self._module, question, *context, variant=question_variant(self.seed, question)
        )

    def __dir__(self) -> list[str]:
        return sorted(set(dir(self._module)) | {"seed"})

    def __repr__(self) -> str:
        return f"<checker {self._module.__name__} for seed {self.seed}>"


def bind(module: types.ModuleType) -> Any:
    """The ``variant(seed)`` function of a checker module: ``nb01.variant(seed)``."""

    def variant(seed: int) -> Checker:
        """This notebook's checker with your own numbers (the line your edition starts with).

        Args:
            seed: Your notebook seed (from your edition).

        Returns:
            The checker, every question's givens and checks drawn from your seed.
        """
        return Checker(module, seed)

    return variant
