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

The rule is four plain functions over arrays -- :func:`source_losses`, :func:`adapt_weights`,
:func:`normalise_by_max`, :func:`adaptive_weights` -- which :class:`AdaptiveMixture` calls and
which the compiled loop (:func:`priorlab.experiments.gridworld.kernel.kernel_for`) runs compiled
(:func:`priorlab.jit.compiled`), so both forms give the same bits. The agent that feeds the ECM
before each action on any Gymnasium environment is :class:`priorlab.agent.AdaptiveECMAgent`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from priorlab.ecm.base import ECM, mixture_distribution
from priorlab.ecm.mixture import check_rule, check_weights, select_action, select_by_rule

__all__ = [
    "AdaptiveMixture",
    "source_losses",
    "adapt_weights",
    "adaptive_weights",
    "normalise_by_max",
    "adaptive_observe",
    "adaptive_choose",
]


def source_losses(
    q_row: np.ndarray,
    p_sources: np.ndarray,
    loss_scale: float = 1.0,
    out: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray] | None:
    """Both losses of each source in one state, under the learner's ``Q``, clipped to ``[0, 1]``.

    With ``E_j = sum_a p_j(a|s) Q(s,a)`` (summed over the actions in order, so that the compiled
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
        out: Array of shape ``(2, n_sources)`` to write the regrets (row 0) and the
            worse-than-random losses (row 1) into, in place (as a compiled loop does, so that
            nothing is allocated or returned); ``None`` for new arrays.

    Returns:
        ``(regret, worse)``, each of shape ``(n_sources,)``; ``None`` when written into ``out``.
    """
    losses = np.empty((2, p_sources.shape[0])) if out is None else out
    n = q_row.shape[0]
    best = q_row[0]
    mean = 0.0
    for a in range(n):
        if q_row[a] > best:
            best = q_row[a]
        mean += q_row[a]
    mean = mean / n
    for j in range(p_sources.shape[0]):
        expected = 0.0
        for a in range(n):
            expected += p_sources[j, a] * q_row[a]
        losses[0, j] = min(1.0, max(0.0, (best - expected) / loss_scale))
        losses[1, j] = min(1.0, max(0.0, (mean - expected) / loss_scale))
    if out is None:
        return losses[0], losses[1]
    return None


def normalise_by_max(w: np.ndarray) -> None:
    """Divide every weight by the largest, in place (``w / max_j w_j``).

    Args:
        w: Positive weights, updated in place.
    """
    top = w[0]
    for j in range(1, w.shape[0]):
        if w[j] > top:
            top = w[j]
    for j in range(w.shape[0]):
        w[j] = w[j] / top


def adapt_weights(
    local: np.ndarray,
    quality: np.ndarray,
    regret: np.ndarray,
    worse: np.ndarray,
    eta: float,
    eta_quality: float,
) -> None:
    """One multiplicative-weights step, in place (see the module docstring).

    ``l_j(s) <- l_j(s) (1 - eta regret_j)`` and ``g_j <- g_j (1 - eta_quality worse_j)``, then
    each of ``l(s)`` and ``g`` divided by its largest entry (:func:`normalise_by_max`).

    Args:
        local: The weights ``l_j(s)`` of the current state (a row of the weight table).
        quality: The quality factors ``g_j``.
        regret: Each source's regret (:func:`source_losses`).
        worse: Each source's worse-than-random loss (:func:`source_losses`).
        eta: Learning rate of ``l``.
        eta_quality: Learning rate of ``g``.
    """
    for j in range(local.shape[0]):
        local[j] = local[j] * (1.0 - eta * regret[j])
        quality[j] = quality[j] * (1.0 - eta_quality * worse[j])
    normalise_by_max(local)
    normalise_by_max(quality)


