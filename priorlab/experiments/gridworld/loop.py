"""One run of the grid-world experiment, in two forms that give the same numbers (Sec. 4.2).

* :func:`run_reference` -- the readable loop, the algorithm's story top to bottom: a Gymnasium
  env, a :class:`~priorlab.learners.tabular.QLearner` with the paper's replay (Eq. (1)), a
  :class:`~priorlab.ecm.Mixture` (Sec. 4.2.1) over the learner's own ``p_0`` and the skills;
* :func:`run_fast` -- the same run through the compiled loop,
  :func:`priorlab.experiments.gridworld.kernel.run_ecm` with the Mixture's hooks: the skills
  stacked into one array
  (:func:`skill_stack`), the settings as the kernel's one value (:func:`run_settings`),
  nothing more per run.

Both consume the run's generator in the same order, so for the same seed they return the same
evaluations and Q-table. Around them: the evaluation of Sec. 4.2.3 (:func:`evaluate_greedy`,
:func:`greedy_path`, and :func:`evaluate_point` with the early-stopping certificate
:func:`certified`), ``V*`` (:func:`optimal_values`), the learner's own ``p_0``
(:func:`p0_distribution`), and :class:`Setup`, the prepared world a run reads. The ablations'
loops are built from the same pieces.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture
from priorlab.envs.gridworld import GridWorld
from priorlab.experiments.gridworld import kernel
from priorlab.experiments.gridworld.sweep import AgentSpec, GridConfig
from priorlab.learners.tabular import QLearner
from priorlab.sampling import check_rng, uniform_argmax
from priorlab.skills.base import Skill
from priorlab.skills.gridworld import softmax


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
    ``alpha = 1`` backup of Eq. (1) performs, so that learned values can be compared exactly.

    Args:
        dist: Fewest actions from each state to enter G (``-1`` where impossible, 0 at G).
        gamma: The discount factor.

    Returns:
        ``V*`` of every state.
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

    Args:
        q: The Q-table.
        world: The world.
        dist: Distance to G of every state.
        v_star: ``V*`` of every state (:func:`optimal_values`).

    Returns:
        True if every greedy action on every greedy path from S (every way of breaking ties)
        keeps to a shortest path and every value along it equals ``V*``.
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

    The run is :func:`greedy_path`'s; its length is what an evaluation records.

    Args:
        q: The Q-table.
        world: The world.
        rng: The generator that breaks ties.
        cap: The most steps to take.

    Returns:
        Steps taken to enter G, or ``cap`` if it did not within ``cap`` steps.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    states, _ = _greedy_path(q, world, check_rng(rng), cap)
    return len(states)


def evaluate_point(
    q: np.ndarray,
    world: GridWorld,
    rng: np.random.Generator,
    cap: int,
    dist: np.ndarray,
    v_star: np.ndarray,
    stops: bool,
) -> tuple[int, bool]:
    """An evaluation point: the greedy policy's steps to G, and whether the run may stop.

    Reference form of :func:`priorlab.experiments.gridworld.kernel.evaluate_point`: the
    evaluation run (:func:`evaluate_greedy`, which alone draws from ``rng``), then, if the run
    stops early at all, the certificate (:func:`certified`).

    Args:
        q: The Q-table.
        world: The world.
        rng: The generator that breaks ties.
        cap: The most steps of the evaluation run.
        dist: Distance to G of every state.
        v_star: ``V*`` of every state (:func:`optimal_values`).
        stops: Whether the run stops at the certificate.

    Returns:
        ``(steps, stop)``: steps to G (or ``cap``), and whether the run stops here.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    states, _ = _greedy_path(q, world, check_rng(rng), cap)
    return len(states), stops and certified(q, world, dist, v_star)


