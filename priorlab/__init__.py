"""priorlab: prior knowledge in reinforcement learning agents, reproduced and taught.

A reproduction of Dixon, Malak & Khosla, "Incorporating Prior Knowledge and Previously Learned
Information into Reinforcement Learning Agents". The package is cut by the paper's concepts:

* :mod:`priorlab.mdp` -- finite MDPs as arrays and dynamic programming (Sec. 2.1-2.2);
* :mod:`priorlab.envs` -- environments (Gymnasium ``Env``s registered as ``priorlab/...-v0``);
* :mod:`priorlab.learners` -- Q-learning, Eq. (1), tabular and linear;
* :mod:`priorlab.skills` -- prior-knowledge controllers ``p(a|s)`` (Sec. 3.1, 4.2);
* :mod:`priorlab.ecm` -- Exploration Control Modules: multiplexor and mixture (Sec. 3.2, 4);
* :mod:`priorlab.agent` -- the paper's agent (Fig. 6) on any discrete Gymnasium environment;
* :mod:`priorlab.experiments` -- the paper's experiments, run headless by ``priorlab reproduce``;
* :mod:`priorlab.widgets`, :mod:`priorlab.exercises`, :mod:`priorlab.course` -- the notebooks'
  widgets, checkers and class editions;
* underneath: :mod:`priorlab.sampling` (every random draw), :mod:`priorlab.stats` (every
  interval and test), :mod:`priorlab.jit` (the one compile helper), :mod:`priorlab.io` (safe
  output), :mod:`priorlab.paper` (the paper's numbers).

Each layer imports only the layers below it (``tests/test_layers.py`` checks it).

Public names are imported lazily on first use, so ``from priorlab import Mixture`` is cheap.
Importing the package registers its environments with Gymnasium, so that
``gymnasium.make("priorlab/GridWorld-v0")`` works after ``import priorlab``.
"""

from priorlab import envs as _envs  # registers the environments with Gymnasium
from priorlab._lazy import lazy_exports

__version__ = "0.1.0"

_EXPORTS = {
    # mdp
    "FiniteMDP": "priorlab.mdp",
    "evaluate_policy": "priorlab.mdp",
    "value_iteration": "priorlab.mdp",
    "policy_iteration": "priorlab.mdp",
    "q_from_v": "priorlab.mdp",
    "greedy_policy": "priorlab.mdp",
    "three_state_mdp": "priorlab.mdp",
    # envs
    "FiniteMDPEnv": "priorlab.envs",
    "BairdEnv": "priorlab.envs",
    "baird_counterexample": "priorlab.envs",
    "GridWorld": "priorlab.envs",
    "TagGame": "priorlab.envs",
    "TagConfig": "priorlab.envs",
    # learners
    "QLearner": "priorlab.learners",
    "q_learning_update": "priorlab.learners",
    "LinearQ": "priorlab.learners",
    # skills
    "Skill": "priorlab.skills",
    "FunctionSkill": "priorlab.skills",
    "TabularSkill": "priorlab.skills",
    "UniformSkill": "priorlab.skills",
    "ObstacleAvoidance": "priorlab.skills",
    "GoalHoming": "priorlab.skills",
    "load_skill": "priorlab.skills",
    # ecm
    "ECM": "priorlab.ecm",
    "Mixture": "priorlab.ecm",
    "Multiplexor": "priorlab.ecm",
    "AdaptiveMixture": "priorlab.ecm",
    # the agent of Fig. 6 on any discrete Gymnasium env
    "ECMAgent": "priorlab.agent",
    "run_episodes": "priorlab.agent",
    # paper
    "paper_facts": "priorlab.paper",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
del _envs
