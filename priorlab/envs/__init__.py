"""Environments, each a ``gymnasium.Env`` registered under the ``priorlab/`` namespace.

Registration happens here, when ``priorlab.envs`` is imported (``gymnasium.make`` imports it
for an id of the ``priorlab`` namespace). Entry points are strings, so nothing heavy is imported.
"""

import gymnasium

from priorlab._lazy import lazy_exports

_EXPORTS = {
    "FiniteMDPEnv": ".finite",
    "GridWorld": ".gridworld",
    "random_map": ".gridworld_random",
    "TagGame": ".tag",
    "TagConfig": ".tag",
    "BairdEnv": ".baird",
    "baird_counterexample": ".baird",
    "baird_features": ".baird",
    "baird_mdp": ".baird",
    "tsitsiklis_van_roy_mdp": ".counterexamples",
    "two_state_growth_factor": ".counterexamples",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

#: Environment ids and their entry points; every one is tested with Gymnasium's ``check_env``.
ENV_IDS = {
    "priorlab/FiniteMDP-v0": "priorlab.envs.finite:FiniteMDPEnv",
    "priorlab/GridWorld-v0": "priorlab.envs.gridworld:GridWorld",
    "priorlab/TagGame-v0": "priorlab.envs.tag:TagGame",
    "priorlab/Baird-v0": "priorlab.envs.baird:BairdEnv",
}


def register_envs() -> None:
    """Register every priorlab environment with Gymnasium (idempotent)."""
    for env_id, entry_point in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point)


register_envs()