def greedy_path(
    q: np.ndarray, world: GridWorld, rng: np.random.Generator, cap: int = 200
) -> tuple[list[int], bool]:
    """The states an evaluation run visits: the greedy policy from S, ties at random, no learning.

    Args:
        q: The Q-table whose greedy actions are taken.
        world: The world to walk in.
        rng: The generator that breaks ties between equal Q-values.
        cap: The most actions to take.

    Returns:
        ``(states, reached)``: the states in which an action was taken, S first (so
        ``len(states)`` actions were taken), and whether the last action entered G.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    return _greedy_path(q, world, check_rng(rng), cap)


def _greedy_path(
    q: np.ndarray, world: GridWorld, rng: np.random.Generator, cap: int
) -> tuple[list[int], bool]:
    """:func:`greedy_path` for a generator already checked (one check per evaluation)."""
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
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run of the paper's agent, readable form: :func:`run_ecm_reference` with its Mixture.

    Args:
        setup: The prepared world (its skills are used by name).
        agent: Which skills and weights the ECM uses.
        config: Shared settings.
        rng: The run's generator; every random choice draws from it.
        budget: Learning steps (actions taken).

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)`` as :func:`run_fast`.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    ecm = Mixture(agent.weights, rule=config.rule, epsilon=config.rule_epsilon)
    return run_ecm_reference(setup, ecm, agent.skills, config, rng, budget)


def run_ecm_reference(
    setup: Setup,
    ecm: Any,
    skill_names: Sequence[str],
    config: GridConfig,
    rng: np.random.Generator,
    budget: int,
    q_init: np.ndarray | None = None,
    reward: np.ndarray | None = None,
    stops: bool | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One learning run with any ECM: the readable loop, the algorithm's story top to bottom.

    The one readable form of :func:`priorlab.experiments.gridworld.kernel.run_ecm`, for the
    paper's agent (:func:`run_reference`) and every condition of the ablations
    (:func:`priorlab.experiments.ablations.run_reference`): the same draws in the same order.

    Args:
        setup: The prepared world (its skills are used by name).
        ecm: The ECM (:class:`priorlab.ecm.base.ECM`): its hooks ``begin_episode`` (each
            episode's first step), ``observe`` and ``select`` (every step).
        skill_names: The skills of sources 1..N, by name.
        config: Shared settings.
        rng: The run's generator; every random choice draws from it.
        budget: Learning steps (actions taken).
        q_init: The initial Q-table (default: ``config.q0`` everywhere).
        reward: The reward the learner receives per ``(s, a)`` (default: the world's).
        stops: Whether the run may stop at the certificate (default: ``config.stops_early``).

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)`` as :func:`run_fast`.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    check_rng(rng)
    env = setup.world
    learner = QLearner(
        env.n_states, 3, alpha=config.alpha, gamma=config.gamma, q0=config.q0, replay=True
    )
    if q_init is not None:
        learner.q[:] = q_init
    skills = [setup.skills[name] for name in skill_names]
    episode_cap = config.episode_cap or budget
    stops = config.stops_early if stops is None else stops
    eval_t: list[int] = []
    eval_steps: list[int] = []
    s, _ = env.reset()
    t = ep_len = 0
    while True:
        if t % config.eval_every == 0:  # evaluate the greedy policy, no learning
            steps, stop = evaluate_point(
                learner.q, env, rng, config.eval_cap, setup.dist, setup.v_star, stops
            )
            eval_t.append(t)
            eval_steps.append(steps)
            if stop:
                break
        if t >= budget:
            break
        if ep_len == 0:
            ecm.begin_episode(t)  # the ECM's hooks: most do nothing here
        # the ECM mixes the learner's own distribution with the skills' (Sec. 4.2.1)
        p_sources = np.array([p0_distribution(learner, s, config)] + [k(s) for k in skills])
        ecm.observe(s, learner.q[s], p_sources)  # e.g. the adaptive ECM learns from Q (Sec. 6)
        a = ecm.select(rng, p_sources, t, check=False)
        s_next, r, terminated, _, _ = env.step(a)
        r = r if reward is None else float(reward[s, a])  # shaped, for some ablations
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


def p0_distribution(learner: QLearner, s: int, config: GridConfig) -> np.ndarray:
    """The learner's own distribution ``p_0^t(.|s)`` chosen by ``config.p0``.

    Reference form of :func:`priorlab.experiments.gridworld.kernel.p0_row`, with the code and
    number :func:`run_settings` gives it.

    Args:
        learner: The learner (its Q-table is read).
        s: The state.
        config: Its ``p0``, ``p0_epsilon`` and ``p0_temperature`` are used.

    Returns:
        ``p_0^t(.|s)``.
    """
    if config.p0 == "boltzmann":
        return softmax(learner.q[s], config.p0_temperature)
    return learner.distribution(s, config.p0_epsilon if config.p0 == "epsilon_greedy" else 0.0)


def run_settings(config: GridConfig, budget: int, stops: bool | None = None) -> Any:
    """``config`` as the compiled run's one settings value (:class:`~.kernel.RunSettings`).

    Args:
        config: Shared settings.
        budget: Learning steps of the run.
        stops: Whether the run may stop at the certificate (default: ``config.stops_early``).

    Returns:
        The :class:`~.kernel.RunSettings`: codes for ``config``'s ``p_0``, rule and stop.
    """
    p0_kind = {
        "greedy": kernel.P0_GREEDY,
        "epsilon_greedy": kernel.P0_EPSILON_GREEDY,
        "boltzmann": kernel.P0_BOLTZMANN,
    }
    stops = config.stops_early if stops is None else stops
    return kernel.RunSettings(
        alpha=float(config.alpha),
        gamma=float(config.gamma),
        p0_kind=p0_kind[config.p0],
        p0_parameter=float(
            config.p0_temperature if config.p0 == "boltzmann" else config.p0_epsilon
        ),
        rule=kernel.RULE_SAMPLE if config.rule == "sample" else kernel.RULE_EPSILON_GREEDY,
        rule_epsilon=float(config.rule_epsilon),
        budget=int(budget),
        eval_every=int(config.eval_every),
        eval_cap=int(config.eval_cap),
        episode_cap=int(config.episode_cap or 0),
        stop_rule=kernel.STOP_CERTIFIED if stops else kernel.STOP_NEVER,
    )


def skill_stack(setup: Setup, names: Sequence[str]) -> np.ndarray:
    """The named skill tables stacked as ``(K, S, 3)`` (``K = 0`` for the tabula rasa agent).

    Args:
        setup: The prepared world.
        names: Skill names, in the order of the ECM's sources 1..K (e.g. ``agent.skills``).

    Returns:
        The compiled loops' ``skills`` array.
    """
    n = setup.world.n_states
    if not names:
        return np.zeros((0, n, 3))
    return np.ascontiguousarray(np.stack([setup.tables[name] for name in names]))


def run_fast(
    setup: Setup,
    agent: AgentSpec,
    config: GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run, compiled form: exactly :func:`run_reference`, several hundred times faster.

    Args:
        setup: The prepared world (its skill tables are used by name).
        agent: Which skills and weights the ECM uses.
        config: Shared settings.
        rng: The run's generator; every random choice draws from it.
        budget: Learning steps (actions taken).

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``: learning steps at each evaluation, steps to
        G there, the final Q-table, and the learning steps taken.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    check_rng(rng)
    m = setup.world.model
    ecm = Mixture(agent.weights, rule=config.rule, epsilon=config.rule_epsilon)
    params, table = ecm.kernel_arrays(m.next_state.shape[1])
    return kernel.kernel_for(Mixture)(
        rng,
        m.next_state,
        m.reward,
        m.terminal,
        m.start,
        setup.dist,
        setup.v_star,
        skill_stack(setup, agent.skills),
        np.full(m.next_state.shape, float(config.q0)),
        run_settings(config, budget),
        params,
        table,
    )
