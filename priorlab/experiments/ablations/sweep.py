"""The ablations' settings as data: the conditions, the worlds' runs and budgets, the sweep grids.

A :class:`Condition` says which sources the ECM mixes, by which rule, with which learner
options; :data:`PAPER_CONDITIONS` are the paper's single-skill ablations (Sec. 6's first
question) and :data:`CONDITIONS` every condition of ``priorlab reproduce ablations``. The
worlds are the grid-world experiment's (:mod:`priorlab.experiments.gridworld`) with the
ablations' own runs and budgets (:data:`ABLATION_WORLDS`, :func:`paper_worlds`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from priorlab.ecm.adaptive import AdaptiveMixture
from priorlab.ecm.mixture import Mixture, check_weights
from priorlab.ecm.rivals import PolicyReuse, ProductMixture, RollIn
from priorlab.ecm.state_weights import StateMixture, masked_weights
from priorlab.envs.gridworld import FWD
from priorlab.experiments import gridworld as gw

__all__ = [
    "ECMS",
    "METHODS",
    "STATE_CONDITIONS",
    "SHAPINGS",
    "Condition",
    "PAPER_CONDITIONS",
    "CONDITIONS",
    "ABLATION_WORLDS",
    "paper_worlds",
    "WEIGHT_GRID",
    "TEMPERATURES",
    "RULES",
    "CLIFF_AGENTS",
]


def _oa_where_blocked(c: Any, config: gw.GridConfig, setup: Any) -> StateMixture:
    """``"state"``: the paper's weights, but OA counts only where the way ahead is blocked."""
    m = setup.world.model
    blocked = m.next_state[:, FWD] == np.arange(m.n_states)
    masks = [None, *(blocked if k == "OA" else None for k in c.skills)]
    return StateMixture(masked_weights(c.weights, masks), config.rule, config.rule_epsilon)


#: Where the ECM variants are listed: a condition's ``method`` -> the ECM it runs, made from
#: the condition, the shared settings and the prepared world (for its states). A new variant
#: is its class (with its hooks), its test, and one entry here.
ECMS: dict[str, Callable[[Any, gw.GridConfig, Any], Any]] = {
    "mixture": lambda c, config, setup: Mixture(
        c.weights, rule=config.rule, epsilon=config.rule_epsilon
    ),
    "adaptive": lambda c, config, setup: AdaptiveMixture(
        c.weights,
        c.eta,
        c.eta_quality,
        c.loss_scale,
        c.per_state,
        setup.world.n_states,
        config.rule,
        config.rule_epsilon,
    ),  # fmt: skip
    "policy_reuse": lambda c, config, setup: PolicyReuse(
        c.weights[1:], c.psi, c.upsilon, config.rule, config.rule_epsilon
    ),
    "roll_in": lambda c, config, setup: RollIn(
        c.weights[1:], c.h0, c.anneal_steps, config.rule, config.rule_epsilon
    ),
    "product": lambda c, config, setup: ProductMixture(c.weights, config.rule, config.rule_epsilon),
    "state": _oa_where_blocked,
}
#: The ECM rules a condition may use (see :attr:`Condition.method`).
METHODS = tuple(ECMS)
#: The learner's reward shapings (see :func:`~priorlab.experiments.ablations.shaping_reward`).
SHAPINGS = ("none", "potential", "naive")


