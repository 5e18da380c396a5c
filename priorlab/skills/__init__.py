"""Skills: prior-knowledge controllers given as action distributions ``p(a|s)`` (Sec. 3.1, 4.2)."""

from priorlab._lazy import lazy_exports

_EXPORTS = {
    "Skill": ".base",
    "FunctionSkill": ".base",
    "TabularSkill": ".base",
    "UniformSkill": ".base",
    "check_distribution": ".base",
    "tabulate": ".base",
    "ObstacleAvoidance": ".gridworld",
    "GoalHoming": ".gridworld",
    "load_skill": ".gridworld",
    "WallSeeking": ".bad",
    "goal_avoiding": ".bad",
    "misplaced_goal_world": ".bad",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
