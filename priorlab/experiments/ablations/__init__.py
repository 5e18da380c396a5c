"""Experiment ``ablations``: single skills, bad advice, adaptive weights and rival methods (Sec. 6).

The paper leaves three questions open (Sec. 6): would either skill alone have given most of the
speed-up? How should the weights vary over the state space and adapt as the agent learns? Can
the agent learn to ignore bad advice? This experiment answers them on the paper's two grid
worlds with **the grid-world experiment's protocol, settings and seeds**
(:mod:`priorlab.experiments.gridworld`: its :class:`~priorlab.experiments.gridworld.GridConfig`,
budgets, evaluation every 250 steps, its definition of convergence
(:func:`~priorlab.experiments.gridworld.convergence_step`) and its seed streams, run ``r`` of
every condition starting from the same stream).

Conditions (:data:`CONDITIONS`; a condition's name is its key in ``summary.json``):

* the paper's mixture with fixed weights: ``TRA`` (no skill), ``OA``, ``GH``, ``OA+GH``;
* bad advice, mixed 1:1 with the learner: ``WALL`` (:class:`~priorlab.skills.bad.WallSeeking`),
  ``AVOID`` (:func:`~priorlab.skills.bad.goal_avoiding`), ``GH-WRONG``
  (:func:`misplaced_goal_homing`, G reflected left-right);
* adaptive weights (:class:`~priorlab.ecm.adaptive.AdaptiveMixture`): ``ADAPT:OA+GH``,
  ``ADAPT:WALL``, ``ADAPT:AVOID``, ``ADAPT:GH-WRONG``;
* rivals, all on OA+GH: ``REUSE`` (pi-reuse), ``ROLLIN`` (JumpStart-style roll-in), ``PRODUCT``
  (policy shaping by product), ``QINIT`` (Q-table initialised from the skills),
  ``SHAPE-POT`` (potential-based reward shaping from GH's values) and ``SHAPE-NAIVE`` (a reward
  bonus for following the skills: the kind Sec. 2.5 criticises); and ``REUSE:WALL``,
  ``ROLLIN:WALL``, ``PRODUCT:WALL`` (the rivals given bad advice).

The paper's fixed-weight conditions run on the grid-world experiment's own fast form
(:func:`~priorlab.experiments.gridworld.run_fast`); the others on
:mod:`priorlab.experiments.ablations.kernel`, whose readable reference form is
:func:`run_reference` (tested equal for the same seed).
"""

from __future__ import annotations

import copy
import os
from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from priorlab.ecm.adaptive import AdaptiveMixture
from priorlab.ecm.mixture import Mixture, check_weights
from priorlab.ecm.rivals import EpisodicECM, PolicyReuse, ProductMixture, RollIn
from priorlab.experiments import gridworld as gw
from priorlab.experiments.ablations import kernel as akernel
from priorlab.experiments.common import ReproduceOptions, map_in_threads, quiet
from priorlab.experiments.gridworld import kernel as gkernel
from priorlab.learners.tabular import QLearner
from priorlab.skills.bad import WallSeeking, goal_avoiding, misplaced_goal_world

__all__ = [
    "Condition",
    "CONDITIONS",
    "PAPER_CONDITIONS",
    "METHODS",
    "SHAPINGS",
    "wrong_goal_cell",
    "misplaced_goal_homing",
    "prepare_world",
    "q_init_from_skill",
    "shaping_reward",
    "run_reference",
    "run_fast",
    "final_weights",
    "run_conditions",
    "prepare_world_cached",
    "run_conditions_cached",
    "shaped_optimal_q",
    "speedup_table",
    "with_censored_medians",
    "paper_worlds",
    "ABLATION_WORLDS",
    "convergence",
    "bootstrap_ci",
    "convergence_stats",
    "convergence_stats_seeded",
    "weight_sweep",
    "temperature_sweep",
    "rule_comparison",
    "rule_comparison_cached",
    "figure_convergence",
    "figure_convergence_censored",
    "figure_sweep",
    "sweep_stats",
    "sweep_stats_seeded",
    "figure_sweep_ci",
    "figure_stats_ci",
    "figure_weight_heatmap",
    "figure_weight_heatmap_censored",
    "cliff_walking_comparison",
    "figure_cliff",
    "CLIFF_AGENTS",
    "summarise",
    "reproduce",
    "report_section",
]

NAME = "ablations"
METHODS = ("mixture", "adaptive", "policy_reuse", "roll_in", "product")
SHAPINGS = ("none", "potential", "naive")
_METHOD_CODES = {
    "mixture": akernel.METHOD_MIXTURE,
    "adaptive": akernel.METHOD_ADAPTIVE,
    "policy_reuse": akernel.METHOD_POLICY_REUSE,
    "roll_in": akernel.METHOD_ROLL_IN,
    "product": akernel.METHOD_PRODUCT,
}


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
            (:class:`~priorlab.ecm.rivals.RollIn`) or ``"product"``
            (:class:`~priorlab.ecm.rivals.ProductMixture`).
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
        q_init_scale: ``kappa`` of :func:`q_init_from_skill` (0, the default: Q starts at the
            config's ``q0``; > 0: initialised from the skills' mixture, which requires
            ``q0 == 0``).
        shaping: ``"none"``, ``"potential"`` or ``"naive"`` (see :func:`shaping_reward`).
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
        if self.method in ("policy_reuse", "roll_in", "product") and not self.skills:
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


def wrong_goal_cell(world: Any) -> tuple[int, int]:
    """The goal of ``GH-WRONG``: G reflected left-right, ``(width - 1 - gx, gy)``.

    Raises:
        ValueError: If that cell is S or an outer-wall cell (no wrong goal for this map).
    """
    gx, gy = world.goal_cell
    cell = (world.width - 1 - gx, gy)
    if cell == world.start_cell or cell == world.goal_cell:
        raise ValueError(f"the reflected goal {cell} is S or G; this map has no wrong goal")
    return cell


def misplaced_goal_homing(
    world: Any,
    goal_cell: tuple[int, int],
    rng: np.random.Generator,
    config: gw.GridConfig | None = None,
    temperature: float = 1.0,
) -> Any:
    """Goal homing learned for the wrong goal (``GH-WRONG``): good advice, for another task.

    The skill is learned exactly as the paper's GH
    (:func:`priorlab.experiments.gridworld.learn_goal_homing`, Sec. 4.2.2) on the homing world
    of ``world`` with G moved to ``goal_cell``
    (:func:`priorlab.skills.bad.misplaced_goal_world`); its states are ``world``'s states.

    Args:
        world: The target world (its size, start and start orientation are used).
        goal_cell: ``(x, y)`` of the wrong goal.
        rng: Random generator of the learning run.
        config: The grid-world config; default ``GridConfig()``.
        temperature: Temperature of the resulting skill.

    Returns:
        The skill, named ``"GH-WRONG"``.

    Raises:
        ValueError: If ``goal_cell`` is not a valid goal.
    """
    skill = gw.learn_goal_homing(
        misplaced_goal_world(world, goal_cell), rng, config, temperature=temperature
    )
    skill.name = "GH-WRONG"
    return skill