@dataclass(frozen=True)
class Condition:
    """One condition of the ablations: which sources, which ECM rule, which learner options.

    Attributes:
        name: Its name in the summary (``"OA+GH"``, ``"ADAPT:WALL"``, ...).
        skills: Names of the skills, sources 1..N (``"OA"``, ``"GH"``, ``"WALL"``, ``"AVOID"``,
            ``"GH-WRONG"``).
        weights: ``w_0..w_N``: the mixture's (prior) weights, the skill weights of the reused or
            guide policy (``w_0`` unused), or the product's exponents, by ``method``.
        method: ``"mixture"`` (the paper's, Sec. 4.2.1), ``"adaptive"``
            (:class:`~priorlab.ecm.adaptive.AdaptiveMixture`), ``"policy_reuse"``
            (:class:`~priorlab.ecm.rivals.PolicyReuse`), ``"roll_in"``
            (:class:`~priorlab.ecm.rivals.RollIn`), ``"product"``
            (:class:`~priorlab.ecm.rivals.ProductMixture`) or ``"state"`` (weights that vary
            over the states, :class:`~priorlab.ecm.state_weights.StateMixture`: OA's weight only
            where the way ahead is blocked); :data:`ECMS` lists them.
        eta: Learning rate of the adaptive per-state weights (default 0.2, our choice, the same
            for every task).
        eta_quality: Learning rate of the adaptive quality factors (default 0.3, ours: the best
            of 0, 0.05 and 0.3 on these tasks, with ``per_state``; see notebook 06).
        loss_scale: Regret counted as a full loss by the adaptive rule (default 1).
        per_state: Adaptive weights per state (default True) or one per source.
        psi: pi-reuse's reuse probability at an episode's first step (default 1, Fernandez &
            Veloso's).
        upsilon: pi-reuse's decay of ``psi`` per step (default 0.95, theirs).
        h0: Roll-in guide steps of the first episode (default 100, our choice: a few optimal
            path lengths).
        anneal_steps: Learning steps over which the roll-in shrinks to nothing (default 5000).
        q_init_scale: ``kappa`` of
            :func:`~priorlab.experiments.ablations.q_init_from_skill` (0, the default: Q
            starts at the config's ``q0``; > 0: initialised from the skills' mixture, which
            requires ``q0 == 0``).
        shaping: ``"none"``, ``"potential"`` or ``"naive"`` (see
            :func:`~priorlab.experiments.ablations.shaping_reward`).
        shaping_scale: Size of the shaping term (default 1 for the potential, see
            :data:`CONDITIONS` for the naive bonus).
        description: One line for tables.
    """

    name: str
    skills: tuple[str, ...] = ()
    weights: tuple[float, ...] = (1.0,)
    method: str = "mixture"
    eta: float = 0.2
    eta_quality: float = 0.3
    loss_scale: float = 1.0
    per_state: bool = True
    psi: float = 1.0
    upsilon: float = 0.95
    h0: int = 100
    anneal_steps: int = 5000
    q_init_scale: float = 0.0
    shaping: str = "none"
    shaping_scale: float = 1.0
    description: str = ""

    def __post_init__(self) -> None:
        check_weights(self.weights, len(self.skills) + 1)
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}; got {self.method!r}")
        if self.shaping not in SHAPINGS:
            raise ValueError(f"shaping must be one of {SHAPINGS}; got {self.shaping!r}")
        if self.method in ("policy_reuse", "roll_in", "product", "state") and not self.skills:
            raise ValueError(f"method {self.method!r} needs at least one skill")
        if self.method in ("policy_reuse", "roll_in") and not any(w > 0 for w in self.weights[1:]):
            raise ValueError("the reused / guide policy needs a skill weight > 0")
        if not 0.0 < self.eta < 1.0:
            raise ValueError(f"eta must lie in (0, 1); got {self.eta}")
        if not 0.0 <= self.eta_quality < 1.0:
            raise ValueError(f"eta_quality must lie in [0, 1); got {self.eta_quality}")
        if not self.loss_scale > 0.0:
            raise ValueError(f"loss_scale must be > 0; got {self.loss_scale}")
        for name in ("psi", "upsilon"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must lie in [0, 1]; got {getattr(self, name)}")
        if self.h0 < 0 or self.anneal_steps < 1:
            raise ValueError(
                f"need h0 >= 0 and anneal_steps >= 1; got {self.h0}, {self.anneal_steps}"
            )
        if self.q_init_scale < 0.0:
            raise ValueError(f"q_init_scale must be >= 0; got {self.q_init_scale}")
        if (self.q_init_scale > 0.0 or self.shaping != "none") and not self.skills:
            raise ValueError("Q-initialisation and shaping need a skill to take it from")

    @property
    def is_paper_mixture(self) -> bool:
        """Whether this is the paper's fixed-weight mixture with an unchanged learner."""
        return self.method == "mixture" and self.q_init_scale == 0.0 and self.shaping == "none"

    @property
    def stops_early(self) -> bool:
        """Whether the certificate may stop a run: not with shaping (it changes the values)."""
        return self.shaping == "none"


_OAGH = ("OA", "GH")
#: The paper's four single-skill ablations (Sec. 6's first question), fixed equal weights.
PAPER_CONDITIONS = (
    Condition("TRA", (), (1.0,), description="tabula rasa: the learner alone"),
    Condition("OA", ("OA",), (1.0, 1.0), description="obstacle avoidance alone"),
    Condition("GH", ("GH",), (1.0, 1.0), description="goal homing alone"),
    Condition("OA+GH", _OAGH, (1.0, 1.0, 1.0), description="the paper's SBA"),
)
_BAD = ("WALL", "AVOID", "GH-WRONG")
#: Every condition of ``priorlab reproduce ablations``, in report order.
CONDITIONS = (
    *PAPER_CONDITIONS,
    *(Condition(b, (b,), (1.0, 1.0), description=f"bad advice {b}, fixed 1:1") for b in _BAD),
    Condition("ADAPT:OA+GH", _OAGH, (1.0, 1.0, 1.0), "adaptive", description="adaptive, good"),
    *(
        Condition(f"ADAPT:{b}", (b,), (1.0, 1.0), "adaptive", description=f"adaptive, {b}")
        for b in _BAD
    ),
    Condition("REUSE", _OAGH, (0.0, 1.0, 1.0), "policy_reuse", description="pi-reuse"),
    Condition("ROLLIN", _OAGH, (0.0, 1.0, 1.0), "roll_in", description="JumpStart roll-in"),
    Condition("PRODUCT", _OAGH, (1.0, 1.0, 1.0), "product", description="policy shaping"),
    Condition("QINIT", _OAGH, (1.0, 0.0, 0.0), q_init_scale=0.1, description="Q from skills"),
    Condition("SHAPE-POT", ("GH",), (1.0, 0.0), shaping="potential", description="Phi = V_GH"),
    Condition(
        "SHAPE-NAIVE",
        _OAGH,
        (1.0, 0.0, 0.0),
        shaping="naive",
        shaping_scale=0.1,
        description="bonus 0.1 p_skills(a|s)",
    ),
    Condition("REUSE:WALL", ("WALL",), (0.0, 1.0), "policy_reuse", description="pi-reuse, WALL"),
    Condition("ROLLIN:WALL", ("WALL",), (0.0, 1.0), "roll_in", description="roll-in, WALL"),
    Condition("PRODUCT:WALL", ("WALL",), (1.0, 1.0), "product", description="product, WALL"),
)
#: Weights that vary over the state space (Sec. 6; notebook 06): the SBA's sources with OA's
#: weight only where the way ahead is blocked. Not in :data:`CONDITIONS` (the report's table).
STATE_CONDITIONS = (
    Condition("STATE:OA+GH", _OAGH, (1.0, 1.0, 1.0), "state", description="OA only where blocked"),
)


#: Runs and budgets of ``priorlab reproduce ablations`` per world: fewer than the grid-world
#: experiment's (30 / 20 runs, 1M / 3M steps) so that its ~40 conditions finish in well under a
#: minute on two cores. A run that has not converged within the budget counts as not converged.
ABLATION_WORLDS = (("10x10", 30, 300_000), ("25x25", 10, 1_000_000))


def paper_worlds(
    runs: int | None = None, sizes: tuple[tuple[str, int, int], ...] = ABLATION_WORLDS
) -> tuple[gw.WorldSpec, ...]:
    """The paper's two worlds with the ablations' runs and budgets.

    Args:
        runs: Runs per condition in every world (default: each world's own, from ``sizes``).
        sizes: ``(size, runs, budget)`` per world (default :data:`ABLATION_WORLDS`; pass
            ``gridworld.PAPER_WORLDS`` for the grid-world experiment's 30 / 20 runs).

    Returns:
        ``(10x10, 25x25)`` world specs.

    Raises:
        ValueError: If ``runs < 1``.
    """
    if runs is not None and int(runs) < 1:
        raise ValueError(f"runs must be >= 1; got {runs}")
    return tuple(gw.paper_world(size, int(runs or n), budget) for size, n, budget in sizes)


#: The fixed weights ``w_OA`` and ``w_GH`` of :func:`~priorlab.experiments.ablations.weight_sweep`.
WEIGHT_GRID = (0.0, 0.5, 1.0, 2.0, 4.0)
#: Goal homing's temperatures of :func:`~priorlab.experiments.ablations.temperature_sweep`.
TEMPERATURES = (0.05, 0.1, 0.3, 1.0)
#: The agents' selection rules of Sec. 4.2.1, compared by
#: :func:`~priorlab.experiments.ablations.rule_comparison`.
RULES = ("sample", "epsilon_greedy")
#: The agents of :func:`~priorlab.experiments.ablations.cliff_walking_comparison`.
CLIFF_AGENTS = ("learner alone", "fixed 1:1", "adaptive")