def adaptive_weights(
    local: np.ndarray, quality: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray | None:
    """The mixture weights ``w_j = g_j l_j(s)`` of the adaptive ECM.

    Args:
        local: The weights ``l_j(s)`` of the current state.
        quality: The quality factors ``g_j``.
        out: Array of shape ``(n_sources,)`` to write into, in place (as a compiled loop does,
            so that nothing is allocated or returned); ``None`` for a new array.

    Returns:
        ``w``, shape ``(n_sources,)``; ``None`` when written into ``out``.
    """
    w = np.empty(local.shape[0]) if out is None else out
    for j in range(local.shape[0]):
        w[j] = quality[j] * local[j]
    if out is None:
        return w
    return None


def adaptive_observe(
    s: int, q_row: np.ndarray, p_sources: np.ndarray, params: np.ndarray, table: np.ndarray
) -> None:
    """Charge each source its losses in state ``s`` and update the weights, in place.

    :func:`source_losses`, then :func:`adapt_weights` on the state's row and the quality
    factors, then :func:`adaptive_weights` into the weights row. The state of
    :class:`AdaptiveMixture`, shared by its readable methods and the compiled form:

    Args:
        s: The state.
        q_row: The learner's ``Q(s, .)``.
        p_sources: The sources' rows, shape ``(n_sources, A)``.
        params: ``[eta, eta_quality, loss_scale, per_state]`` (``per_state`` 1.0 or 0.0).
        table: ``n + 4`` rows of ``n_sources``: the weight table ``l_j(.)`` (``n`` rows: one
            per state, or one), the quality factors ``g_j``, the weights ``w_j = g_j l_j(s)``
            and the two losses of the last state observed.
    """
    n = table.shape[0] - 4
    row = s if params[3] > 0.0 else 0
    losses = table[n + 2 :]
    source_losses(q_row, p_sources, params[2], losses)
    adapt_weights(table[row], table[n], losses[0], losses[1], params[0], params[1])
    adaptive_weights(table[row], table[n], table[n + 1])


def adaptive_choose(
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
    """The compiled form's step: :func:`adaptive_observe`, then the mixture and the rule.

    Returns:
        The action.
    """
    adaptive_observe(s, q_row, p_sources, params, table)
    mixture_distribution(table[table.shape[0] - 3], p_sources, p_ecm)
    return select_action(gen, p_ecm, rule, epsilon)


class AdaptiveMixture(ECM):
    """The mixture ECM with multiplicative-weights adaptation from the learner's Q (Sec. 6).

    Call :meth:`observe` with the current state, ``Q(s, .)`` and the sources' distributions
    before each :meth:`select`; the agent loop of :mod:`priorlab.experiments.ablations` and
    :class:`priorlab.agent.AdaptiveECMAgent` do. See the module docstring for the rule.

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
        epsilon = check_rule(rule, epsilon)
        if per_state and (n_states is None or int(n_states) < 1):
            raise ValueError("per_state weights need n_states >= 1")
        normalise_by_max(prior)
        self.prior = prior
        self.n_sources = prior.size
        self.eta = eta
        self.eta_quality = eta_quality
        self.loss_scale = loss_scale
        self.per_state = bool(per_state)
        self.rule = rule
        self.epsilon = epsilon
        rows = int(n_states) if per_state else 1
        self._params = np.array([eta, eta_quality, loss_scale, float(self.per_state)])
        self._state = np.zeros((rows + 4, self.n_sources))
        self.table = self._state[:rows]  # views: the state adaptive_observe updates
        self.quality = self._state[rows]
        self.table[:] = self.prior
        self.quality[:] = 1.0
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
        q = np.asarray(q_row, dtype=float)
        adaptive_observe(
            self._row, q, np.asarray(p_sources, dtype=float), self._params, self._state
        )
        return self._state[-2].copy()

    def weights_at(self, t: int) -> np.ndarray:
        """``w_j = g_j l_j(s)`` in the state last observed (``t`` is unused: evidence is)."""
        return adaptive_weights(self.table[self._row], self.quality)

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Select the action from ``p_ECM`` by the rule (as :meth:`priorlab.ecm.Mixture.select`)."""
        return select_by_rule(rng, self.distribution(p_sources, t, check), self.rule, self.epsilon)

    kernel_choose = staticmethod(adaptive_choose)

    def kernel_arrays(self, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
        """Copies of the settings and of the state table (:func:`adaptive_observe`)."""
        return self._params.copy(), self._state.copy()

    def __repr__(self) -> str:
        return (
            f"AdaptiveMixture(prior={self.prior.tolist()}, eta={self.eta}, "
            f"eta_quality={self.eta_quality}, per_state={self.per_state}, rule={self.rule!r})"
        )