def prepare_world(
    spec: gw.WorldSpec, config: gw.GridConfig, seed: int, world_index: int
) -> tuple[gw.Setup, list[np.random.SeedSequence]]:
    """The grid-world experiment's setup of one world, plus the bad skills, and its run seeds.

    The seeds are exactly :func:`priorlab.experiments.gridworld.run_experiment`'s:
    ``SeedSequence([seed, world_index]).spawn(2)`` gives goal homing's stream and the runs'
    parent (spawned into one stream per run). ``GH-WRONG`` is learned from the separate stream
    ``SeedSequence([seed, world_index, 1])``.

    Args:
        spec: The world.
        config: Shared settings.
        seed: Base seed.
        world_index: Index of the world (0 for 10x10, 1 for 25x25 in the paper's order).

    Returns:
        ``(setup, run_seeds)``; ``setup.skills`` / ``setup.tables`` hold OA, GH, WALL, AVOID and
        GH-WRONG.
    """
    gh_seed, runs_seed = np.random.SeedSequence([seed, world_index]).spawn(2)
    setup = gw.prepare(spec.map_text, spec.homing_text, config, np.random.default_rng(gh_seed))
    world = setup.world
    wrong_rng = np.random.default_rng(np.random.SeedSequence([seed, world_index, 1]))
    bad = {
        "WALL": WallSeeking(world),
        "AVOID": goal_avoiding(setup.skills["GH"]),
        "GH-WRONG": misplaced_goal_homing(
            world, wrong_goal_cell(world), wrong_rng, config, config.gh_temperature
        ),
    }
    for name, skill in bad.items():
        setup.skills[name] = skill
        setup.tables[name] = np.ascontiguousarray(skill.table(), dtype=float)
    return setup, runs_seed.spawn(spec.runs)


def _skills_mixture(setup: gw.Setup, condition: Condition) -> np.ndarray:
    """``sum_j w_j p_j / sum_j w_j`` over the condition's skills, or equal weights if all zero."""
    tables = np.stack([setup.tables[name] for name in condition.skills])
    w = np.asarray(condition.weights[1:], dtype=float)
    if not np.any(w > 0):
        w = np.ones_like(w)
    return np.tensordot(w, tables, axes=1) / w.sum()


def q_init_from_skill(p_skill: np.ndarray, kappa: float) -> np.ndarray:
    """Q-table initialised from a skill: ``Q_0(s, a) = kappa (p(a|s) - max_a' p(a'|s)) <= 0``.

    A learner option in the spirit of transfer by value initialisation (e.g. Taylor & Stone
    2009, Sec. 4 "Q-value reuse"): the skill's favourite action starts at 0, the others lower in
    proportion to how much less the skill likes them, so the greedy learner (ties broken
    uniformly) follows the skill where it knows nothing else. All values are ``<= 0``, like the
    paper's ``q0 = 0``, so the grid-world experiment's stopping certificate stays safe.

    Args:
        p_skill: The skill's table ``p[s, a]``.
        kappa: Scale, ``>= 0``.

    Returns:
        The initial Q-table.
    """
    p = np.asarray(p_skill, dtype=float)
    return kappa * (p - p.max(axis=1, keepdims=True))


def shaping_reward(
    setup: gw.Setup, condition: Condition, gamma: float, p_skill: np.ndarray
) -> np.ndarray:
    """The shaping term ``F[s, a]`` added to every reward the learner receives.

    * ``"potential"`` (Ng, Harada & Russell 1999, "Policy invariance under reward
      transformations", ICML): ``F = gamma Phi(s') - Phi(s)`` with ``Phi(s) = scale max_a
      Q_GH(s, a)`` (goal homing's values) and ``Phi = 0`` after entering G. It provably keeps the
      optimal policy.
    * ``"naive"``: ``F = scale p_skills(a|s)``, a bonus for doing what the skills advise -- the
      reward augmentation Sec. 2.5 criticises (Mataric 1994): the agent may end up maximising
      the bonus instead of its task (on the paper's 25x25 world the shaped task's optimal
      path to G is longer than the shortest one: the detour collects more bonus than it costs
      in the discounted +1 at G; see :func:`shaped_optimal_q`).

    Args:
        setup: The prepared world.
        condition: Its ``shaping`` and ``shaping_scale`` are used.
        gamma: Discount factor.
        p_skill: The skills' mixture ``p[s, a]`` (for ``"naive"``).

    Returns:
        ``F``, shape ``(S, 3)`` (zeros for ``"none"``).
    """
    m = setup.world.model
    if condition.shaping == "none":
        return np.zeros_like(m.reward)
    if condition.shaping == "naive":
        return condition.shaping_scale * np.asarray(p_skill, dtype=float)
    phi = condition.shaping_scale * np.asarray(setup.skills["GH"].q).max(axis=1)
    phi_next = np.where(m.terminal, 0.0, phi[m.next_state])
    return gamma * phi_next - phi[:, None]


def shaped_optimal_q(
    setup: gw.Setup, condition: Condition, config: gw.GridConfig, tol: float = 1e-12
) -> np.ndarray:
    """The optimal Q of the task a condition's learner faces: the reward plus its shaping term.

    Value iteration on the world's deterministic model, ``Q(s, a) = r(s, a) + F(s, a) +
    gamma max_a' Q(s', a')`` (no future after entering G), with ``F`` from
    :func:`shaping_reward`: the fixed point Q-learning (Eq. 1) converges to under that reward.
    With ``shaping="none"`` it is the task's own ``Q*``; a potential keeps the task's optimal
    policy (Ng et al. 1999); a naive bonus need not.

    Args:
        setup: The prepared world (see :func:`prepare_world`).
        condition: Its shaping (and skills, for the naive bonus) are used.
        config: Shared settings (``gamma``).
        tol: Stop when no value changes by more than this.

    Returns:
        ``Q``, shape ``(S, 3)``.

    Raises:
        ValueError: If the iteration does not settle (``gamma = 1`` with a bonus on a loop has
            no finite optimum).
    """
    m = setup.world.model
    _, reward = _learner_arrays(setup, condition, config)
    live = ~np.asarray(m.terminal, dtype=bool)
    q = np.zeros_like(reward)
    for _ in range(100_000):
        q_new = reward + config.gamma * np.where(live, q.max(axis=1)[m.next_state], 0.0)
        if np.max(np.abs(q_new - q)) <= tol:
            return q_new
        q = q_new
    raise ValueError(
        f"value iteration did not settle with gamma = {config.gamma}: expected gamma < 1"
    )


def _learner_arrays(
    setup: gw.Setup, condition: Condition, config: gw.GridConfig
) -> tuple[np.ndarray, np.ndarray]:
    """The initial Q-table and the reward the learner receives, for a condition."""
    m = setup.world.model
    n = setup.world.n_states
    needs_skill = condition.q_init_scale > 0.0 or condition.shaping != "none"
    p_skill = _skills_mixture(setup, condition) if needs_skill else None
    if condition.q_init_scale > 0.0:
        if config.q0 != 0.0:
            raise ValueError("Q-initialisation from a skill needs config.q0 == 0")
        q_init = q_init_from_skill(p_skill, condition.q_init_scale)
    else:
        q_init = np.full((n, 3), float(config.q0))
    reward = np.asarray(m.reward, dtype=float) + shaping_reward(
        setup, condition, config.gamma, p_skill
    )
    return np.ascontiguousarray(q_init), np.ascontiguousarray(reward)


def _ecm(condition: Condition, config: gw.GridConfig, n_states: int) -> Any:
    """The reference ECM object of a condition."""
    w = condition.weights
    rule, eps = config.rule, config.epsilon
    if condition.method == "adaptive":
        c = condition
        return AdaptiveMixture(
            w, c.eta, c.eta_quality, c.loss_scale, c.per_state, n_states, rule, eps
        )
    if condition.method == "policy_reuse":
        return PolicyReuse(w[1:], condition.psi, condition.upsilon, rule, eps)
    if condition.method == "roll_in":
        return RollIn(w[1:], condition.h0, condition.anneal_steps, rule, eps)
    if condition.method == "product":
        return ProductMixture(w, rule, eps)
    return Mixture(w, rule=rule, epsilon=eps)


def _stops(condition: Condition, config: gw.GridConfig, q_init: np.ndarray) -> bool:
    return config.stops_early and condition.stops_early and bool(np.all(q_init <= 0.0))


