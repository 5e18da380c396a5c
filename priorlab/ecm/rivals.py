"""Methods that came after the paper, as ECMs on the same sources (for the ablations, Sec. 6).

Each is a small rule for choosing the executed action from the learner's own distribution
``p_0`` (source 0) and prior-knowledge skills (sources 1..N), so it plugs into the same agent and
experiment as the paper's :class:`~priorlab.ecm.Mixture`:

* :class:`PolicyReuse` -- probabilistic policy reuse, pi-reuse (Fernandez & Veloso 2006);
* :class:`RollIn` -- a JumpStart-style roll-in curriculum (Uchendu et al. 2022);
* :class:`ProductMixture` -- multiplicative policy shaping (Griffith et al. 2013).

Two more rivals change the learner rather than the ECM and live in
:mod:`priorlab.experiments.ablations`: Q-table initialisation from a skill
(:func:`~priorlab.experiments.ablations.q_init_from_skill`) and reward shaping
(:func:`~priorlab.experiments.ablations.shaping_reward`).

The episodic rules (:class:`PolicyReuse`, :class:`RollIn`) need to know where an episode starts:
an agent loop calls :meth:`EpisodicECM.begin_episode` at each episode's first step. Every random
choice is one ``rng.random()`` draw (see :mod:`priorlab.sampling`) so the compiled forms in
the compiled loop (:func:`priorlab.experiments.gridworld.kernel.kernel_for`) reproduces them
bit for bit: each rule's state is one array and its step one function (``reuse_begin``,
``reuse_choose``, ...), which the readable class calls and the compiled loop compiles.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from priorlab.ecm.base import ECM, check_source_distributions, mixture_distribution, no_table
from priorlab.ecm.mixture import (
    SELECTION_RULES,
    check_rule,
    check_weights,
    select_action,
    select_by_rule,
)
from priorlab.sampling import categorical

__all__ = [
    "EpisodicECM",
    "PolicyReuse",
    "RollIn",
    "ProductMixture",
    "product_distribution",
    "roll_in_steps",
    "select_by_rule",
    "guide_or_learner",
    "reuse_begin",
    "reuse_choose",
    "roll_in_begin",
    "roll_in_choose",
    "product_choose",
]


def roll_in_steps(h0: int, anneal_steps: int, t: int) -> int:
    """Guide steps of a roll-in episode beginning at learning step ``t``.

    ``h = (h0 * max(0, anneal_steps - t)) // anneal_steps`` (integer arithmetic): ``h0`` at
    ``t = 0``, shrinking linearly to 0 at ``anneal_steps`` (see :class:`RollIn`).

    Args:
        h0: Guide steps in the first episode, ``>= 0``.
        anneal_steps: Learning steps over which ``h`` shrinks to 0, ``>= 1``.
        t: Learning step at which the episode begins.

    Returns:
        The episode's guide steps ``h``.
    """
    return (h0 * max(0, anneal_steps - t)) // anneal_steps


def product_distribution(
    weights: np.ndarray, p_sources: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray | None:
    """``p(a) ∝ prod_j p_j(a)^{w_j}``, normalised; ``p_0`` if the product vanishes everywhere.

    The combination of :class:`ProductMixture` (Griffith et al. 2013); a source with ``w_j = 0``
    is left out. ``math.pow`` is the C library's, as in the compiled form.

    Args:
        weights: Exponents ``w_0..w_N``.
        p_sources: Shape ``(N + 1, A)``; row ``j`` is ``p_j(.|s)``.
        out: Array of shape ``(A,)`` to write into, in place (as a compiled loop does, so that
            nothing is allocated or returned); ``None`` for a new array.

    Returns:
        The combined distribution, shape ``(A,)``; ``None`` when written into ``out``.
    """
    n_actions = p_sources.shape[1]
    p = np.empty(n_actions) if out is None else out
    for a in range(n_actions):
        p[a] = 1.0
        for j in range(weights.shape[0]):
            if weights[j] > 0.0:
                p[a] = p[a] * math.pow(p_sources[j, a], weights[j])
    total = 0.0
    for a in range(n_actions):
        total += p[a]
    for a in range(n_actions):
        p[a] = p_sources[0, a] if total <= 0.0 else p[a] / total
    if out is None:
        return p
    return None


def guide_or_learner(
    gen: np.random.Generator,
    guide: bool,
    p_sources: np.ndarray,
    params: np.ndarray,
    rule: int,
    epsilon: float,
    p_ecm: np.ndarray,
) -> int:
    """An episodic ECM's step: the guide samples its mixture, or the learner's rule on ``p_0``.

    The guide is the skills' mixture with weights ``params[4:]`` (``w_1..w_N``); the step is
    counted in ``params[3]`` (``h``, the steps since the episode began).

    Returns:
        The action.
    """
    if guide:
        mixture_distribution(params[4:], p_sources[1:], p_ecm)
        a = categorical(gen, p_ecm)
    else:
        a = select_action(gen, p_sources[0], rule, epsilon)
    params[3] += 1.0
    return a


def reuse_begin(params: np.ndarray, table: np.ndarray, t: int) -> None:
    """pi-reuse at an episode's first step: ``psi_h = psi``, ``h = 0``.

    ``params`` is ``[psi, upsilon, psi_h, h, w_1..w_N]`` (:class:`PolicyReuse`).
    """
    params[2] = params[0]
    params[3] = 0.0


def reuse_choose(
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
    """pi-reuse's step: reuse the skills w.p. ``psi_h`` (one draw), then ``psi_h *= upsilon``.

    So ``psi_h = psi upsilon^h`` at the ``h``-th step of an episode (Fernandez & Veloso 2006).

    Returns:
        The action.
    """
    a = guide_or_learner(gen, gen.random() < params[2], p_sources, params, rule, epsilon, p_ecm)
    params[2] = params[2] * params[1]
    return a


def roll_in_begin(params: np.ndarray, table: np.ndarray, t: int) -> None:
    """A roll-in episode beginning at learning step ``t``: its guide steps, ``h = 0``.

    ``params`` is ``[h0, anneal_steps, horizon, h, w_1..w_N]`` (:class:`RollIn`).
    """
    params[2] = roll_in_steps(int(params[0]), int(params[1]), t)
    params[3] = 0.0


def roll_in_choose(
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
    """A roll-in step: the guide during the episode's first ``horizon`` steps, then the learner.

    Returns:
        The action.
    """
    return guide_or_learner(gen, params[3] < params[2], p_sources, params, rule, epsilon, p_ecm)


def product_choose(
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
    """Policy shaping's step: :func:`product_distribution` with exponents ``params``, the rule.

    Returns:
        The action.
    """
    product_distribution(params, p_sources, p_ecm)
    return select_action(gen, p_ecm, rule, epsilon)


class EpisodicECM(ECM):
    """An ECM that hands each step either to a guide (the skills) or to the learner.

    Which one acts may depend on the step within the episode. Its state lives in one array
    (``[a, b, c, h, w_1..w_N]``: two settings, one running value, the step ``h`` and the guide's
    weights) that the readable methods and the compiled form share, through the same hooks
    (:func:`guide_or_learner` and each subclass's begin and choose functions).

    Args:
        skill_weights: Weights ``w_1..w_N`` of the skills in the guide policy (their mixture).
        rule: The learner's selection rule on its own ``p_0``.
        epsilon: Epsilon of the ``"epsilon_greedy"`` rule.

    Attributes:
        h: Actions selected since the episode began.
        episode_start: Learning step ``t`` at which the current episode began.

    Raises:
        ValueError: For bad weights or a bad rule.
    """

    episode_start: int = 0

    def __init__(self, skill_weights: Sequence[float] | np.ndarray, rule: str, epsilon: float):
        self.skill_weights = check_weights(skill_weights)
        self.n_sources = 1 + self.skill_weights.size
        self.rule = rule
        self.epsilon = check_rule(rule, epsilon)
        self._rule = SELECTION_RULES.index(rule)  # the rule's code, as the compiled hook takes it
        self._params = np.concatenate((np.zeros(4), self.skill_weights))
        self._table = no_table()

    @property
    def h(self) -> int:
        """Actions selected since the episode began."""
        return int(self._params[3])

    @h.setter
    def h(self, value: int) -> None:
        self._params[3] = float(value)

    def begin_episode(self, t: int) -> None:
        """Start a new episode at learning step ``t``."""
        self.episode_start = int(t)
        type(self).kernel_begin(self._params, self._table, int(t))

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """The guide or the learner acts, as this rule decides (its compiled hook, run here)."""
        p = check_source_distributions(p_sources, self.n_sources) if check else p_sources
        rule = self._rule
        out = np.empty(p.shape[1])
        return type(self).kernel_choose(
            rng, 0, p[0], p, self._params, self._table, rule, self.epsilon, out
        )

    def kernel_arrays(self, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
        """A copy of the state array, and no table."""
        return self._params.copy(), no_table()


class PolicyReuse(EpisodicECM):
    """Probabilistic policy reuse, pi-reuse (Fernandez & Veloso 2006, AAMAS, Table 1).

    At the ``h``-th step of an episode (``h = 0, 1, ...``) the past policy -- here the skills'
    mixture ``sum_j w_j p_j / sum_j w_j`` -- is followed with probability ``psi_h = psi
    upsilon^h``, and otherwise the learner acts by the experiment's selection rule on its own
    ``p_0``. One draw decides which; then the chosen policy draws the action. As a mixture this
    is ``p_ECM = (1 - psi_h) p_0 + psi_h p_skills`` with a weight that decays *within* each
    episode instead of over learning.

    Args:
        skill_weights: Weights ``w_1..w_N`` of the skills in the reused policy.
        psi: Probability of reusing at an episode's first step, in ``[0, 1]`` (default 1.0, the
            value Fernandez & Veloso use).
        upsilon: Decay of ``psi`` per step within an episode, in ``[0, 1]`` (default 0.95, theirs).
        rule: Selection rule for the learner's own steps.
        epsilon: Epsilon of the ``"epsilon_greedy"`` rule.

    Raises:
        ValueError: For bad weights, ``psi`` or ``upsilon`` outside ``[0, 1]``, or a bad rule.
    """

    kernel_begin = staticmethod(reuse_begin)
    kernel_choose = staticmethod(reuse_choose)

    def __init__(
        self,
        skill_weights: Sequence[float] | np.ndarray,
        psi: float = 1.0,
        upsilon: float = 0.95,
        rule: str = "sample",
        epsilon: float = 0.1,
    ) -> None:
        super().__init__(skill_weights, rule, epsilon)
        for name, value in (("psi", psi), ("upsilon", upsilon)):
            if not 0.0 <= float(value) <= 1.0:
                raise ValueError(f"{name} must lie in [0, 1]; got {value}")
        self.psi = float(psi)
        self.upsilon = float(upsilon)
        self._params[:3] = (self.psi, self.upsilon, self.psi)

    @property
    def psi_h(self) -> float:
        """The probability of reusing at the episode's next step."""
        return float(self._params[2])

    @psi_h.setter
    def psi_h(self, value: float) -> None:
        self._params[2] = float(value)

    def weights_at(self, t: int) -> np.ndarray:
        """``(1 - psi_h, psi_h w_1 / sum w, ...)``: the weights of the equivalent mixture."""
        return np.concatenate(
            ([1.0 - self.psi_h], self.psi_h * self.skill_weights / self.skill_weights.sum())
        )


