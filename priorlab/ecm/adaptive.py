"""An ECM whose weights adapt as the agent learns: the paper's future work (Sec. 6).

The paper asks for weights that "vary over the state space" and that the agent adjusts "as it
learns more about its environment", so that it can "disregard skills that turn out to be poor
selections" (Sec. 6). :class:`AdaptiveMixture` is one answer, built from evidence the agent
already has: its own Q-table.

The rule is multiplicative weights over the sources (Littlestone & Warmuth 1994; Freund &
Schapire 1997), in the linear form of Arora, Hazan & Kale (2012, "The Multiplicative Weights
Update Method", Theory of Computing 8, Sec. 2). Each time the agent is in state ``s``, before it
acts, every source ``j`` (the learner's own ``p_0`` included) is scored under the learner's
current ``Q`` (:func:`source_losses`), with ``E_j(s) = sum_a p_j(a|s) Q(s, a)``:

* its *regret* ``min(1, max(0, max_a Q(s,a) - E_j(s)) / loss_scale)`` -- what following ``j``
  gives up against the learner's own greedy action -- updates a weight that varies over the
  state space, ``l_j(s) <- l_j(s) (1 - eta regret)``: where the learner knows better, the advice
  hands over to it;
* its *worse-than-random* loss ``min(1, max(0, mean_a Q(s,a) - E_j(s)) / loss_scale)`` -- what
  following ``j`` gives up against a uniformly random action -- updates one quality factor per
  source, shared by all states, ``g_j <- g_j (1 - eta_quality worse)``: a source caught giving
  advice worse than no advice anywhere loses weight everywhere, also in the states the learner
  has not yet explored -- which is where advice has its effect.

After each update both ``l(s)`` and ``g`` are divided by their largest entry (``p_ECM`` is
scale-free, so this changes nothing but keeps the weights from underflowing), and the action is
chosen from the paper's mixture ``p_ECM = w^T p / sum_j w_j`` (Sec. 4.2.1) with
``w_j = g_j l_j(s)``. Without ``per_state`` one ``l_j`` is shared by all states.

What it does: while ``Q`` is still flat (every action valued alike) no source is charged and the
prior weights rule, so early exploration is the paper's; a skill that drives into walls
(``Q(s, FWD) = -1`` after one strike) or away from the goal is down-weighted geometrically
everywhere; the greedy ``p_0`` is never charged, so as the learner's ``Q`` sharpens ``p_ECM``
moves toward the learner's own distribution -- the behaviour Sec. 3.2 asks of an ECM.

Only multiplications, divisions and comparisons are used (no ``exp``), so the compiled form in
:mod:`priorlab.experiments.ablations.kernel` reproduces it bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from priorlab.agent import ECMAgent
from priorlab.ecm.base import ECM, check_source_distributions
from priorlab.ecm.mixture import SELECTION_RULES, check_weights, select_by_rule

__all__ = ["AdaptiveMixture", "AdaptiveECMAgent", "source_losses"]


def source_losses(
    q_row: np.ndarray, p_sources: np.ndarray, loss_scale: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Both losses of each source in one state, under the learner's ``Q``, clipped to ``[0, 1]``.

    With ``E_j = sum_a p_j(a|s) Q(s,a)`` (summed over the actions in order, so that a compiled
    form gives the same number):

    * regret ``= min(1, max(0, max_a Q(s,a) - E_j) / loss_scale)``: what following ``j`` gives
      up against the learner's greedy action;
    * worse-than-random ``= min(1, max(0, mean_a Q(s,a) - E_j) / loss_scale)``: what following
      ``j`` gives up against a uniformly random action (0 for any advice at least as good as no
      advice).

    Args:
        q_row: ``Q(s, .)``, shape ``(A,)``.
        p_sources: Shape ``(n_sources, A)``.
        loss_scale: The value counted as a full loss of 1 (default 1, the reward of a strike).

    Returns:
        ``(regret, worse)``, each of shape ``(n_sources,)``.
    """
    n = q_row.shape[0]
    best = float(np.max(q_row))
    mean = 0.0
    for a in range(n):
        mean += q_row[a]
    mean = mean / n
    regret = np.empty(p_sources.shape[0])
    worse = np.empty(p_sources.shape[0])
    for j in range(p_sources.shape[0]):
        expected = 0.0
        for a in range(n):
            expected += p_sources[j, a] * q_row[a]
        regret[j] = min(1.0, max(0.0, (best - expected) / loss_scale))
        worse[j] = min(1.0, max(0.0, (mean - expected) / loss_scale))
    return regret, worse


