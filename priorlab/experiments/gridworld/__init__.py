"""Experiment ``gridworld``: skill mixing in the oriented grid world (Sec. 4.2, Figs. 11-14).

Two tabular Q-learners (Eq. (1)) with the paper's experience replay learn to go from S to G:
the tabula rasa agent (TRA) and the skill-based agent (SBA). Both choose their actions through
the mixture ECM of Sec. 4.2.1; the TRA's ECM has one source (its own distribution ``p_0``),
the SBA's three (``p_0``, obstacle avoidance, goal homing). Every other setting is shared.

The protocol (Sec. 4.2.3): learning steps are actions taken; every ``eval_every`` = 250 of
them the current greedy policy runs from S with uniform random tie-breaking and no learning,
and its number of steps to G is recorded (capped at ``eval_cap``). The optimal path length
comes from BFS on the model.

**Converged** (the one definition used everywhere): a run converges at the first evaluation
point from which every later evaluation of that run reaches G in the optimal number of steps;
its convergence step is that point's learning step. :func:`convergence_step` computes it.

Runs stop early only when the greedy policy is *certified*: every greedy path from S (every
way of breaking ties) is a shortest path and its Q-values equal the optimal ``V*``. With
``alpha = 1`` and ``q0 <= 0`` in a deterministic world, Q-values of non-strike actions only
rise toward ``Q*`` and never pass it, so a certified policy stays optimal for every later
evaluation: the rest of the run is known without running it (and the tests check this by
running on). Runs that are not certified run the whole budget.

Two forms compute the same thing: :func:`run_reference` (readable: a Gymnasium env, a
:class:`~priorlab.learners.tabular.QLearner`, a :class:`~priorlab.ecm.Mixture`, the skills) and
:func:`run_fast` (the numba kernel of :mod:`priorlab.experiments.gridworld.kernel`); for the
same seed they give exactly the same numbers.
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from priorlab.ecm.mixture import SELECTION_RULES, Mixture, check_weights
from priorlab.envs.gridworld import GridWorld, homing_map_text, map_path
from priorlab.experiments.common import ReproduceOptions, map_in_threads, quiet
from priorlab.experiments.gridworld import kernel
from priorlab.learners.tabular import QLearner
from priorlab.sampling import uniform_argmax
from priorlab.skills.base import Skill
from priorlab.skills.gridworld import GoalHoming, ObstacleAvoidance

__all__ = [
    "GridConfig",
    "AgentSpec",
    "WorldSpec",
    "AGENTS",
    "PAPER_WORLDS",
    "paper_world",
    "Setup",
    "prepare",
    "with_skill",
    "optimal_values",
    "certified",
    "evaluate_greedy",
    "greedy_path",
    "run_reference",
    "run_fast",
    "learn_homing_q",
    "learn_goal_homing",
    "run_experiment",
    "convergence_step",
    "convergence_table",
    "learning_curves",
    "summarise",
    "figure_14",
    "figure_converged",
    "reproduce",
    "report_section",
]

NAME = "gridworld"
P0_KINDS = ("greedy", "epsilon_greedy", "boltzmann")
STOP_RULES = ("certified", "never")


@dataclass(frozen=True)
class GridConfig:
    """Every setting of the grid-world experiment the paper leaves open, shared by TRA and SBA.

    Attributes:
        alpha: Step size of Eq. (1). 1 (our choice): the world is deterministic, so the newest
            target is exact; it also makes early stopping provably safe (module docstring).
        gamma: Discount factor; below 1 so that shorter paths are worth more (rewards are only
            +1 at G, -1 for a strike, 0 otherwise). With ``alpha = 1`` and ``q0 = 0`` every
            learned value is ``gamma ** k`` or a strike's ``-1 + gamma ** k``, whose order does
            not depend on ``gamma``: the learner's choices are the same for any ``gamma`` in
            ``(0, 1)``; only goal homing's Boltzmann probabilities change with it.
        q0: Initial Q-value. 0: nothing is known (the paper's "random walk" at first).
        p0: The learner's own distribution ``p_0^t(.|s)``: ``"greedy"`` (uniform over the
            actions of highest Q, so an unexplored state gives a uniform ``p_0``),
            ``"epsilon_greedy"`` (with ``p0_epsilon``) or ``"boltzmann"`` (GH's formula of
            Sec. 4.2.2 on the learner's own Q, temperature ``p0_temperature``).
        p0_epsilon: Epsilon of an epsilon-greedy ``p_0``; unused otherwise.
        p0_temperature: Temperature of a Boltzmann ``p_0``; unused otherwise.
        rule: Selection rule of the ECM (Sec. 4.2.1): ``"epsilon_greedy"`` (the paper's
            epsilon-greedy on ``p_ECM``: the greedy action of ``p_ECM``, ties uniform, except
            with probability ``epsilon`` a uniformly random action) or ``"sample"``.
        epsilon: Epsilon of the epsilon-greedy rule. 0.5 (our choice, see the notebook): less
            leaves the tabula rasa agent stuck for millions of steps on a slightly longer path.
        eval_every: Learning steps between evaluations (the paper's 250).
        eval_cap: Step cap of one evaluation run; a run that does not reach G records the cap.
        episode_cap: Step cap of a learning episode (then replay, and restart at S), or
            ``None`` for none: an episode lasts until G.
        stop: ``"certified"`` stops a run once its greedy policy is certified optimal (safe
            with ``alpha = 1`` and ``q0 <= 0`` only; otherwise treated as ``"never"``);
            ``"never"`` runs the whole budget.
        gh_temperature: Temperature of the goal-homing skill (the paper's 1).
        gh_max_steps: Learning-step limit of goal-homing training.
        workers: Threads running independent runs at once (``None``: one per core, at most 8).
    """

    alpha: float = 1.0
    gamma: float = 0.9
    q0: float = 0.0
    p0: str = "greedy"
    p0_epsilon: float = 0.0
    p0_temperature: float = 1.0
    rule: str = "epsilon_greedy"
    epsilon: float = 0.5
    eval_every: int = 250
    eval_cap: int = 1000
    episode_cap: int | None = None
    stop: str = "certified"
    gh_temperature: float = 1.0
    gh_max_steps: int = 5_000_000
    workers: int | None = None

    def __post_init__(self) -> None:
        for name in ("alpha", "gamma"):
            value = getattr(self, name)
            if not 0.0 < value <= 1.0:
                raise ValueError(f"{name} must lie in (0, 1]; got {value}")
        for name in ("epsilon", "p0_epsilon"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must lie in [0, 1]; got {value}")
        if not np.isfinite(self.q0):
            raise ValueError(f"q0 must be finite; got {self.q0}")
        if self.p0 not in P0_KINDS:
            raise ValueError(f"p0 must be one of {P0_KINDS}; got {self.p0!r}")
        if self.rule not in SELECTION_RULES:
            raise ValueError(f"rule must be one of {SELECTION_RULES}; got {self.rule!r}")
        if self.stop not in STOP_RULES:
            raise ValueError(f"stop must be one of {STOP_RULES}; got {self.stop!r}")
        for name in ("eval_every", "eval_cap", "gh_max_steps"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)}")
        if self.episode_cap is not None and int(self.episode_cap) < 1:
            raise ValueError(f"episode_cap must be >= 1 or None; got {self.episode_cap}")
        if not self.p0_temperature > 0:
            raise ValueError(f"p0_temperature must be > 0; got {self.p0_temperature}")
        if not self.gh_temperature > 0:
            raise ValueError(f"gh_temperature must be > 0; got {self.gh_temperature}")
        if self.workers is not None and int(self.workers) < 1:
            raise ValueError(f"workers must be >= 1 or None; got {self.workers}")

    @property
    def stops_early(self) -> bool:
        """Whether runs stop at the certificate (only where it is provably safe)."""
        return self.stop == "certified" and self.alpha == 1.0 and self.q0 <= 0.0


@dataclass(frozen=True)
class AgentSpec:
    """One agent: which skills its ECM mixes and with which weights.

    Attributes:
        name: Display name (``"TRA"``, ``"SBA"``, ...).
        skills: Names of the skills, sources 1..N (``"OA"``, ``"GH"``, or any name in the
            ``extra_skills`` given to :func:`run_experiment`).
        weights: ``w_0..w_N``; ``w_0`` is the learner's own distribution's weight.
    """

    name: str
    skills: tuple[str, ...] = ()
    weights: tuple[float, ...] = (1.0,)

    def __post_init__(self) -> None:
        check_weights(self.weights, len(self.skills) + 1)


#: The paper's two agents: identical but for the ECM's skills (equal weights, our choice).
AGENTS = (
    AgentSpec("TRA", (), (1.0,)),
    AgentSpec("SBA", ("OA", "GH"), (1.0, 1.0, 1.0)),
)


@dataclass(frozen=True)
class WorldSpec:
    """One world of the experiment.

    Attributes:
        key: Name in the summary (``"10x10"``).
        map_text: The target world's map.
        homing_text: The homing world's map (Fig. 13).
        runs: Independent runs per agent.
        budget: Learning steps per run, the same for every agent.
    """

    key: str
    map_text: str
    homing_text: str
    runs: int
    budget: int


def paper_world(size: str, runs: int, budget: int) -> WorldSpec:
    """The paper's world of ``size`` (``"10x10"`` or ``"25x25"``) from ``data/maps/``."""
    return WorldSpec(
        size,
        map_path(f"gridworld-{size}").read_text(encoding="utf-8"),
        map_path(f"homing-{size}").read_text(encoding="utf-8"),
        runs,
        budget,
    )


#: Sizes, runs and budgets of the paper's two worlds (runs from Sec. 4.2.3; budgets ours).
PAPER_WORLDS = (("10x10", 30, 1_000_000), ("25x25", 20, 3_000_000))


@dataclass
class Setup:
    """A world made ready for learning: its model, distances, optimal values and skills.

    Attributes:
        world: The target world.
        homing: The homing world.
        dist: Distance to G of every state (BFS on the model).
        v_star: Optimal value ``gamma ** (dist - 1)`` of every state.
        optimal: Optimal path length from S.
        skills: Skill name -> skill (``"OA"``, ``"GH"`` and any extra).
        tables: Skill name -> table ``p[s, a]`` over the world's states.
        gh_steps: Learning steps goal homing took.
    """

    world: GridWorld
    homing: GridWorld
    dist: np.ndarray
    v_star: np.ndarray
    optimal: int
    skills: dict[str, Skill] = field(default_factory=dict)
    tables: dict[str, np.ndarray] = field(default_factory=dict)
    gh_steps: int = 0


def optimal_values(dist: np.ndarray, gamma: float) -> np.ndarray:
    """``V*(s) = gamma ** (dist(s) - 1)`` (0 at G and where G is unreachable).

    Computed by repeated multiplication, ``gamma * (gamma * ... 1.0)``, the same operations an
    ``alpha = 1`` backup performs, so that learned values can be compared exactly.
    """
    top = int(dist.max()) if dist.size else 0
    level = np.zeros(top + 2)
    if top >= 1:
        level[1] = 1.0
    for d in range(2, top + 1):
        level[d] = gamma * level[d - 1]
    v = np.zeros(dist.shape[0])
    ok = dist > 0
    v[ok] = level[dist[ok]]
    return v


def certified(q: np.ndarray, world: GridWorld, dist: np.ndarray, v_star: np.ndarray) -> bool:
    """Whether every greedy path from S is shortest with exact values (the stopping certificate).

    Reference form of :func:`priorlab.experiments.gridworld.kernel.greedy_is_optimal`.
    """
    m = world.model
    seen = {m.start}
    todo = [m.start]
    while todo:
        s = todo.pop()
        best = q[s].max()
        if best != v_star[s]:
            return False
        for a in np.flatnonzero(q[s] == best):
            if m.terminal[s, a]:
                if dist[s] != 1:
                    return False
                continue
            s2 = int(m.next_state[s, a])
            if dist[s2] != dist[s] - 1:
                return False
            if s2 not in seen:
                seen.add(s2)
                todo.append(s2)
    return True


def evaluate_greedy(q: np.ndarray, world: GridWorld, rng: np.random.Generator, cap: int) -> int:
    """Run the greedy policy from S (ties uniformly at random), no learning (Sec. 4.2.3).

    Returns:
        Steps taken to enter G, or ``cap`` if it did not within ``cap`` steps.
    """
    m = world.model
    s = m.start
    for step in range(1, cap + 1):
        a = uniform_argmax(rng, q[s])
        if m.terminal[s, a]:
            return step
        s = int(m.next_state[s, a])
    return cap


def greedy_path(
    q: np.ndarray, world: GridWorld, rng: np.random.Generator, cap: int = 200
) -> tuple[list[int], bool]:
    """The states an evaluation run visits: the greedy policy from S, ties at random, no learning.

    Returns:
        ``(states, reached)``: the states in which an action was taken, S first (so
        ``len(states)`` actions were taken), and whether the last action entered G.
    """
    m = world.model
    s = m.start
    path = []
    for _ in range(cap):
        path.append(s)
        a = uniform_argmax(rng, q[s])
        if m.terminal[s, a]:
            return path, True
        s = int(m.next_state[s, a])
    return path, False


def run_reference(
    setup: Setup,
    agent: AgentSpec,
    config: GridConfig,
    rng: np.random.Generator,
    budget: int,
    world: GridWorld | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run, readable form: the algorithm's story top to bottom.

    Args:
        setup: The prepared world (its skills are used by name).
        agent: Which skills and weights the ECM uses.
        config: Shared settings.
        rng: The run's generator; every random choice draws from it.
        budget: Learning steps (actions taken).
        world: The world to act in (default ``setup.world``).

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)`` as :func:`run_fast`.
    """
    env = world or setup.world
    learner = QLearner(
        env.n_states, 3, alpha=config.alpha, gamma=config.gamma, q0=config.q0, replay=True
    )
    ecm = Mixture(agent.weights, rule=config.rule, epsilon=config.epsilon)
    skills = [setup.skills[name] for name in agent.skills]
    episode_cap = config.episode_cap or budget
    eval_t: list[int] = []
    eval_steps: list[int] = []
    s, _ = env.reset()
    t = ep_len = 0
    while True:
        if t % config.eval_every == 0:  # evaluate the greedy policy, no learning
            eval_t.append(t)
            eval_steps.append(evaluate_greedy(learner.q, env, rng, config.eval_cap))
            if config.stops_early and certified(learner.q, env, setup.dist, setup.v_star):
                break
        if t >= budget:
            break
        # the ECM mixes the learner's own distribution with the skills' (Sec. 4.2.1)
        p_sources = np.array([_p0_distribution(learner, s, config)] + [k(s) for k in skills])
        a = ecm.select(rng, p_sources)
        s_next, r, terminated, _, _ = env.step(a)
        learner.update(s, a, r, s_next, terminated)  # Eq. (1), remembered for replay
        t += 1
        ep_len += 1
        if terminated or ep_len >= episode_cap:
            learner.end_episode()  # replay the whole episode in reverse order
            s, _ = env.reset()
            ep_len = 0
        else:
            s = s_next
    return np.array(eval_t), np.array(eval_steps), learner.q, t


def _p0_distribution(learner: QLearner, s: int, config: GridConfig) -> np.ndarray:
    """The learner's own distribution ``p_0^t(.|s)`` chosen by ``config.p0``."""
    if config.p0 == "boltzmann":
        from priorlab.skills.gridworld import softmax

        return softmax(learner.q[s], config.p0_temperature)
    return learner.distribution(s, config.p0_epsilon if config.p0 == "epsilon_greedy" else 0.0)


def _codes(config: GridConfig) -> dict[str, Any]:
    p0_kind = {
        "greedy": kernel.P0_GREEDY,
        "epsilon_greedy": kernel.P0_EPSILON_GREEDY,
        "boltzmann": kernel.P0_BOLTZMANN,
    }
    return {
        "p0_kind": p0_kind[config.p0],
        "p0_parameter": config.p0_temperature if config.p0 == "boltzmann" else config.p0_epsilon,
        "rule": kernel.RULE_SAMPLE if config.rule == "sample" else kernel.RULE_EPSILON_GREEDY,
        "stop_rule": kernel.STOP_CERTIFIED if config.stops_early else kernel.STOP_NEVER,
    }


def _skill_stack(setup: Setup, agent: AgentSpec) -> np.ndarray:
    n = setup.world.n_states
    if not agent.skills:
        return np.zeros((0, n, 3))
    return np.ascontiguousarray(np.stack([setup.tables[name] for name in agent.skills]))


def run_fast(
    setup: Setup,
    agent: AgentSpec,
    config: GridConfig,
    rng: np.random.Generator,
    budget: int,
    world: GridWorld | None = None,
    dist: np.ndarray | None = None,
    v_star: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run, compiled form: exactly :func:`run_reference`, about 100x faster.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``: learning steps at each evaluation, steps to
        G there, the final Q-table, and the learning steps taken.
    """
    env = world or setup.world
    m = env.model
    codes = _codes(config)
    return kernel.run_agent(
        rng,
        m.next_state,
        m.reward,
        m.terminal,
        m.start,
        _skill_stack(setup, agent),
        np.asarray(agent.weights, dtype=float),
        float(config.alpha),
        float(config.gamma),
        float(config.q0),
        codes["p0_kind"],
        float(codes["p0_parameter"]),
        codes["rule"],
        float(config.epsilon),
        int(budget),
        int(config.eval_every),
        int(config.eval_cap),
        int(config.episode_cap or 0),
        setup.dist if dist is None else dist,
        setup.v_star if v_star is None else v_star,
        codes["stop_rule"],
    )


def learn_homing_q(
    homing: GridWorld,
    rng: np.random.Generator,
    config: GridConfig,
    max_steps: int,
    fast: bool = True,
) -> tuple[np.ndarray, int]:
    """Learn goal homing on the homing world (Fig. 13) with the tabula rasa agent.

    The learner is the tabular :class:`~priorlab.learners.tabular.QLearner` with replay (in the
    compiled form unless ``fast`` is False; both give the same table). Training stops at the
    first evaluation point where the greedy policy from S is certified optimal ("trained until
    the agent converged upon the optimal policy from the start position", Sec. 4.2.2); to make
    that check sound it always uses ``alpha = 1`` and ``q0 <= 0``.

    Returns:
        ``(q, steps)``: the Q-table and the learning steps used.

    Raises:
        ValueError: If the greedy policy is not certified optimal within ``max_steps``.
    """
    dist = homing.distance_to_goal()
    v_star = optimal_values(dist, config.gamma)
    setup = Setup(homing, homing, dist, v_star, int(dist[homing.start_state]))
    train = GridConfig(
        **{**asdict(config), "stop": "certified", "alpha": 1.0, "q0": min(config.q0, 0.0)}
    )
    _, _, q, steps = (run_fast if fast else run_reference)(setup, AGENTS[0], train, rng, max_steps)
    if not kernel.greedy_is_optimal(
        q, homing.model.next_state, homing.model.terminal, dist, homing.start_state, v_star, True
    ):
        raise ValueError(
            f"goal homing did not reach an optimal greedy policy from S within {max_steps} "
            "learning steps; raise gh_max_steps"
        )
    return q, steps


def learn_goal_homing(
    homing_world: GridWorld,
    rng: np.random.Generator,
    config: GridConfig | None = None,
    max_steps: int = 2_000_000,
    temperature: float = 1.0,
) -> GoalHoming:
    """Learn the GH skill on ``homing_world`` until the greedy policy is optimal from S.

    The learner is the tabula rasa agent of the experiment: the tabular Q-learner with the
    paper's replay, choosing actions by the config's ``p_0`` and selection rule (see
    :class:`GridConfig`; training always uses ``alpha = 1`` and ``q0 <= 0``, which make the
    stopping check sound). It stops at the first evaluation point where every greedy path from
    S (every way of breaking ties) is a shortest path with exact values (:func:`learn_homing_q`).
    The skill itself is made from the learned Q table
    (:class:`~priorlab.skills.gridworld.GoalHoming`); learning it is this experiment's job.

    Args:
        homing_world: The homing world (Fig. 13).
        rng: Random generator.
        config: A ``GridConfig``; default ``GridConfig()``.
        max_steps: Give up (``ValueError``) after this many learning steps.
        temperature: Temperature of the resulting skill.

    Returns:
        The learned skill; ``metadata`` records the world, the config and the steps used.

    Raises:
        ValueError: If the greedy policy is not optimal from S within ``max_steps``.
    """
    config = GridConfig() if config is None else config
    q, steps = learn_homing_q(homing_world, rng, config, max_steps)
    meta = {
        "skill": "GoalHoming",
        "homing_map": homing_world.map_text,
        "start_orientation": homing_world.start_orientation,
        "learning_steps": int(steps),
        "alpha": config.alpha,
        "gamma": config.gamma,
        "q0": config.q0,
    }
    return GoalHoming(q, temperature=temperature, metadata=meta)


def prepare(
    map_text: str,
    homing_text: str | None,
    config: GridConfig,
    rng: np.random.Generator,
    extra_skills: dict[str, Skill] | None = None,
) -> Setup:
    """Build the world, learn goal homing on its homing world, tabulate the skills.

    Args:
        map_text: The target world.
        homing_text: Its homing world; ``None`` derives it (interior obstacles cleared).
        config: Shared settings (GH is trained with them).
        rng: Generator for goal-homing training.
        extra_skills: More skills by name (any :class:`~priorlab.skills.base.Skill` over the
            world's state index), usable in an :class:`AgentSpec`.

    Returns:
        The setup.

    Raises:
        ValueError: If a map is bad, or the homing world differs in size, S or G.
    """
    world = GridWorld.from_text(map_text)
    homing = GridWorld.from_text(
        homing_text if homing_text is not None else homing_map_text(map_text)
    )
    if (homing.width, homing.height) != (world.width, world.height):
        raise ValueError(
            f"the homing world is {homing.width}x{homing.height}, the target world "
            f"{world.width}x{world.height}; they must have the same size"
        )
    if (homing.start_cell, homing.goal_cell) != (world.start_cell, world.goal_cell):
        raise ValueError("the homing world must have the same S and G as the target world")
    dist = world.distance_to_goal()
    v_star = optimal_values(dist, config.gamma)
    setup = Setup(world, homing, dist, v_star, int(dist[world.start_state]))
    q, steps = learn_homing_q(homing, rng, config, config.gh_max_steps)
    gh = GoalHoming(q, temperature=config.gh_temperature, metadata={"learning_steps": int(steps)})
    oa = ObstacleAvoidance(world)
    setup.skills = {"OA": oa, "GH": gh}
    setup.tables = {"OA": np.ascontiguousarray(oa.table()), "GH": np.ascontiguousarray(gh.table())}
    for name, skill in (extra_skills or {}).items():
        setup = with_skill(setup, name, skill)
    setup.gh_steps = int(steps)
    return setup


def with_skill(setup: Setup, name: str, skill: Skill) -> Setup:
    """A copy of ``setup`` with one more skill, tabulated over the world's states.

    Args:
        setup: A prepared world.
        name: The skill's name, for an :class:`AgentSpec`.
        skill: Any skill over the world's state index (e.g. a
            :class:`~priorlab.skills.base.FunctionSkill`).

    Returns:
        The new setup (``setup`` itself is unchanged).

    Raises:
        ValueError: If the skill does not give a distribution over 3 actions in a free state
            (the goal's states, never acted in, are skipped).
    """
    from priorlab.skills.base import check_distribution

    world = setup.world
    table = np.full((world.n_states, 3), 1.0 / 3.0)
    for s in range(world.n_states):
        if world.model.free[s] and world.decode(s)[:2] != world.goal_cell:
            table[s] = check_distribution(skill(s), 3, f"skill {name!r} at state {s}")
    return replace(
        setup,
        skills={**setup.skills, name: skill},
        tables={**setup.tables, name: np.ascontiguousarray(table)},
    )


def _run_seeds(
    seed: int, world_index: int
) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
    gh_seed, runs_seed = np.random.SeedSequence([seed, world_index]).spawn(2)
    return gh_seed, runs_seed


def run_experiment(
    worlds: tuple[WorldSpec, ...] | list[WorldSpec],
    config: GridConfig | None = None,
    agents: tuple[AgentSpec, ...] = AGENTS,
    seed: int = 0,
    fast: bool = True,
    progress: Any = quiet,
    extra_skills: dict[str, Skill] | None = None,
) -> tuple[pd.DataFrame, dict[str, Setup]]:
    """Run every agent on every world; one tidy row per run x evaluation point.

    Each world gets its own seed stream from ``SeedSequence([seed, world index])``: one child
    trains goal homing, the other is spawned into one stream per run; run ``r`` of every agent
    starts from the same stream (common random numbers).

    Args:
        worlds: The worlds.
        config: Shared settings (default ``GridConfig()``).
        agents: The agents (default TRA and SBA).
        seed: Base seed.
        fast: Use the compiled kernel (else the reference loop; identical numbers, slower).
        progress: Called with a message per world and agent.
        extra_skills: More skills by name for the agents to use.

    Returns:
        ``(results, setups)``: columns ``world, agent, run, t, steps, optimal, certified``
        (``certified`` marks a run stopped by the certificate) and the setup of each world.
    """
    config = GridConfig() if config is None else config
    frames = []
    setups: dict[str, Setup] = {}
    workers = config.workers or min(os.cpu_count() or 2, 8)
    runner = run_fast if fast else run_reference
    for index, spec in enumerate(worlds):
        gh_seed, runs_seed = _run_seeds(seed, index)
        setup = prepare(
            spec.map_text, spec.homing_text, config, np.random.default_rng(gh_seed), extra_skills
        )
        setups[spec.key] = setup
        run_seeds = runs_seed.spawn(spec.runs)
        for agent in agents:
            progress(f"{spec.key} {agent.name}: {spec.runs} runs, up to {spec.budget:,} steps each")

            def one(
                r: int,
                agent: AgentSpec = agent,
                spec: WorldSpec = spec,
                run_seeds: list[np.random.SeedSequence] = run_seeds,
            ) -> pd.DataFrame:
                rng = np.random.default_rng(run_seeds[r])
                eval_t, eval_steps, _, steps = runner(
                    setups[spec.key], agent, config, rng, spec.budget
                )
                return pd.DataFrame(
                    {
                        "world": spec.key,
                        "agent": agent.name,
                        "run": r,
                        "t": eval_t.astype(np.int64),
                        "steps": eval_steps.astype(np.int64),
                        "optimal": setups[spec.key].optimal,
                        "certified": bool(steps < spec.budget),
                    }
                )

            if fast and workers > 1:
                frames.extend(map_in_threads(one, range(spec.runs), workers))
            else:
                frames.extend(one(r) for r in range(spec.runs))
    return pd.concat(frames, ignore_index=True), setups


def convergence_step(t: np.ndarray, steps: np.ndarray, optimal: int) -> int | None:
    """The convergence step of one run: the first evaluation from which every later one is optimal.

    A run stopped at the certificate ends on an optimal evaluation, and every later one would
    be optimal too (module docstring), so its recorded series decides like a full one.

    Args:
        t: Learning steps of the evaluations, increasing.
        steps: Steps to G at those evaluations.
        optimal: The optimal path length.

    Returns:
        The learning step of that point, or ``None`` if the last evaluation is not optimal
        (the run did not converge within its budget).
    """
    t = np.asarray(t)
    ok = np.asarray(steps) == optimal
    if ok.size == 0 or not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    return int(t[0] if bad.size == 0 else t[bad[-1] + 1])


def convergence_table(results: pd.DataFrame) -> pd.DataFrame:
    """One row per world x agent x run: ``converged`` and ``convergence_step`` (``NaN`` if not)."""
    rows = []
    for (world, agent, run), g in results.groupby(["world", "agent", "run"], sort=False):
        g = g.sort_values("t")
        c = convergence_step(g["t"].to_numpy(), g["steps"].to_numpy(), int(g["optimal"].iloc[0]))
        rows.append(
            {
                "world": world,
                "agent": agent,
                "run": run,
                "converged": c is not None,
                "convergence_step": np.nan if c is None else float(c),
                "steps_taken": int(g["t"].iloc[-1]),
            }
        )
    return pd.DataFrame(rows)


def learning_curves(results: pd.DataFrame, world: str, every: int = 250) -> pd.DataFrame:
    """Mean steps-to-goal per agent on a common grid of learning steps, with a 95% band.

    A run stopped at the certificate counts as optimal for every later point (that is what
    the certificate proves); a run that used its whole budget ends the grid there.

    Returns:
        Columns ``agent, t, mean, low, high, runs``.
    """
    sub = results[results["world"] == world]
    t_max = int(sub["t"].max())
    grid = np.arange(0, t_max + every, every)
    out = []
    for agent, g in sub.groupby("agent", sort=False):
        mat = np.full((g["run"].nunique(), grid.size), np.nan)
        for i, (_, r) in enumerate(g.groupby("run")):
            idx = (r["t"].to_numpy() // every).astype(int)
            mat[i, idx] = r["steps"].to_numpy()
            last = idx.max()
            if bool(r["certified"].iloc[0]):
                mat[i, last + 1 :] = r["optimal"].iloc[0]
        n = np.sum(~np.isnan(mat), axis=0)
        mean = np.nanmean(np.where(n > 0, mat, 0.0), axis=0)
        sd = np.nanstd(np.where(n > 0, mat, 0.0), axis=0, ddof=1) if mat.shape[0] > 1 else 0.0
        half = 1.96 * np.asarray(sd) / np.sqrt(np.maximum(n, 1))
        out.append(
            pd.DataFrame(
                {
                    "agent": agent,
                    "t": grid,
                    "mean": mean,
                    "low": mean - half,
                    "high": mean + half,
                    "runs": n,
                }
            )
        )
    return pd.concat(out, ignore_index=True)


def summarise(results: pd.DataFrame, setups: dict[str, Setup] | None = None) -> dict[str, Any]:
    """Summary per world and agent: runs, converged runs, mean and median convergence step.

    ``ratio_mean`` is the TRA mean over the SBA mean (over converged runs); when some TRA runs
    did not converge it understates the gap (``ratio_is_lower_bound``). ``ratio_mean_floor``
    counts a run that did not converge as converging at its last step (a floor on its true
    step); ``ratio_median`` compares medians, which a few very slow runs do not dominate.
    """
    conv = convergence_table(results)
    summary: dict[str, Any] = {}
    for world, g in conv.groupby("world", sort=False):
        entry: dict[str, Any] = {
            "optimal_path_length": int(results.loc[results["world"] == world, "optimal"].iloc[0])
        }
        if setups and world in setups:
            entry["free_cells"] = setups[world].world.free_cells
            entry["reachable_pairs"] = setups[world].world.reachable_pairs()
            entry["goal_homing_learning_steps"] = setups[world].gh_steps
        for agent, a in g.groupby("agent", sort=False):
            c = a.loc[a["converged"], "convergence_step"]
            entry[agent] = {
                "runs": int(len(a)),
                "converged_runs": int(a["converged"].sum()),
                "convergence_steps_mean": None if c.empty else float(c.mean()),
                "convergence_steps_median": None if c.empty else float(c.median()),
                "convergence_steps_max": None if c.empty else float(c.max()),
                # runs that did not converge counted as converging at their last step: a floor
                "convergence_steps_mean_floor": float(
                    a["convergence_step"].fillna(a["steps_taken"].astype(float)).mean()
                ),
                "budget_steps_max": int(a["steps_taken"].max()),
            }
        tra, sba = entry.get("TRA"), entry.get("SBA")
        if tra and sba and tra["convergence_steps_mean"] and sba["convergence_steps_mean"]:
            entry["ratio_mean"] = tra["convergence_steps_mean"] / sba["convergence_steps_mean"]
            entry["ratio_is_lower_bound"] = tra["converged_runs"] < tra["runs"]
            entry["ratio_median"] = (
                tra["convergence_steps_median"] / sba["convergence_steps_median"]
            )
            entry["ratio_mean_floor"] = (
                tra["convergence_steps_mean_floor"] / sba["convergence_steps_mean_floor"]
            )
        summary[world] = entry
    return summary


def figure_14(results: pd.DataFrame, world: str, log: bool = True) -> Any:
    """Fig. 14: mean steps to G of the greedy policy vs learning steps, TRA and SBA, 95% band.

    Args:
        results: Output of :func:`run_experiment`.
        world: Which world (``"10x10"``).
        log: Log scales on both axes (the 25x25 TRA needs them).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    curves = learning_curves(results, world)
    optimal = int(results.loc[results["world"] == world, "optimal"].iloc[0])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    colours = {"TRA": "tab:red", "SBA": "tab:blue"}
    for agent, c in curves.groupby("agent", sort=False):
        if log:
            c = c[c["t"] > 0]  # the evaluation before any learning has no place on a log axis
        x = c["t"].to_numpy()
        ax.plot(x, c["mean"], label=agent, color=colours.get(agent))
        ax.fill_between(
            x, c["low"].clip(lower=optimal), c["high"], alpha=0.2, color=colours.get(agent)
        )
    ax.axhline(optimal, color="k", lw=0.8, ls="--", label=f"optimal ({optimal} steps)")
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("learning steps" + (" (log scale)" if log else ""))
    ax.set_ylabel("steps to goal of the greedy policy")
    n = results[results["world"] == world].groupby("agent")["run"].nunique().max()
    ax.set_title(f"Fig. 14 ({world}): mean over {n} runs, 95% band")
    ax.legend()
    fig.tight_layout()
    return fig


def figure_converged(results: pd.DataFrame, world: str) -> Any:
    """Fraction of runs converged (by the one definition) against learning steps, per agent.

    Shows what a mean hides: the tabula rasa agent's heavy tail of very slow runs.
    """
    import matplotlib.pyplot as plt

    conv = convergence_table(results[results["world"] == world])
    fig, ax = plt.subplots(figsize=(7, 3.2))
    colours = {"TRA": "tab:red", "SBA": "tab:blue"}
    for agent, c in conv.groupby("agent", sort=False):
        steps = np.sort(c["convergence_step"].dropna().to_numpy())
        frac = np.arange(1, steps.size + 1) / len(c)
        ax.step(
            np.r_[steps, c["steps_taken"].max()],
            np.r_[frac, frac[-1] if frac.size else 0],
            where="post",
            label=f"{agent} ({steps.size}/{len(c)} converged)",
            color=colours.get(agent),
        )
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("learning steps (log scale)")
    ax.set_ylabel("fraction of runs converged")
    ax.set_title(f"{world}: when each run converged")
    ax.legend(loc="lower right")
    fig.tight_layout()
    return fig


def _worlds_from_options(options: ReproduceOptions) -> tuple[WorldSpec, ...]:
    if options.map_file is None:
        return tuple(
            paper_world(size, options.runs or runs, budget) for size, runs, budget in PAPER_WORLDS
        )
    world = GridWorld.from_file(options.map_file)
    homing = None
    if options.homing_map_file is not None:
        homing = GridWorld.from_file(options.homing_map_file).map_text
    key = f"{world.width}x{world.height}"
    budget = PAPER_WORLDS[0][2] if world.free_cells <= 100 else PAPER_WORLDS[1][2]
    return (WorldSpec(key, world.map_text, homing, options.runs or 20, budget),)


def reproduce(out_dir: Path, options: ReproduceOptions, progress: Any = quiet) -> dict[str, Any]:
    """Run the experiment and write ``out_dir/gridworld/``: results.csv, Fig. 14s, summary.json.

    Returns:
        The summary.
    """
    from priorlab.io import ensure_dir, write_csv, write_figure, write_json

    config = GridConfig()
    worlds = _worlds_from_options(options)
    results, setups = run_experiment(worlds, config, seed=options.seed, progress=progress)
    folder = ensure_dir(Path(out_dir) / NAME)
    write_csv(folder / "results.csv", results)
    figures = {}
    for spec in worlds:
        name = f"figure_14_{spec.key}.png"
        write_figure(folder / name, figure_14(results, spec.key))
        figures[f"Fig. 14, {spec.key}"] = f"{NAME}/{name}"
        tail = f"converged_{spec.key}.png"
        write_figure(folder / tail, figure_converged(results, spec.key))
        figures[f"{spec.key} runs converged"] = f"{NAME}/{tail}"
    summary = summarise(results, setups)
    summary["figures"] = figures
    summary["config"] = asdict(config)
    summary["agents"] = [asdict(a) for a in AGENTS]
    summary["budgets"] = {spec.key: spec.budget for spec in worlds}
    summary["seed"] = options.seed
    write_json(folder / "summary.json", summary)
    return summary


def _fmt(value: float | None) -> str:
    return "not converged" if value is None else f"{value:,.0f}"


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for report.md: our convergence steps and ratios beside the paper's."""
    from priorlab.paper import format_fact

    facts = paper["gridworld"] if "gridworld" in paper else paper
    lines = [
        "## Grid world: skill mixing (Sec. 4.2, Fig. 14)",
        "",
        "A run converges at the first evaluation from which every later greedy evaluation from S "
        "takes the optimal number of steps; means and medians are over converged runs.",
        "",
        "| world | agent | runs | converged | mean steps | median steps | paper |",
        "| --- | --- | ---: | ---: | ---: | ---: | --- |",
    ]
    sizes = [k for k in summary if isinstance(summary[k], dict) and "TRA" in summary[k]]
    for key in sizes:
        entry = summary[key]
        paper_size = facts.get("sizes", {}).get(key, {})
        for agent in ("TRA", "SBA"):
            a = entry.get(agent)
            if not a:
                continue
            fact = paper_size.get(f"{agent}_convergence_steps")
            lines.append(
                f"| {key} | {agent} | {a['runs']} | {a['converged_runs']} | "
                f"{_fmt(a['convergence_steps_mean'])} | {_fmt(a['convergence_steps_median'])} | "
                f"{format_fact(fact) if fact else '-'} |"
            )
    lines += [
        "",
        "| world | TRA / SBA, means (ours) | medians (ours) | paper |",
        "| --- | ---: | ---: | --- |",
    ]
    for key in sizes:
        entry = summary[key]
        fact = facts.get("sizes", {}).get(key, {}).get("ratio")
        ratio = entry.get("ratio_mean")
        text = (
            "-"
            if ratio is None
            else f"{ratio:.1f}" + (" (lower bound)" if entry.get("ratio_is_lower_bound") else "")
        )
        median = entry.get("ratio_median")
        med = "-" if median is None else f"{median:.1f}"
        lines.append(f"| {key} | {text} | {med} | {format_fact(fact) if fact else '-'} |")
    lines.append("")
    for key, path in summary.get("figures", {}).items():
        lines.append(f"![{key}]({path})")
    lines += ["", *_differences(summary, sizes, facts)]
    return "\n".join(lines) + "\n"


def _differences(summary: dict[str, Any], sizes: list[str], facts: dict[str, Any]) -> list[str]:
    """Sentences saying where our numbers meet the paper's and where not, and why."""
    out = []
    for key in sizes:
        entry, paper_size = summary[key], facts.get("sizes", {}).get(key)
        if not paper_size:
            continue
        tra, sba = entry["TRA"], entry["SBA"]
        sba_fact, ratio_fact = paper_size["SBA_convergence_steps"], paper_size["ratio"]
        parts = []
        if sba["convergence_steps_mean"] is not None:
            within = sba["convergence_steps_mean"] < sba_fact["value"]
            parts.append(
                f"our SBA converges in {sba['convergence_steps_mean']:,.0f} steps on average, "
                + ("within" if within else "above")
                + f" the paper's {sba_fact['relation']} {sba_fact['value']:,}"
            )
        if tra["converged_runs"] < tra["runs"]:
            parts.append(
                f"{tra['runs'] - tra['converged_runs']} of {tra['runs']} TRA runs did not converge "
                f"within {tra.get('budget_steps_max', 0):,} steps, so the ratio is a lower bound"
            )
        ratio = entry.get("ratio_mean")
        if ratio is not None:
            paper_ratio = f"{ratio_fact['relation']} {ratio_fact['value']}"
            text = f"the ratio of means is {ratio:.1f} (paper {paper_ratio})"
            if entry.get("ratio_median") is not None:
                text += f" and the ratio of medians {entry['ratio_median']:.1f}"
            parts.append(text)
        out.append(f"- {key}: " + "; ".join(parts) + ".")
    out += [
        "",
        "Why we differ: from q0 = 0, with a reward only at G, both agents soon find a path a few "
        "steps too long; alternatives tried once keep stale low values that the greedy policy "
        "never revisits (the exploration trap studied by Koenig & Simmons, 1993, cited by the "
        "paper). The tabula rasa agent's convergence times are therefore heavy-tailed -- a few "
        "runs take millions of steps while the median takes thousands -- and they dominate every "
        "mean. And at the paper's temperature 1 the goal-homing skill's probabilities differ by "
        "a few hundredths, so under epsilon-greedy selection on p_ECM it mostly breaks ties of "
        "obstacle avoidance, whose 0/1 preferences decide. The choices behind these numbers are "
        "listed in notebooks/04-skill-mixing.ipynb and in GridConfig.",
    ]
    return out