class RollIn(EpisodicECM):
    """A JumpStart-style roll-in curriculum (Uchendu et al. 2022, "Jump-Start RL", ICML).

    A guide policy -- the skills' mixture -- acts for the first ``h`` steps of each episode; the
    learner (the experiment's selection rule on ``p_0``) acts for the rest. ``h`` shrinks as
    learning goes on: an episode beginning at learning step ``t`` gets
    ``h = (h0 * max(0, anneal_steps - t)) // anneal_steps`` guide steps (integer arithmetic), so
    the roll-in shortens linearly to nothing at ``anneal_steps``. JSRL shortens ``h`` when the
    learner's evaluation return passes a threshold; a fixed linear schedule is our simplification
    (it needs no evaluation during learning).

    Args:
        skill_weights: Weights ``w_1..w_N`` of the skills in the guide policy.
        h0: Guide steps in the first episode (>= 0; default 50).
        anneal_steps: Learning steps over which ``h`` shrinks to 0 (>= 1; default 5000).
        rule: Selection rule for the learner's steps.
        epsilon: Epsilon of the ``"epsilon_greedy"`` rule.

    Raises:
        ValueError: For bad weights, ``h0 < 0``, ``anneal_steps < 1`` or a bad rule.
    """

    kernel_begin = staticmethod(roll_in_begin)
    kernel_choose = staticmethod(roll_in_choose)

    def __init__(
        self,
        skill_weights: Sequence[float] | np.ndarray,
        h0: int = 50,
        anneal_steps: int = 5000,
        rule: str = "sample",
        epsilon: float = 0.1,
    ) -> None:
        super().__init__(skill_weights, rule, epsilon)
        if int(h0) < 0:
            raise ValueError(f"h0 must be >= 0; got {h0}")
        if int(anneal_steps) < 1:
            raise ValueError(f"anneal_steps must be >= 1; got {anneal_steps}")
        self.h0 = int(h0)
        self.anneal_steps = int(anneal_steps)
        self._params[:3] = (self.h0, self.anneal_steps, self.h0)

    @property
    def horizon(self) -> int:
        """Guide steps of the current episode."""
        return int(self._params[2])

    def guide_steps(self, t: int) -> int:
        """Guide steps ``h`` of an episode beginning at learning step ``t``."""
        return roll_in_steps(self.h0, self.anneal_steps, int(t))

    def weights_at(self, t: int) -> np.ndarray:
        """One-hot on the guide (skills) during the roll-in, on the learner after it."""
        if self.h < self.horizon:
            return np.concatenate(([0.0], self.skill_weights / self.skill_weights.sum()))
        return np.concatenate(([1.0], np.zeros(self.skill_weights.size)))


