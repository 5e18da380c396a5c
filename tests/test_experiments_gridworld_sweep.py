"""Tests of GridConfig's door checks: every numeric field's type first, then its range."""

import dataclasses

import numpy as np
import pytest

from priorlab.experiments.gridworld.sweep import GridConfig

REAL_FIELDS = (
    "alpha",
    "gamma",
    "q0",
    "p0_epsilon",
    "p0_temperature",
    "rule_epsilon",
    "gh_temperature",
)
INT_FIELDS = ("eval_every", "eval_cap", "gh_max_steps")
OPTIONAL_INT_FIELDS = ("episode_cap", "workers")


def test_the_default_config_is_unchanged():
    """GridConfig() keeps its values and their types (the experiments' outputs depend on them)."""
    config = GridConfig()
    assert dataclasses.astuple(config) == (
        1.0,
        0.9,
        0.0,
        "greedy",
        0.0,
        1.0,
        "epsilon_greedy",
        0.5,
        250,
        1000,
        None,
        "certified",
        1.0,
        5_000_000,
        None,
    )
    assert config.stops_early


@pytest.mark.parametrize("name", REAL_FIELDS)
@pytest.mark.parametrize("value", ["1", None, True, False, [0.5], 0.5j])
def test_a_real_field_refuses_non_numbers_by_name(name, value):
    """GridConfig(alpha='1') raised TypeError from inside; now ValueError naming the field."""
    with pytest.raises(ValueError, match=f"{name} must be a real number"):
        GridConfig(**{name: value})


@pytest.mark.parametrize("name", INT_FIELDS + OPTIONAL_INT_FIELDS)
@pytest.mark.parametrize("value", ["5", True, 5.0, 5.5, np.float64(5.0)])
def test_an_integer_field_refuses_non_integers_by_name(name, value):
    """A count must be an integer: a string, a bool or a float is refused naming the field."""
    with pytest.raises(ValueError, match=f"{name} must be an integer"):
        GridConfig(**{name: value})


@pytest.mark.parametrize("name", INT_FIELDS)
def test_none_is_refused_where_it_is_not_allowed(name):
    """None is allowed for episode_cap and workers only."""
    with pytest.raises(ValueError, match=f"{name} must be an integer; got None"):
        GridConfig(**{name: None})
    for optional in OPTIONAL_INT_FIELDS:
        assert getattr(GridConfig(**{optional: None}), optional) is None


def test_numpy_scalars_pass_unchanged():
    """numpy floats and integers are numbers of their kind, and are kept as given."""
    config = GridConfig(
        alpha=np.float64(0.5),
        rule_epsilon=np.float32(0.25),
        eval_every=np.int64(10),
        workers=np.int32(2),
    )
    assert config.alpha == 0.5 and config.rule_epsilon == 0.25
    assert config.eval_every == 10 and config.workers == 2
    assert GridConfig(alpha=1, gamma=1, q0=-1, rule_epsilon=0, p0_epsilon=1).alpha == 1


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"alpha": 0.0}, r"alpha must lie in \(0, 1\]"),
        ({"alpha": 1 + 1e-12}, r"alpha must lie in \(0, 1\]"),
        ({"gamma": 0}, r"gamma must lie in \(0, 1\]"),
        ({"rule_epsilon": -1e-12}, r"rule_epsilon must lie in \[0, 1\]"),
        ({"p0_epsilon": 1.5}, r"p0_epsilon must lie in \[0, 1\]"),
        ({"alpha": float("nan")}, "alpha must lie in"),
        ({"q0": float("inf")}, "q0 must be finite"),
        ({"p0_temperature": 0.0}, "p0_temperature must be a finite number > 0"),
        ({"gh_temperature": float("inf")}, "gh_temperature must be a finite number > 0"),
        ({"eval_every": 0}, "eval_every must be >= 1"),
        ({"eval_cap": -3}, "eval_cap must be >= 1"),
        ({"gh_max_steps": 0}, "gh_max_steps must be >= 1"),
        ({"episode_cap": 0}, "episode_cap must be >= 1 or None"),
        ({"workers": 0}, "workers must be >= 1 or None"),
        ({"p0": "softmax"}, "p0 must be one of"),
        ({"rule": None}, "rule must be one of"),
        ({"stop": "sometimes"}, "stop must be one of"),
    ],
)
def test_the_range_checks_remain(kwargs, message):
    """Out-of-range values and unknown choices are refused, naming the field."""
    with pytest.raises(ValueError, match=message):
        GridConfig(**kwargs)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"alpha": 1.0, "gamma": 1.0},
        {"rule_epsilon": 0.0, "p0_epsilon": 1.0},
        {"eval_every": 1, "eval_cap": 1, "gh_max_steps": 1, "episode_cap": 1, "workers": 1},
        {"p0": "boltzmann", "p0_temperature": 1e-3},
    ],
)
def test_the_ends_of_the_ranges_pass(kwargs):
    """The smallest and largest allowed values are accepted."""
    config = GridConfig(**kwargs)
    assert all(getattr(config, k) == v for k, v in kwargs.items())


def test_a_boltzmann_p0_temperature_at_which_q_over_t_overflows_is_refused():
    """P7: ``p0_temperature=1e-320`` is refused at construction, before any run starts."""
    with pytest.raises(ValueError, match=r"p0_temperature 1e-320 is too small.*overflow"):
        GridConfig(p0="boltzmann", p0_temperature=1e-320)


def test_the_boltzmann_p0_temperature_floor_near_miss():
    """P7 near miss: just above ``(|q0| + 2**63) / max float`` passes, just below does not."""
    for q0 in (0.0, -1e10):
        floor = (abs(q0) + 2.0**63) / np.finfo(float).max
        GridConfig(p0="boltzmann", q0=q0, p0_temperature=floor * (1 + 1e-9))
        with pytest.raises(ValueError, match="p0_temperature .* is too small"):
            GridConfig(p0="boltzmann", q0=q0, p0_temperature=floor * (1 - 1e-9))


def test_an_unused_p0_temperature_is_not_held_to_the_boltzmann_floor():
    """The floor is for a Boltzmann ``p_0`` only: elsewhere the temperature is unused."""
    assert GridConfig(p0="greedy", p0_temperature=1e-320).p0_temperature == 1e-320
    with pytest.raises(ValueError, match="too small"):
        dataclasses.replace(GridConfig(p0_temperature=1e-320), p0="boltzmann")


def test_the_old_name_of_the_rules_epsilon_is_a_clear_error():
    """GridConfig(epsilon=...), replace(c, epsilon=...) and c.epsilon name rule_epsilon."""
    from dataclasses import replace

    import pytest

    message = r"GridConfig\.epsilon is now rule_epsilon: the ECM selection rule's epsilon"
    with pytest.raises(ValueError, match=message):
        GridConfig(epsilon=0.3)
    with pytest.raises(ValueError, match=message):
        replace(GridConfig(), epsilon=0.3)
    with pytest.raises(AttributeError, match=message):
        GridConfig().epsilon  # noqa: B018
    with pytest.raises(AttributeError, match="has no attribute 'epsilom'"):
        GridConfig().epsilom  # noqa: B018
    assert replace(GridConfig(), rule_epsilon=0.3).rule_epsilon == 0.3
    assert GridConfig(rule_epsilon=0.3) == GridConfig(rule_epsilon=0.3)