def run_reference(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run of a condition, readable form (the loop of ``gridworld.run_reference``).

    Args:
        setup: The prepared world (see :func:`prepare_world`).
        condition: The condition.
        config: Shared settings.
        rng: The run's generator.
        budget: Learning steps.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``.
    """
    env = setup.world
    q_init, reward = _learner_arrays(setup, condition, config)
    learner = QLearner(env.n_states, 3, alpha=config.alpha, gamma=config.gamma, replay=True)
    learner.q[:] = q_init
    ecm = _ecm(condition, config, env.n_states)
    skills = [setup.skills[name] for name in condition.skills]
    p0_epsilon = config.p0_epsilon if config.p0 == "epsilon_greedy" else 0.0
    episode_cap = config.episode_cap or budget
    stops = _stops(condition, config, q_init)
    eval_t: list[int] = []
    eval_steps: list[int] = []
    s, _ = env.reset()
    t = ep_len = 0
    while True:
        if t % config.eval_every == 0:  # evaluate the greedy policy, no learning
            eval_t.append(t)
            eval_steps.append(gw.evaluate_greedy(learner.q, env, rng, config.eval_cap))
            if stops and gw.certified(learner.q, env, setup.dist, setup.v_star):
                break
        if t >= budget:
            break
        if ep_len == 0 and isinstance(ecm, EpisodicECM):
            ecm.begin_episode(t)
        p_sources = np.array([learner.distribution(s, p0_epsilon)] + [k(s) for k in skills])
        if isinstance(ecm, AdaptiveMixture):  # weights from the learner's evidence (Sec. 6)
            ecm.observe(s, learner.q[s], p_sources)
        a = ecm.select(rng, p_sources, t, check=False)
        s_next, _, terminated, _, _ = env.step(a)
        learner.update(s, a, float(reward[s, a]), s_next, terminated)  # Eq. (1)
        t += 1
        ep_len += 1
        if terminated or ep_len >= episode_cap:
            learner.end_episode()  # replay the episode in reverse (shaped rewards remembered)
            s, _ = env.reset()
            ep_len = 0
        else:
            s = s_next
    return np.array(eval_t), np.array(eval_steps), learner.q, t


def run_fast(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run of a condition, compiled form: exactly :func:`run_reference`.

    The paper's fixed-weight conditions go to the grid-world experiment's own fast form
    (:func:`priorlab.experiments.gridworld.run_fast`); the others to
    :func:`priorlab.experiments.ablations.kernel.run_rule`.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``.
    """
    if condition.is_paper_mixture:
        agent = gw.AgentSpec(condition.name, condition.skills, condition.weights)
        return gw.run_fast(setup, agent, config, rng, budget)
    eval_t, eval_steps, q, _, _, steps = _run_rule(setup, condition, config, rng, budget)
    return eval_t, eval_steps, q, steps


def _run_rule(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    m = setup.world.model
    q_init, reward = _learner_arrays(setup, condition, config)
    if condition.skills:
        skills = np.ascontiguousarray(np.stack([setup.tables[k] for k in condition.skills]))
    else:
        skills = np.zeros((0, setup.world.n_states, 3))
    c = condition
    params = np.array(
        [
            c.eta,
            c.loss_scale,
            float(c.per_state),
            c.psi,
            c.upsilon,
            c.h0,
            c.anneal_steps,
            c.eta_quality,
        ],
        float,
    )
    return akernel.run_rule(
        rng,
        m.next_state,
        reward,
        m.terminal,
        m.start,
        skills,
        np.asarray(c.weights, dtype=float),
        q_init,
        float(config.alpha),
        float(config.gamma),
        gkernel.P0_GREEDY if config.p0 == "greedy" else gkernel.P0_EPSILON_GREEDY,
        float(config.p0_epsilon),
        gkernel.RULE_SAMPLE if config.rule == "sample" else gkernel.RULE_EPSILON_GREEDY,
        float(config.epsilon),
        _METHOD_CODES[c.method],
        params,
        int(budget),
        int(config.eval_every),
        int(config.eval_cap),
        int(config.episode_cap or 0),
        setup.dist,
        setup.v_star,
        gkernel.STOP_CERTIFIED if _stops(c, config, q_init) else gkernel.STOP_NEVER,
    )


def final_weights(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The adaptive weights at the end of one run (fast form), for inspection.

    Returns:
        ``(local, quality)``: the per-state table ``l_j(s)``, shape ``(S, 1 + N)`` (``(1, 1 + N)``
        without ``per_state``), and the quality factors ``g_j``, shape ``(1 + N,)``.
    """
    if condition.method != "adaptive":
        raise ValueError(f"condition {condition.name!r} is not adaptive")
    out = _run_rule(setup, condition, config, rng, budget)
    return out[3], out[4]


def _one_run(
    setup: gw.Setup,
    cond: Condition,
    config: gw.GridConfig,
    spec: gw.WorldSpec,
    seeds: list[np.random.SeedSequence],
    r: int,
) -> pd.DataFrame:
    """Run ``r`` of a condition (its own stream ``seeds[r]``), as tidy rows."""
    rng = np.random.default_rng(seeds[r])
    eval_t, eval_steps, _, steps = run_fast(setup, cond, config, rng, spec.budget)
    return pd.DataFrame(
        {
            "world": spec.key,
            "condition": cond.name,
            "run": r,
            "t": eval_t.astype(np.int64),
            "steps": eval_steps.astype(np.int64),
            "optimal": setup.optimal,
            "certified": bool(steps < spec.budget),
        }
    )


def run_conditions(
    worlds: tuple[gw.WorldSpec, ...] | list[gw.WorldSpec],
    conditions: tuple[Condition, ...] | list[Condition] = CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    progress: Any = quiet,
    world_indices: tuple[int, ...] | None = None,
    skill_config: gw.GridConfig | None = None,
) -> tuple[pd.DataFrame, dict[str, gw.Setup]]:
    """Run every condition on every world (fast form); one tidy row per run x evaluation.

    Args:
        worlds: The worlds (e.g. from :func:`paper_worlds`).
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``, the grid-world experiment's).
        seed: Base seed (the grid-world experiment's streams; see :func:`prepare_world`).
        progress: Called with one message per world.
        world_indices: Index of each world in the seed streams (default ``0, 1, ...``; the
            paper's 25x25 world alone is index 1).
        skill_config: Settings goal homing is learned with (default ``config``); e.g. the
            default config when ``config`` changes only the agents' selection rule.

    Returns:
        ``(results, setups)``: columns ``world, condition, run, t, steps, optimal, certified``.
    """
    config = gw.GridConfig() if config is None else config
    indices = world_indices or tuple(range(len(worlds)))
    workers = config.workers or min(os.cpu_count() or 2, 8)
    frames = []
    setups: dict[str, gw.Setup] = {}
    for spec, index in zip(worlds, indices, strict=True):
        setup, seeds = prepare_world(spec, skill_config or config, seed, index)
        setups[spec.key] = setup
        progress(
            f"{spec.key}: {len(conditions)} conditions x {spec.runs} runs, "
            f"up to {spec.budget:,} steps each"
        )
        jobs = [(cond, r) for cond in conditions for r in range(spec.runs)]
        one = partial(_one_job, setup, config, spec, seeds)
        # One pool for all runs of the world: no idle tail per condition.
        frames.extend(map_in_threads(one, jobs, workers))
    return pd.concat(frames, ignore_index=True), setups


def _one_job(
    setup: gw.Setup,
    config: gw.GridConfig,
    spec: gw.WorldSpec,
    seeds: list[np.random.SeedSequence],
    job: tuple[Condition, int],
) -> pd.DataFrame:
    """Run ``job = (condition, r)``: see :func:`_one_run`."""
    cond, r = job
    return _one_run(setup, cond, config, spec, seeds, r)


#: Memos of :func:`prepare_world_cached` and :func:`run_conditions_cached`.
_SETUP_CACHE: dict[tuple, tuple[gw.Setup, list[np.random.SeedSequence]]] = {}
_RUN_CACHE: dict[tuple, pd.DataFrame] = {}


def prepare_world_cached(
    spec: gw.WorldSpec, config: gw.GridConfig, seed: int, world_index: int
) -> tuple[gw.Setup, list[np.random.SeedSequence]]:
    """:func:`prepare_world`, learned once per ``(spec, config, seed, world_index)``.

    Learning goal homing (for the goal and for the wrong goal) takes seconds on 25x25; a
    notebook and the checkers that recompute its outcomes share one learned setup this way.
    Every call returns a deep copy, so changing what it returns changes neither the memo nor
    another caller's copy.

    Returns:
        ``(setup, run_seeds)``, as :func:`prepare_world`.
    """
    key = (spec, config, int(seed), int(world_index))
    if key not in _SETUP_CACHE:
        _SETUP_CACHE[key] = prepare_world(spec, config, seed, world_index)
    return copy.deepcopy(_SETUP_CACHE[key])


def run_conditions_cached(
    worlds: tuple[gw.WorldSpec, ...] | list[gw.WorldSpec],
    conditions: tuple[Condition, ...] | list[Condition] = CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    world_indices: tuple[int, ...] | None = None,
) -> tuple[pd.DataFrame, dict[str, gw.Setup]]:
    """:func:`run_conditions`, the same rows, each world x condition computed once per session.

    Run ``r`` of a condition depends only on its world, the condition, the config and the seed
    (its own stream, see :func:`prepare_world`), so the rows of a condition serve every later
    call that asks for it in the same world, whatever other conditions it asks for: a notebook
    and the checker that recomputes an outcome of its experiment run each condition once.

    Args:
        worlds: The worlds (e.g. from :func:`paper_worlds`).
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``).
        seed: Base seed.
        world_indices: Index of each world in the seed streams (default ``0, 1, ...``).

    Returns:
        ``(results, setups)`` as :func:`run_conditions`: new frames and copies of the setups,
        so changing them leaves the memo as it was.
    """
    config = gw.GridConfig() if config is None else config
    indices = world_indices or tuple(range(len(worlds)))
    workers = config.workers or min(os.cpu_count() or 2, 8)
    frames = []
    setups: dict[str, gw.Setup] = {}
    for spec, index in zip(worlds, indices, strict=True):
        setup, seeds = prepare_world_cached(spec, config, seed, index)
        setups[spec.key] = setup
        keys = [(spec, int(index), cond, config, int(seed)) for cond in conditions]
        todo = [c for c, k in zip(conditions, keys, strict=True) if k not in _RUN_CACHE]
        missing = list(dict.fromkeys(todo))
        jobs = [(cond, r) for cond in missing for r in range(spec.runs)]
        rows = map_in_threads(partial(_one_job, setup, config, spec, seeds), jobs, workers)
        for i, cond in enumerate(missing):
            part = rows[i * spec.runs : (i + 1) * spec.runs]
            _RUN_CACHE[(spec, int(index), cond, config, int(seed))] = pd.concat(part)
        frames.extend(_RUN_CACHE[k] for k in keys)
    return pd.concat(frames, ignore_index=True), setups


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


def convergence(results: pd.DataFrame) -> pd.DataFrame:
    """One row per world x condition x run: ``converged``, ``convergence_step`` (gridworld's).

    Uses :func:`priorlab.experiments.gridworld.convergence_table`, the one definition.
    """
    table = gw.convergence_table(results.rename(columns={"condition": "agent"}))
    return table.rename(columns={"agent": "condition"})


def bootstrap_ci(
    values: Any, rng: np.random.Generator, n_boot: int = 2000, level: float = 0.95
) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean (Efron & Tibshirani 1993, Ch. 13).

    Args:
        values: The sample (NaNs dropped).
        rng: Random generator of the resamples.
        n_boot: Number of resamples (>= 1).
        level: Coverage in ``(0, 1)``.

    Returns:
        ``(low, high)``; ``(nan, nan)`` for an empty sample.

    Raises:
        ValueError: If ``n_boot < 1`` or ``level`` is outside ``(0, 1)``.
    """
    if int(n_boot) < 1:
        raise ValueError(f"n_boot must be >= 1; got {n_boot}")
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must lie in (0, 1); got {level}")
    x = np.asarray(values, dtype=float)
    x = x[~np.isnan(x)]
    if x.size == 0:
        return float("nan"), float("nan")
    idx = rng.integers(0, x.size, size=(int(n_boot), x.size))
    means = x[idx].mean(axis=1)
    tail = (1.0 - level) / 2.0
    return float(np.quantile(means, tail)), float(np.quantile(means, 1.0 - tail))


def convergence_stats(conv: pd.DataFrame, rng: np.random.Generator) -> pd.DataFrame:
    """Mean, median and 95% bootstrap interval of the convergence step per world x condition.

    Args:
        conv: Output of :func:`convergence` (a ``condition`` or ``agent`` column).
        rng: Generator of the bootstrap.

    Returns:
        Columns ``world, condition, runs, converged_runs, mean, median, ci_low, ci_high``
        (over converged runs) and ``censored_mean`` (a run that did not converge counted at the
        steps it used: a lower bound on the true mean).
    """
    key = "condition" if "condition" in conv else "agent"
    rows = []
    for (world, cond), g in conv.groupby(["world", key], sort=False):
        c = g.loc[g["converged"], "convergence_step"]
        low, high = bootstrap_ci(c, rng)
        rows.append(
            {
                "world": world,
                "condition": cond,
                "runs": int(len(g)),
                "converged_runs": int(g["converged"].sum()),
                "mean": float(c.mean()) if len(c) else float("nan"),
                "median": float(c.median()) if len(c) else float("nan"),
                "ci_low": low,
                "ci_high": high,
                "censored_mean": float(
                    g["convergence_step"].fillna(g["steps_taken"].astype(float)).mean()
                ),
            }
        )
    return pd.DataFrame(rows)


def convergence_stats_seeded(conv: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """:func:`convergence_stats` with each group's bootstrap drawn from a fresh generator.

    Every world x condition gets its own ``default_rng(seed)``, so the interval of a group
    depends only on its runs, not on which groups come before it in the table: the same runs
    get the same interval in every table (e.g. :func:`sweep_stats_seeded` of a sweep that
    repeats a condition, where every run converged).

    Args:
        conv: Output of :func:`convergence` (a ``condition`` or ``agent`` column).
        seed: Seed of every group's generator.

    Returns:
        The columns of :func:`convergence_stats`.
    """
    key = "condition" if "condition" in conv else "agent"
    parts = [
        convergence_stats(g, np.random.default_rng(seed))
        for _, g in conv.groupby(["world", key], sort=False)
    ]
    return pd.concat(parts, ignore_index=True)


def speedup_table(stats: pd.DataFrame, worlds: Any, reference: str = "TRA") -> pd.DataFrame:
    """:func:`convergence_stats` with each world's budget and each condition's speed-up.

    ``speedup = censored_mean(reference) / censored_mean(condition)`` in the same world: how
    many times fewer learning steps than the reference a condition needs (> 1 faster, < 1
    slower). Means over converged runs depend on the budget (a larger one lets slow runs
    converge and enter the mean), hence the ``budget`` column beside them. Where the reference
    did not always converge its censored mean is a lower bound, and so is the speed-up of a
    condition that always converged.

    Args:
        stats: Output of :func:`convergence_stats`.
        worlds: The worlds run (``WorldSpec`` s, for their budgets).
        reference: The condition to compare with (default TRA).

    Returns:
        Columns ``world, budget, condition, runs, converged_runs, mean, median,
        censored_mean, speedup`` (``speedup`` NaN where the world lacks the reference).
    """
    budgets = {spec.key: int(spec.budget) for spec in worlds}
    ref = stats[stats["condition"] == reference].set_index("world")["censored_mean"]
    out = stats.assign(
        budget=stats["world"].map(budgets),
        speedup=stats["world"].map(ref) / stats["censored_mean"],
    )
    cols = ["world", "budget", "condition", "runs", "converged_runs", "mean", "median"]
    return out[[*cols, "censored_mean", "speedup"]].reset_index(drop=True)


def with_censored_medians(
    table: pd.DataFrame, conv: pd.DataFrame, reference: str = "TRA"
) -> pd.DataFrame:
    """:func:`speedup_table` with each condition's censored median and the speed-up by it.

    The censored median is the median over all runs of a condition, a run that did not converge
    counted at the learning steps it used (its budget), as in the censored mean. Unlike a mean,
    it is the true median whenever more than half of the runs converged: the unconverged runs
    lie above it whatever their true convergence steps, so it does not depend on the budget
    (``median_exact``). Otherwise it is only a lower bound on the true median.
    ``speedup_median = censored_median(reference) / censored_median(condition)`` in the same
    world: > 1 faster than the reference in a typical run, < 1 slower. It is a lower bound
    where only the reference's median is a bound, an upper bound where only the condition's
    is, and NaN where both are (the reference's own row stays 1).

    Args:
        table: Output of :func:`speedup_table` (or :func:`convergence_stats`).
        conv: Output of :func:`convergence` for the same runs.
        reference: The condition to compare with (default TRA).

    Returns:
        ``table`` with the columns ``censored_median``, ``median_exact`` and
        ``speedup_median`` appended (``speedup_median`` NaN where the world lacks the
        reference).
    """
    key = "condition" if "condition" in conv else "agent"
    steps = conv["convergence_step"].fillna(conv["steps_taken"].astype(float))
    grouped = conv.assign(_steps=steps).groupby(["world", key], sort=False)
    medians = grouped["_steps"].median()
    exact = grouped["converged"].sum() > grouped["converged"].size() / 2
    pairs = list(zip(table["world"], table["condition"], strict=True))
    median = pd.Series([float(medians[p]) for p in pairs], index=table.index)
    ref = {w: medians.get((w, reference), np.nan) for w in table["world"].unique()}
    ref_exact = {w: bool(exact.get((w, reference), False)) for w in ref}
    is_exact = pd.Series([bool(exact[p]) for p in pairs], index=table.index)
    speedup = table["world"].map(ref) / median
    unknown = ~is_exact & ~table["world"].map(ref_exact) & (table["condition"] != reference)
    return table.assign(
        censored_median=median,
        median_exact=is_exact,
        speedup_median=speedup.mask(unknown),
    )


def _index_of(spec: gw.WorldSpec) -> int:
    """The world's index in the seed streams: its place among the paper's worlds (else 0)."""
    keys = [size for size, _, _ in gw.PAPER_WORLDS]
    return keys.index(spec.key) if spec.key in keys else 0


def weight_sweep(
    spec: gw.WorldSpec,
    w_oa: tuple[float, ...] = (0.0, 0.5, 1.0, 2.0, 4.0),
    w_gh: tuple[float, ...] = (0.0, 0.5, 1.0, 2.0, 4.0),
    config: gw.GridConfig | None = None,
    seed: int = 0,
) -> pd.DataFrame:
    """Convergence over a grid of fixed mixture weights ``(w_0 = 1, w_OA, w_GH)``.

    Each cell is a fixed-weight agent run by the grid-world experiment's fast form with its
    seeds; ``(0, 0)`` is the tabula rasa agent.

    Returns:
        Columns ``w_oa, w_gh, runs, converged_runs, mean, median, censored_mean``.
    """
    conds = tuple(
        Condition(f"{a:g}|{b:g}", _OAGH, (1.0, float(a), float(b))) for a in w_oa for b in w_gh
    )
    results, _ = run_conditions([spec], conds, config, seed, world_indices=(_index_of(spec),))
    rows = []
    for cond, g in convergence(results).groupby("condition", sort=False):
        a, b = (float(v) for v in cond.split("|"))
        c = g.loc[g["converged"], "convergence_step"]
        rows.append(
            {
                "w_oa": a,
                "w_gh": b,
                "runs": len(g),
                "converged_runs": int(g["converged"].sum()),
                "mean": float(c.mean()) if len(c) else float("nan"),
                "median": float(c.median()) if len(c) else float("nan"),
                "censored_mean": float(
                    g["convergence_step"].fillna(g["steps_taken"].astype(float)).mean()
                ),
            }
        )
    return pd.DataFrame(rows)


def temperature_sweep(
    spec: gw.WorldSpec,
    temperatures: tuple[float, ...] = (0.05, 0.1, 0.3, 1.0),
    conditions: tuple[Condition, ...] = (PAPER_CONDITIONS[2], PAPER_CONDITIONS[3]),
    config: gw.GridConfig | None = None,
    seed: int = 0,
) -> pd.DataFrame:
    """Convergence as goal homing's temperature ``T`` varies (``gh_temperature = T``).

    Returns:
        The convergence table (``world, condition, run, converged, convergence_step, ...``)
        with a ``temperature`` column.
    """
    config = gw.GridConfig() if config is None else config
    frames = []
    for temp in temperatures:
        cfg = replace(config, gh_temperature=float(temp))
        results, _ = run_conditions([spec], conditions, cfg, seed, world_indices=(_index_of(spec),))
        frames.append(convergence(results).assign(temperature=float(temp)))
    return pd.concat(frames, ignore_index=True)


def rule_comparison(
    spec: gw.WorldSpec,
    conditions: tuple[Condition, ...] = PAPER_CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
) -> pd.DataFrame:
    """Convergence of fixed-weight conditions under both selection rules (Sec. 4.2.1).

    Goal homing is learned with ``config`` (its own rule) in both cases; only the agents'
    rule changes.

    Returns:
        The convergence table with a ``rule`` column (``"sample"``, ``"epsilon_greedy"``).
    """
    config = gw.GridConfig() if config is None else config
    frames = []
    for rule in ("sample", "epsilon_greedy"):
        cfg = replace(config, rule=rule)
        results, _ = run_conditions(
            [spec], conditions, cfg, seed, world_indices=(_index_of(spec),), skill_config=config
        )
        frames.append(convergence(results).assign(rule=rule))
    return pd.concat(frames, ignore_index=True)


#: Memo of :func:`rule_comparison_cached`: one convergence table per world x condition x rule.
_RULE_CACHE: dict[tuple, pd.DataFrame] = {}


def rule_comparison_cached(
    spec: gw.WorldSpec,
    conditions: tuple[Condition, ...] = PAPER_CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    rules: tuple[str, ...] = ("sample", "epsilon_greedy"),
) -> pd.DataFrame:
    """:func:`rule_comparison`, the same rows, each condition x rule computed once per session.

    Run ``r`` depends only on the world, the condition, the agents' rule, ``config`` (goal
    homing is learned with it) and the seed, so a notebook and the checker that recomputes one
    of its outcomes (e.g. the TRA under sampling alone, ``rules=("sample",)``) share the runs.

    Args:
        spec: The world.
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``); goal homing is learned with it.
        seed: Base seed.
        rules: The agents' rules, in the order of the returned rows.

    Returns:
        The convergence table with a ``rule`` column, as :func:`rule_comparison` (a new frame).
    """
    config = gw.GridConfig() if config is None else config
    index = _index_of(spec)
    frames = []
    for rule in rules:
        cfg = replace(config, rule=rule)
        for cond in conditions:
            key = (spec, index, cond, cfg, config, int(seed))
            if key not in _RULE_CACHE:
                results, _ = run_conditions(
                    [spec], (cond,), cfg, seed, world_indices=(index,), skill_config=config
                )
                _RULE_CACHE[key] = convergence(results)
            frames.append(_RULE_CACHE[key].assign(rule=rule))
    return pd.concat(frames, ignore_index=True)


def figure_convergence(conv: pd.DataFrame, world: str, conditions: list[str] | None = None) -> Any:
    """Strip plot (and box) of the convergence steps of each condition in one world.

    Runs that did not converge are drawn as crosses at the top, at the budget.

    Args:
        conv: Output of :func:`convergence`.
        world: Which world.
        conditions: Which conditions, in order (default all in the table).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    key = "condition" if "condition" in conv else "agent"
    sub = conv[conv["world"] == world]
    names = conditions or list(dict.fromkeys(sub[key]))
    top = float(sub["steps_taken"].max())
    fig, ax = plt.subplots(figsize=(max(5.0, 0.75 * len(names) + 2.0), 4.0))
    jitter = np.random.default_rng(0)
    data = []
    failed_drawn = False
    for i, name in enumerate(names):
        g = sub[sub[key] == name]
        c = g.loc[g["converged"], "convergence_step"].to_numpy()
        data.append(c if c.size else np.array([np.nan]))
        ax.scatter(i + jitter.uniform(-0.15, 0.15, c.size), c, s=10, alpha=0.6, color="tab:blue")
        n_fail = int((~g["converged"]).sum())
        if n_fail:
            label = None if failed_drawn else "not converged (at the budget)"
            failed_drawn = True
            x = i + jitter.uniform(-0.15, 0.15, n_fail)
            ax.scatter(x, np.full(n_fail, top), marker="x", color="tab:red", s=18, label=label)
    ax.boxplot(
        [d[~np.isnan(d)] for d in data], positions=range(len(names)), widths=0.5, showfliers=False
    )
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right")
    ax.set_yscale("log")
    ax.set_ylabel("convergence step (learning steps, log)")
    ax.set_title(f"{world}: convergence steps per run")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower right")
    fig.tight_layout()
    return fig


def figure_convergence_censored(
    conv: pd.DataFrame, world: str, conditions: list[str] | None = None
) -> Any:
    """Box and strip plot of every run, a run that did not converge counted at its budget.

    Where :func:`figure_convergence` draws each box over the converged runs only (so a
    condition that rarely converges can look fast), each box here spans all runs of its
    condition, an unconverged run counted at the learning steps it used: the distribution
    whose mean is the censored mean. Unconverged runs are red crosses, and each label says how
    many runs converged (``"TRA 4/10"``).

    Args:
        conv: Output of :func:`convergence`.
        world: Which world.
        conditions: Which conditions, in order (default all in the table).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    key = "condition" if "condition" in conv else "agent"
    sub = conv[conv["world"] == world]
    names = conditions or list(dict.fromkeys(sub[key]))
    fig, ax = plt.subplots(figsize=(max(5.0, 0.75 * len(names) + 2.0), 4.2))
    jitter = np.random.default_rng(0)
    data, labels, drawn = [], [], set()
    for i, name in enumerate(names):
        g = sub[sub[key] == name]
        ok = g["converged"].to_numpy(dtype=bool)
        steps = g["convergence_step"].fillna(g["steps_taken"].astype(float)).to_numpy(float)
        data.append(steps if steps.size else np.array([np.nan]))
        labels.append(f"{name} {int(ok.sum())}/{len(g)}")
        for mask, style, label in (
            (ok, {"s": 10, "alpha": 0.6, "color": "tab:blue"}, "converged"),
            (~ok, {"s": 18, "marker": "x", "color": "tab:red"}, "not converged (at its budget)"),
        ):
            if mask.any():
                x = i + jitter.uniform(-0.15, 0.15, int(mask.sum()))
                shown = None if label in drawn else label
                drawn.add(label)
                ax.scatter(x, steps[mask], label=shown, **style)
    ax.boxplot(data, positions=range(len(names)), widths=0.5, showfliers=False)
    ax.set_xticks(range(len(names)), labels, rotation=45, ha="right")
    ax.set_yscale("log")
    ax.set_ylabel("convergence step, or budget (log)")
    ax.set_title(f"{world}: every run (label: converged / runs)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig


def figure_sweep(table: pd.DataFrame, x: str, title: str = "", log_x: bool = True) -> Any:
    """Censored mean convergence step against a swept setting, one line per world x condition.

    Args:
        table: A convergence table with a column ``x`` (e.g. from :func:`temperature_sweep`).
        x: The swept column (``"temperature"``).
        title: Figure title.
        log_x: Log scale on the x axis.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    key = "condition" if "condition" in table else "agent"
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    for (world, cond), g in table.groupby(["world", key], sort=False):
        g = g.assign(c=g["convergence_step"].fillna(g["steps_taken"].astype(float)))
        m = g.groupby(x)["c"].mean()
        ax.plot(m.index, m.to_numpy(), marker="o", label=f"{world} {cond}")
    if log_x:
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel("mean convergence step (censored)")
    ax.set_title(title or f"convergence vs {x}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def sweep_stats(table: pd.DataFrame, x: str, rng: np.random.Generator) -> pd.DataFrame:
    """Censored mean and its 95% bootstrap interval per world x condition x swept value.

    The censored mean counts a run that did not converge at the steps it used (its budget), as
    in :func:`convergence_stats`; the interval is :func:`bootstrap_ci` of those per-run values.

    Args:
        table: A convergence table with a column ``x`` (e.g. from :func:`temperature_sweep`).
        x: The swept column (``"temperature"``).
        rng: Generator of the bootstrap.

    Returns:
        Columns ``world, condition, x, runs, converged_runs, censored_mean, ci_low, ci_high``.
    """
    key = "condition" if "condition" in table else "agent"
    rows = []
    for (world, cond, value), g in table.groupby(["world", key, x], sort=False):
        c = g["convergence_step"].fillna(g["steps_taken"].astype(float))
        low, high = bootstrap_ci(c, rng)
        rows.append(
            {
                "world": world,
                "condition": cond,
                x: value,
                "runs": int(len(g)),
                "converged_runs": int(g["converged"].sum()),
                "censored_mean": float(c.mean()),
                "ci_low": low,
                "ci_high": high,
            }
        )
    return pd.DataFrame(rows)


def sweep_stats_seeded(table: pd.DataFrame, x: str, seed: int = 0) -> pd.DataFrame:
    """:func:`sweep_stats` with each group's bootstrap drawn from a fresh ``default_rng(seed)``.

    The interval of a world x condition x swept value then depends only on its runs, as in
    :func:`convergence_stats_seeded`: the same runs get the same interval in both tables.

    Args:
        table: A convergence table with a column ``x`` (e.g. from :func:`temperature_sweep`).
        x: The swept column (``"temperature"``, ``"rule"``).
        seed: Seed of every group's generator.

    Returns:
        The columns of :func:`sweep_stats`.
    """
    key = "condition" if "condition" in table else "agent"
    parts = [
        sweep_stats(g, x, np.random.default_rng(seed))
        for _, g in table.groupby(["world", key, x], sort=False)
    ]
    return pd.concat(parts, ignore_index=True)


def figure_sweep_ci(
    table: pd.DataFrame,
    x: str,
    title: str = "",
    log_x: bool = True,
    rng: np.random.Generator | None = None,
) -> Any:
    """:func:`figure_sweep` with a 95% bootstrap interval bar on every censored mean.

    Lines are shifted a little along ``x`` so that their bars do not hide each other.

    Args:
        table: A convergence table with a column ``x`` (e.g. from :func:`temperature_sweep`).
        x: The swept column (``"temperature"``).
        title: Figure title.
        log_x: Log scale on the x axis.
        rng: Generator of the bootstrap (default ``default_rng(0)``).

    Returns:
        The matplotlib Figure.
    """
    stats = sweep_stats(table, x, np.random.default_rng(0) if rng is None else rng)
    return figure_stats_ci(stats, x, title, log_x)


def figure_stats_ci(stats: pd.DataFrame, x: str, title: str = "", log_x: bool = True) -> Any:
    """The figure of :func:`figure_sweep_ci` drawn from a table of censored means and intervals.

    Args:
        stats: Output of :func:`sweep_stats` or :func:`sweep_stats_seeded` (the figure shows
            exactly the numbers of that table).
        x: The swept column (``"temperature"``).
        title: Figure title.
        log_x: Log scale on the x axis.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    groups = list(stats.groupby(["world", "condition"], sort=False))
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    for k, ((world, cond), g) in enumerate(groups):
        shift = 1.0 + 0.04 * (k - (len(groups) - 1) / 2)
        xs = g[x].to_numpy(float) * shift if log_x else g[x].to_numpy(float) + (shift - 1.0)
        mean = g["censored_mean"].to_numpy()
        err = np.vstack([mean - g["ci_low"].to_numpy(), g["ci_high"].to_numpy() - mean])
        ax.errorbar(xs, mean, yerr=err, marker="o", capsize=3, label=f"{world} {cond}")
    if log_x:
        ax.set_xscale("log")
    values = sorted(float(v) for v in stats[x].unique())
    ax.set_xticks(values, [f"{v:g}" for v in values])
    ax.set_yscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel("mean convergence step (censored)")
    ax.set_title(title or f"convergence vs {x}, 95% bootstrap intervals")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def figure_weight_heatmap(sweep: pd.DataFrame, title: str = "") -> Any:
    """Heat map of the mean convergence step over ``w_OA x w_GH`` (log colour scale).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    table = sweep.pivot(index="w_oa", columns="w_gh", values="mean")
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    im = ax.imshow(table.to_numpy(), origin="lower", cmap="viridis_r", norm=LogNorm())
    ax.set_xticks(range(table.shape[1]), [f"{v:g}" for v in table.columns])
    ax.set_yticks(range(table.shape[0]), [f"{v:g}" for v in table.index])
    ax.set_xlabel("w_GH")
    ax.set_ylabel("w_OA")
    values = table.to_numpy()
    middle = float(np.exp(np.nanmean(np.log(values)))) if np.any(values > 0) else 0.0
    for i in range(table.shape[0]):
        for j in range(table.shape[1]):
            v = values[i, j]
            ax.text(
                j,
                i,
                "-" if np.isnan(v) else f"{v:,.0f}",
                ha="center",
                va="center",
                fontsize=7,
                color="w" if v > middle else "k",
            )
    fig.colorbar(im, ax=ax, label="mean convergence step")
    ax.set_title(title or "mean convergence step (w_0 = 1)")
    fig.tight_layout()
    return fig


def figure_weight_heatmap_censored(sweep: pd.DataFrame, title: str = "") -> Any:
    """:func:`figure_weight_heatmap` of the censored mean (a run not converged at its budget).

    Returns:
        The matplotlib Figure.
    """
    fig = figure_weight_heatmap(
        sweep.assign(mean=sweep["censored_mean"]),
        title or "censored mean convergence step (w_0 = 1)",
    )
    fig.axes[-1].set_ylabel("censored mean convergence step")
    return fig


#: The agents of :func:`cliff_walking_comparison`.
CLIFF_AGENTS = ("learner alone", "fixed 1:1", "adaptive")


def cliff_walking_comparison(
    skill_fn: Any,
    episodes: int = 120,
    seeds: int = 6,
    alpha: float = 0.5,
    gamma: float = 0.95,
    epsilon: float = 0.0,
    max_episode_steps: int = 200,
    agents: tuple[str, ...] = CLIFF_AGENTS,
) -> pd.DataFrame:
    """The ECM on Gymnasium's CliffWalking-v1 with a skill given as a plain function.

    Three agents, each a :class:`~priorlab.learners.tabular.QLearner` with replay: the learner
    alone (``Mixture([1])``), the learner mixed 1:1 with the skill (``Mixture([1, 1])``, the
    paper's fixed weights), and the same with :class:`~priorlab.ecm.adaptive.AdaptiveMixture`
    (:class:`~priorlab.ecm.adaptive.AdaptiveECMAgent`). Seed ``k`` of every agent uses
    ``default_rng(k)``; episodes are truncated at ``max_episode_steps``.

    Args:
        skill_fn: Observation -> action (a deterministic controller), wrapped in
            :class:`~priorlab.skills.base.FunctionSkill`.
        episodes: Episodes per run.
        seeds: Runs per agent.
        alpha: Step size of Eq. (1).
        gamma: Discount factor.
        epsilon: Exploration rate of the learner's own epsilon-greedy ``p_0`` (default 0: with
            ``q0 = 0`` and rewards that are all negative, the greedy learner already explores,
            optimistically).
        max_episode_steps: Truncation of an episode.
        agents: Which of :data:`CLIFF_AGENTS` to run (default all; an agent's runs do not
            depend on the others').

    Returns:
        Columns ``agent, seed, episode, return, length``.

    Raises:
        ValueError: For ``episodes`` or ``seeds`` below 1, or an unknown agent.
    """
    import gymnasium

    from priorlab.agent import ECMAgent, run_episodes
    from priorlab.ecm.adaptive import AdaptiveECMAgent
    from priorlab.skills.base import FunctionSkill

    if int(episodes) < 1 or int(seeds) < 1:
        raise ValueError(f"episodes and seeds must be >= 1; got {episodes}, {seeds}")
    unknown = [a for a in agents if a not in CLIFF_AGENTS]
    if unknown or not agents:
        raise ValueError(f"agents must be some of {CLIFF_AGENTS}; got {agents!r}")
    frames = []
    for name in (a for a in CLIFF_AGENTS if a in agents):
        for seed in range(int(seeds)):
            env = gymnasium.make("CliffWalking-v1", max_episode_steps=max_episode_steps)
            n_s, n_a = env.observation_space.n, env.action_space.n
            learner = QLearner(n_s, n_a, alpha=alpha, gamma=gamma, replay=True)
            skill = [FunctionSkill(skill_fn, n_a, "skill")]
            if name == "learner alone":
                agent = ECMAgent(learner, Mixture([1.0]), [], epsilon=epsilon)
            elif name == "fixed 1:1":
                agent = ECMAgent(learner, Mixture([1.0, 1.0]), skill, epsilon=epsilon)
            else:
                ecm = AdaptiveMixture([1.0, 1.0], n_states=n_s)
                agent = AdaptiveECMAgent(learner, ecm, skill, epsilon=epsilon)
            frame = run_episodes(env, agent, int(episodes), np.random.default_rng(seed))
            frames.append(frame.assign(agent=name, seed=seed))
    out = pd.concat(frames, ignore_index=True)
    return out[["agent", "seed", "episode", "return", "length"]]


def figure_cliff(
    frame: pd.DataFrame, window: int = 5, ylim: tuple[float, float] = (-900.0, 0.0)
) -> Any:
    """Return per learning episode (mean over seeds, moving average over ``window``), per agent.

    Each agent gets its own line style, so that lines lying on top of each other stay visible.

    Args:
        frame: Rows of the CliffWalking runs (``agent``, ``episode``, ``return``).
        window: Moving-average window in episodes.
        ylim: Range of the return axis (the default shows the early falls off the cliff).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    styles = ["-", "--", ":", "-."]
    for k, (name, g) in enumerate(frame.groupby("agent", sort=False)):
        mean = g.groupby("episode")["return"].mean()
        ax.plot(
            mean.index,
            mean.rolling(window, min_periods=1).mean(),
            label=name,
            linestyle=styles[k % len(styles)],
            linewidth=2.0,
        )
    ax.set_xlabel("learning episode")
    ax.set_ylabel(f"return (mean over seeds, {window}-episode average)")
    ax.set_ylim(*ylim)
    ax.set_title("CliffWalking-v1: a plain-function skill mixed by the ECM")
    ax.legend()
    fig.tight_layout()
    return fig


def summarise(results: pd.DataFrame) -> dict[str, Any]:
    """Per world and condition: ``convergence_steps_mean``, ``converged_runs``, ``runs``, ...

    Means and medians are over converged runs (``None`` if none converged).
    ``convergence_steps_censored_mean`` counts a run that did not converge at the steps it used
    (its budget): a lower bound on the true mean, fair to compare across conditions.
    """
    conv = convergence(results)
    out: dict[str, Any] = {}
    for world, g in conv.groupby("world", sort=False):
        entry: dict[str, Any] = {
            "optimal_path_length": int(results.loc[results["world"] == world, "optimal"].iloc[0])
        }
        for cond, a in g.groupby("condition", sort=False):
            c = a.loc[a["converged"], "convergence_step"]
            censored = a["convergence_step"].fillna(a["steps_taken"].astype(float))
            entry[cond] = {
                "convergence_steps_mean": None if c.empty else float(c.mean()),
                "convergence_steps_censored_mean": float(censored.mean()),
                "convergence_steps_median": None if c.empty else float(c.median()),
                "converged_runs": int(a["converged"].sum()),
                "runs": int(len(a)),
                "budget_steps_max": int(a["steps_taken"].max()),
            }
        out[world] = entry
    return out


def reproduce(
    out_dir: Path,
    options: ReproduceOptions,
    progress: Any = quiet,
    sizes: tuple[tuple[str, int, int], ...] | None = None,
) -> dict[str, Any]:
    """Run every condition on both worlds; write ``out_dir/ablations/``.

    Writes ``results.csv`` (run x evaluation), ``convergence.csv`` (one row per run), one
    strip-plot figure per world and ``summary.json`` (per world and condition:
    ``convergence_steps_mean``, ``converged_runs``, ``runs``). Runs and budgets are
    :data:`ABLATION_WORLDS` (30 runs of 300k steps on 10x10, 10 of 1M on 25x25);
    ``options.runs`` sets the runs of both worlds.

    Args:
        out_dir: The output folder (``ablations/`` is made inside it).
        options: Seed and runs.
        progress: Progress callback.
        sizes: ``(size, runs, budget)`` per world (default :data:`ABLATION_WORLDS`).

    Returns:
        The summary.
    """
    from priorlab.io import ensure_dir, write_csv, write_figure, write_json

    config = gw.GridConfig()
    worlds = paper_worlds(options.runs, sizes or ABLATION_WORLDS)
    results, _ = run_conditions(worlds, CONDITIONS, config, options.seed, progress)
    folder = ensure_dir(Path(out_dir) / NAME)
    conv = convergence(results)
    write_csv(folder / "results.csv", results)
    write_csv(folder / "convergence.csv", conv)
    summary = summarise(results)
    figures = {}
    for spec in worlds:
        name = f"convergence_{spec.key}.png"
        write_figure(folder / name, figure_convergence(conv, spec.key))
        figures[spec.key] = f"{NAME}/{name}"
    summary["figures"] = figures
    summary["conditions"] = [asdict(c) for c in CONDITIONS]
    summary["config"] = asdict(config)
    summary["budgets"] = {spec.key: spec.budget for spec in worlds}
    summary["seed"] = options.seed
    write_json(folder / "summary.json", summary)
    return summary


def _fmt(entry: dict[str, Any] | None) -> str:
    if not entry:
        return "-"
    mean = entry["convergence_steps_mean"]
    text = "never" if mean is None else f"{mean:,.0f}"
    censored = entry["convergence_steps_censored_mean"]
    return f"{text} ({entry['converged_runs']}/{entry['runs']}; >= {censored:,.0f})"


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for report.md: each condition's mean convergence step, both worlds, a reading."""
    sizes = [k for k in ("10x10", "25x25") if k in summary]
    names = [c["name"] for c in summary.get("conditions", [])] or [
        k for k in summary[sizes[0]] if isinstance(summary[sizes[0]][k], dict)
    ]
    descr = {c["name"]: c.get("description", "") for c in summary.get("conditions", [])}
    lines = [
        "## Ablations and beyond the paper (Sec. 6)",
        "",
        "Same protocol, settings and seeds as the grid-world experiment. Each cell: mean "
        "convergence step over converged runs (converged runs / runs; censored mean, counting "
        "a run that did not converge at its budget, a lower bound); 'never' if no run "
        "converged within the budget.",
        "",
        "| condition | what | " + " | ".join(sizes) + " |",
        "| --- | --- | " + " | ".join("---:" for _ in sizes) + " |",
    ]
    for name in names:
        cells = " | ".join(_fmt(summary[s].get(name)) for s in sizes)
        lines.append(f"| {name} | {descr.get(name, '')} | {cells} |")
    lines.append("")
    for key, path in summary.get("figures", {}).items():
        lines.append(f"![convergence steps, {key}]({path})")
    lines += ["", _reading(summary, sizes), "", _beside_the_paper(summary, paper, sizes), ""]
    return "\n".join(lines)


def _beside_the_paper(summary: dict[str, Any], paper: dict[str, Any], sizes: list[str]) -> str:
    """The paper's only comparable numbers (the pair's speed-up), beside ours."""
    from priorlab.paper import format_fact

    facts = paper.get("gridworld", paper).get("sizes", {}) if isinstance(paper, dict) else {}
    bits = []
    for size in sizes:
        fact = facts.get(size, {}).get("ratio")
        tra, both = _mean(summary, size, "TRA"), _mean(summary, size, "OA+GH")
        if fact and tra and both:
            bits.append(f"{size}: paper {format_fact(fact)}, ours >= {tra / both:.1f}")
    budgets = summary.get("budgets", {})
    budget_text = ", ".join(f"{k}: {v:,} steps" for k, v in budgets.items())
    return (
        "The paper reports only the pair's speed-up over TRA ("
        + ("; ".join(bits) if bits else "see the grid-world section")
        + "), and no single-skill, bad-advice, adaptive or rival numbers: everything else in "
        "this table is new. Our budgets here are the ablations' own, smaller than the "
        f"grid-world experiment's ({budget_text or 'see summary.json'}), so TRA is censored more "
        "often and its ratios are looser lower bounds; our pair is slower in absolute steps "
        "than the paper's (see the grid-world section for why)."
    )


def _mean(summary: dict[str, Any], size: str, name: str) -> float | None:
    entry = summary.get(size, {}).get(name)
    return None if not entry else entry["convergence_steps_censored_mean"]


def _reading(summary: dict[str, Any], sizes: list[str]) -> str:
    """An honest sentence per world, computed from the censored means (lower bounds)."""
    parts = []
    for size in sizes:
        tra, both = _mean(summary, size, "TRA"), _mean(summary, size, "OA+GH")
        if not (tra and both):
            continue
        bits = [f"{size}: TRA / OA+GH = {tra / both:.1f}"]
        for name in ("OA", "GH", "ADAPT:OA+GH", "WALL", "ADAPT:WALL", "AVOID", "ADAPT:AVOID"):
            v = _mean(summary, size, name)
            if v:
                bits.append(f"TRA / {name} = {tra / v:.1f}")
        parts.append(", ".join(bits) + ".")
    return (
        "Speed-ups below use the censored means (a run that did not converge counts at its "
        "budget, so TRA's mean, and every ratio to it, is a lower bound). "
        + " ".join(parts)
        + " See notebooks/05-ablations.ipynb and notebooks/06-beyond-the-paper.ipynb for the "
        "distributions and the reading."
    )