class ProductMixture(ECM):
    """Multiplicative policy shaping (Griffith et al. 2013, "Policy Shaping", NeurIPS, Sec. 4).

    Griffith et al. combine the learner's policy with the advice policy by *product*:
    ``p(a) = p_0(a) p_1(a) / sum_a' p_0(a') p_1(a')``, so that an action either source rules out
    is ruled out, where the paper's sum (Sec. 4.2.1) keeps it. With weights it is the normalised
    weighted geometric mixture ``p(a) ∝ prod_j p_j(a)^{w_j}`` (``w_j = 0`` ignores source ``j``).
    When the sources have no action in common (the product is zero everywhere) we fall back on
    the learner's own ``p_0`` (our choice: the learner overrules advice that contradicts it).

    Args:
        weights: Exponents ``w_0..w_N`` (``w_0`` on the learner; default use 1 for every source).
        rule: Selection rule on the combined distribution.
        epsilon: Epsilon of the ``"epsilon_greedy"`` rule.

    Raises:
        ValueError: For bad weights or a bad rule.
    """

    def __init__(
        self, weights: Sequence[float] | np.ndarray, rule: str = "sample", epsilon: float = 0.1
    ) -> None:
        self.weights = check_weights(weights)
        self.n_sources = self.weights.size
        self.rule = rule
        self.epsilon = check_rule(rule, epsilon)

    kernel_choose = staticmethod(product_choose)

    def weights_at(self, t: int) -> np.ndarray:
        """The exponents ``w_j`` (fixed)."""
        return self.weights

    def kernel_arrays(self, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
        """The exponents, and no table (:func:`product_choose`)."""
        return np.array(self.weights, dtype=float), no_table()

    def distribution(self, p_sources: np.ndarray, t: int = 0, check: bool = True) -> np.ndarray:
        """``prod_j p_j^{w_j}``, normalised; ``p_0`` if the product vanishes.

        Args:
            p_sources: Shape ``(n_sources, n_actions)``.
            t: Learning step (unused).
            check: Check ``p_sources`` first.

        Returns:
            The combined distribution.
        """
        p = check_source_distributions(p_sources, self.n_sources) if check else p_sources
        return product_distribution(self.weights, p)

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Select the action from the product distribution by the rule."""
        return select_by_rule(rng, self.distribution(p_sources, t, check), self.rule, self.epsilon)
