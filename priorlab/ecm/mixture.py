"""ECM 2: the weighted mixture of action distributions (Sec. 4.2.1).

``p_ECM(.|s) = (sum_j w_j p_j(.|s)) / (sum_j w_j)`` with ``w_j >= 0`` and ``j = 0`` the learner's
own distribution at time ``t``. Actions are selected from it by one of the paper's two rules.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence

import numpy as np

from priorlab.checks import check_integer, check_real, check_real_array
from priorlab.ecm.base import ECM, check_step, mixture_distribution, no_table
from priorlab.learners.tabular import epsilon_greedy_distribution
from priorlab.sampling import categorical, check_rng, uniform_argmax

__all__ = [
    "Mixture",
    "mixture_choose",
    "check_weights",
    "check_rule",
    "select_action",
    "select_by_rule",
    "selection_probabilities",
    "SELECTION_RULES",
    "RULE_SAMPLE",
    "RULE_EPSILON_GREEDY",
]

#: The paper's two selection rules (Sec. 4.2.1), by name; a rule's code is its index here.
SELECTION_RULES = ("sample", "epsilon_greedy")
#: Code of the rule that samples the action from ``p_ECM``.
RULE_SAMPLE = 0
#: Code of the epsilon-greedy rule on ``p_ECM``.
RULE_EPSILON_GREEDY = 1


def check_weights(
    weights: Sequence[float] | np.ndarray, n_sources: int | None = None
) -> np.ndarray:
    """Check mixture weights at the door.

    ``p_ECM = w^T p / sum_j w_j`` depends only on the ratios ``w_j / sum_j w_j``, so weights
    that are all huge or all tiny are refused rather than rounded: their sum (added in the
    order :func:`~priorlab.ecm.base.mixture_distribution` adds it) must be a finite, positive,
    normal float (from about ``2.2e-308`` to ``1.8e308``). Rescaling the weights (e.g.
    dividing them by the largest) gives the same ``p_ECM`` and passes. A weight negligible next
    to the others (``1e-300`` beside ``1``) is allowed: its share merely rounds away.

    Args:
        weights: Candidate weights ``w_0..w_N``: real numbers, not bools.
        n_sources: Expected number of weights, if known.

    Returns:
        The weights as a float array.

    Raises:
        ValueError: If a weight is not a real number, negative or not finite, all are zero,
            their sum overflows or is not a normal float, or the length is wrong.
    """
    w = check_real_array("weights", weights)
    if w.ndim != 1 or w.size == 0:
        raise ValueError(f"weights must be a 1-D sequence w_0..w_N; got shape {w.shape}")
    if n_sources is not None and w.size != n_sources:
        raise ValueError(
            f"expected {n_sources} weights (the learner's, then one per skill); got {w.size}"
        )
    if not np.all(np.isfinite(w)):
        raise ValueError(f"weights must be finite; got {w.tolist()}")
    if np.any(w < 0):
        raise ValueError(f"weights must be >= 0 (Sec. 4.2.1); got {w.tolist()}")
    if not np.any(w > 0):
        raise ValueError("weights must not all be zero: p_ECM would be 0/0")
    total = 0.0
    for x in w.tolist():
        total += x
    if not total < math.inf:
        raise ValueError(
            f"the weights' sum overflows to {total}; p_ECM depends only on the ratios "
            f"w_j / sum w, so rescale the weights (e.g. divide them by the largest); "
            f"got {w.tolist()}"
        )
    if total < sys.float_info.min:
        raise ValueError(
            f"the weights' sum {total!r} is below the smallest normal float "
            f"({sys.float_info.min:.3g}); p_ECM depends only on the ratios w_j / sum w, so "
            f"rescale the weights (e.g. divide them by the largest); got {w.tolist()}"
        )
    return w


def check_rule(rule: str, epsilon: float) -> float:
    """Check a selection rule and its epsilon at the door.

    Args:
        rule: One of :data:`SELECTION_RULES`.
        epsilon: Epsilon of the epsilon-greedy rule, a real number in ``[0, 1]``.

    Returns:
        ``epsilon`` as a float.

    Raises:
        ValueError: If the rule is unknown or ``epsilon`` is not a real number in ``[0, 1]``.
    """
    if not isinstance(rule, str) or rule not in SELECTION_RULES:
        raise ValueError(f"rule must be one of {SELECTION_RULES}; got {rule!r}")
    return check_real("epsilon", epsilon, 0.0, 1.0)


def select_action(rng: np.random.Generator, p: np.ndarray, rule: int, epsilon: float) -> int:
    """The paper's two selection rules on a distribution ``p``, by code (Sec. 4.2.1).

    :data:`RULE_SAMPLE` draws from ``p`` (one draw); :data:`RULE_EPSILON_GREEDY` takes, w.p.
    ``epsilon``, a uniform action (two draws), otherwise the greedy action of ``p`` (ties by one
    draw), which makes the greedy action's probability the paper's ``(N - epsilon (N - 1)) / N``
    for ``N`` actions. The one place of these rules: :func:`select_by_rule` names them, and the
    compiled loops run this very function (:func:`priorlab.jit.compiled`).

    Args:
        rng: Random generator.
        p: A distribution over the actions.
        rule: :data:`RULE_SAMPLE` or :data:`RULE_EPSILON_GREEDY`.
        epsilon: Epsilon of the epsilon-greedy rule.

    Returns:
        The action index.
    """
    if rule == RULE_SAMPLE:
        return categorical(rng, p)
    if rng.random() < epsilon:
        return int(rng.random() * p.shape[0])
    return uniform_argmax(rng, p)


def select_by_rule(rng: np.random.Generator, p: np.ndarray, rule: str, epsilon: float) -> int:
    """The selection rule named ``rule`` on a distribution ``p``: :func:`select_action`.

    :meth:`Mixture.select` and the other ECMs call it, after checking their ``rng`` at their
    own door; ``rng`` is not checked here (anything with a ``random()`` method draws).

    Args:
        rng: Random generator.
        p: A distribution over the actions.
        rule: ``"sample"`` or ``"epsilon_greedy"``.
        epsilon: Epsilon of the epsilon-greedy rule.

    Returns:
        The action index.

    Raises:
        ValueError: If ``rule`` is not one of :data:`SELECTION_RULES`.
    """
    if rule == "sample":
        return select_action(rng, p, RULE_SAMPLE, epsilon)
    if rule == "epsilon_greedy":
        return select_action(rng, p, RULE_EPSILON_GREEDY, epsilon)
    raise ValueError(f"rule must be one of {SELECTION_RULES}; got {rule!r}")


def selection_probabilities(p: np.ndarray, rule: str, epsilon: float) -> np.ndarray:
    """The probability of each action under :func:`select_by_rule` (Sec. 4.2.1), exactly.

    ``"sample"``: ``p`` itself. ``"epsilon_greedy"`` with ``N`` actions: the greedy action gets
    ``(N - epsilon (N - 1)) / N`` and every other action ``epsilon / N`` (the paper's formula);
    tied greedy actions share the greedy part equally, as :func:`select_by_rule` breaks ties.
    That is the epsilon-greedy distribution of ``p``'s values,
    :func:`priorlab.learners.tabular.epsilon_greedy_distribution`.

    Args:
        p: A distribution over the actions (``p_ECM``).
        rule: ``"sample"`` or ``"epsilon_greedy"``.
        epsilon: Epsilon of the epsilon-greedy rule, in ``[0, 1]``.

    Returns:
        The probabilities, shape ``(N,)``.

    Raises:
        ValueError: If the rule is unknown, ``epsilon`` lies outside ``[0, 1]`` or ``p`` is
            not a 1-D array of finite numbers.
    """
    q = np.asarray(p, dtype=float)
    if q.ndim != 1 or q.size == 0 or not np.all(np.isfinite(q)):
        raise ValueError(f"p must be a 1-D array of finite numbers; got {p!r}")
    epsilon = check_rule(rule, epsilon)
    if rule == "sample":
        return q.copy()
    return epsilon_greedy_distribution(q, epsilon)


def mixture_choose(
    gen: np.random.Generator,
    s: int,
    q_row: np.ndarray,
    p_sources: np.ndarray,
    params: np.ndarray,
    table: np.ndarray,
    rule: int,
    epsilon: float,
    p_ecm: np.ndarray,
) -> int:
    """The compiled form's step of :class:`Mixture`: ``p_ECM`` from weights ``params``, the rule.

    The paper's formula and rule, :func:`~priorlab.ecm.base.mixture_distribution` and
    :func:`select_action`, in the order :meth:`Mixture.select` applies them.

    The arguments are the hooks' own (:attr:`priorlab.ecm.base.ECM.kernel_choose`).

    Returns:
        The action.
    """
    mixture_distribution(params, p_sources, p_ecm)
    return select_action(gen, p_ecm, rule, epsilon)


class Mixture(ECM):
    """The paper's mixing ECM (Sec. 4.2.1).

    Args:
        weights: ``w_0..w_N``, ``w_0`` on the learner's own distribution. Either a sequence, or a
            schedule: a function of the learning step ``t`` returning the weights at ``t``
            (checked on every call). The paper uses fixed weights.
        rule: ``"sample"`` draws the action from ``p_ECM``; ``"epsilon_greedy"`` takes the
            greedy action of ``p_ECM`` (ties uniformly) with probability
            ``(N - epsilon (N - 1)) / N`` and another action uniformly otherwise, ``N`` being the
            number of actions (implemented as: w.p. ``epsilon`` a uniform action over all ``N``).
        epsilon: Exploration rate of the ``epsilon_greedy`` rule, in ``[0, 1]``.
        n_sources: Number of sources; required with a schedule, checked against fixed weights.

    Raises:
        ValueError: If the weights are bad (see :func:`check_weights`), the rule is unknown, or
            ``epsilon`` is outside ``[0, 1]``.
    """

    def __init__(
        self,
        weights: Sequence[float] | np.ndarray | Callable[[int], Sequence[float]],
        rule: str = "sample",
        epsilon: float = 0.1,
        n_sources: int | None = None,
    ) -> None:
        epsilon = check_rule(rule, epsilon)
        if callable(weights):
            if n_sources is None:
                raise ValueError("a weight schedule needs n_sources")
            self._schedule = weights
            self._weights = None
            self.n_sources = check_integer("n_sources", n_sources, low=1)
            check_weights(weights(0), self.n_sources)
        else:
            if n_sources is not None:
                n_sources = check_integer("n_sources", n_sources, low=1)
            self._schedule = None
            self._weights = check_weights(weights, n_sources)
            self.n_sources = self._weights.size
        self.rule = rule
        self.epsilon = epsilon

    @property
    def weights(self) -> np.ndarray | None:
        """The fixed weights, or ``None`` for a schedule."""
        return self._weights

    def weights_at(self, t: int) -> np.ndarray:
        """Weights at learning step ``t``.

        Args:
            t: Learning step, an integer in ``[0, MAX_STEP)`` (:func:`~.base.check_step`).

        Returns:
            The weights, checked by :func:`check_weights` (a schedule's on every call).

        Raises:
            ValueError: If ``t`` is not a learning step or a schedule's weights are bad.
        """
        t = check_step(t)
        if self._schedule is None:
            return self._weights
        return check_weights(self._schedule(t), self.n_sources)

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Select the executed action by this mixture's rule.

        Args:
            rng: Random generator.
            p_sources: Shape ``(n_sources, n_actions)``.
            t: Learning step.
            check: Check ``p_sources`` first (see :meth:`ECM.distribution`).

        Returns:
            The action index.

        Raises:
            ValueError: If ``rng`` is not a ``np.random.Generator``, or as
                :meth:`ECM.distribution`.
        """
        check_rng(rng)
        return select_by_rule(rng, self.distribution(p_sources, t, check), self.rule, self.epsilon)

    kernel_choose = staticmethod(mixture_choose)

    def kernel_arrays(self, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
        """``(weights, no table)`` for :func:`mixture_choose`.

        Raises:
            ValueError: For a weight schedule, which has no compiled form.
        """
        if self._weights is None:
            raise ValueError("a Mixture with a weight schedule has no compiled form")
        return np.array(self._weights, dtype=float), no_table()

    def __repr__(self) -> str:
        w = "schedule" if self._schedule is not None else self._weights.tolist()
        return f"Mixture(weights={w}, rule={self.rule!r}, epsilon={self.epsilon})"