def _normalise_by_max(w: np.ndarray) -> None:
    top = w.max()
    for j in range(w.shape[0]):
        w[j] = w[j] / top


class AdaptiveMixture(ECM):
    """The mixture ECM with multiplicative-weights adaptation from the learner's Q (Sec. 6).

    Call :meth:`observe` with the current state, ``Q(s, .)`` and the sources' distributions
    before each :meth:`select`; the agent loop of :mod:`priorlab.experiments.ablations` and
    :class:`AdaptiveECMAgent` do. See the module docstring for the rule.

    Args:
        weights: Prior weights ``w_0..w_N`` (``w_0`` on the learner): the weights before any
            evidence, as in :class:`~priorlab.ecm.Mixture`.
        eta: Learning rate of the per-state weights ``l_j(s)`` (regret), in ``(0, 1)``: a full
            loss multiplies the weight by ``1 - eta``. Default 0.2 (our choice).
        eta_quality: Learning rate of the shared quality factors ``g_j`` (worse than random),
            in ``[0, 1)``; 0 switches them off. Default 0.3 (our choice).
        loss_scale: Value counted as a full loss (default 1.0, the size of the paper's rewards).
        per_state: Keep a weight table ``l_j(s)`` (default True), or one weight per source.
        n_states: Number of states (required with ``per_state``).
        rule: Selection rule on ``p_ECM``, as :class:`~priorlab.ecm.Mixture`.
        epsilon: Epsilon of the ``"epsilon_greedy"`` rule.

    Raises:
        ValueError: For bad weights, a learning rate outside its interval, ``loss_scale <= 0``,
            a missing ``n_states``, an unknown rule or ``epsilon`` outside ``[0, 1]``.
    """

    def __init__(
        self,
        weights: Sequence[float] | np.ndarray,
        eta: float = 0.2,
        eta_quality: float = 0.3,
        loss_scale: float = 1.0,
        per_state: bool = True,
        n_states: int | None = None,
        rule: str = "sample",
        epsilon: float = 0.1,
    ) -> None:
        prior = np.array(check_weights(weights), dtype=float)
        eta, eta_quality = float(eta), float(eta_quality)
        if not 0.0 < eta < 1.0:
            raise ValueError(f"eta must lie in (0, 1); got {eta}")
        if not 0.0 <= eta_quality < 1.0:
            raise ValueError(f"eta_quality must lie in [0, 1); got {eta_quality}")
        loss_scale = float(loss_scale)
        if not (np.isfinite(loss_scale) and loss_scale > 0.0):
            raise ValueError(f"loss_scale must be a finite number > 0; got {loss_scale}")
        if rule not in SELECTION_RULES:
            raise ValueError(f"rule must be one of {SELECTION_RULES}; got {rule!r}")
        epsilon = float(epsilon)
        if not 0.0 <= epsilon <= 1.0:
            raise ValueError(f"epsilon must lie in [0, 1]; got {epsilon}")
        if per_state and (n_states is None or int(n_states) < 1):
            raise ValueError("per_state weights need n_states >= 1")
        _normalise_by_max(prior)
        self.prior = prior
        self.n_sources = prior.size
        self.eta = eta
        self.eta_quality = eta_quality
        self.loss_scale = loss_scale
        self.per_state = bool(per_state)
        self.rule = rule
        self.epsilon = epsilon
        rows = int(n_states) if per_state else 1
        self.table = np.tile(self.prior, (rows, 1))
        self.quality = np.ones(self.n_sources)
        self._row = 0

    def reset(self) -> None:
        """Forget all evidence: every weight back to its prior."""
        self.table[:] = self.prior
        self.quality[:] = 1.0
        self._row = 0

    def observe(self, state: int, q_row: np.ndarray, p_sources: np.ndarray) -> np.ndarray:
        """Charge each source its losses in ``state`` and update the weights.

        Args:
            state: The current state (its row of the weight table with ``per_state``).
            q_row: The learner's ``Q(state, .)``.
            p_sources: The sources' distributions in ``state``, shape ``(n_sources, A)``.

        Returns:
            The regrets charged, shape ``(n_sources,)``.
        """
        self._row = int(state) if self.per_state else 0
        regret, worse = source_losses(np.asarray(q_row, dtype=float), p_sources, self.loss_scale)
        local = self.table[self._row]
        for j in range(self.n_sources):
            local[j] = local[j] * (1.0 - self.eta * regret[j])
            self.quality[j] = self.quality[j] * (1.0 - self.eta_quality * worse[j])
        _normalise_by_max(local)
        _normalise_by_max(self.quality)
        return regret

    def weights_at(self, t: int) -> np.ndarray:
        """``w_j = g_j l_j(s)`` in the state last observed (``t`` is unused: evidence is)."""
        local = self.table[self._row]
        return np.array([self.quality[j] * local[j] for j in range(self.n_sources)])

    def distribution(self, p_sources: np.ndarray, t: int = 0, check: bool = True) -> np.ndarray:
        """``p_ECM = w^T p / sum_j w_j`` with the current weights, summed in source order.

        Args:
            p_sources: Shape ``(n_sources, n_actions)``.
            t: Learning step (unused).
            check: Check ``p_sources`` first.

        Returns:
            ``p_ECM(.|s)``.
        """
        p = check_source_distributions(p_sources, self.n_sources) if check else p_sources
        w = self.weights_at(t)
        w_sum = 0.0
        for j in range(self.n_sources):
            w_sum += w[j]
        out = np.zeros(p.shape[1])
        for a in range(p.shape[1]):
            acc = 0.0
            for j in range(self.n_sources):
                acc += w[j] * p[j, a]
            out[a] = acc / w_sum
        return out

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Select the action from ``p_ECM`` by the rule (as :meth:`priorlab.ecm.Mixture.select`)."""
        return select_by_rule(rng, self.distribution(p_sources, t, check), self.rule, self.epsilon)

    def __repr__(self) -> str:
        return (
            f"AdaptiveMixture(prior={self.prior.tolist()}, eta={self.eta}, "
            f"eta_quality={self.eta_quality}, per_state={self.per_state}, rule={self.rule!r})"
        )


class AdaptiveECMAgent(ECMAgent):
    """:class:`priorlab.agent.ECMAgent` with an :class:`AdaptiveMixture`, fed before each action.

    Before choosing each action it calls ``ecm.observe(observation, Q(observation, .), p)``, so
    the adaptive ECM works on any discrete Gymnasium environment through
    :func:`priorlab.agent.run_episodes`.

    Raises:
        ValueError: If ``ecm`` is not an :class:`AdaptiveMixture` (and as ``ECMAgent``).
    """

    def __post_init__(self) -> None:
        """Check the ECM, then as :class:`~priorlab.agent.ECMAgent`."""
        if not isinstance(self.ecm, AdaptiveMixture):
            raise ValueError(f"ecm must be an AdaptiveMixture; got {type(self.ecm).__name__}")
        super().__post_init__()

    def act(self, rng: np.random.Generator, observation: int) -> int:
        """Update the ECM's weights from the learner's Q in ``observation``, then choose."""
        p = self.sources(observation)
        self.ecm.observe(observation, self.learner.q[int(observation)], p)
        return self.ecm.select(rng, p, self.t, check=False)
