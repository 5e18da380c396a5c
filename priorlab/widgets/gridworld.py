"""Notebook 04's widget: mix the skills by hand and watch the SBA learn (Sec. 4.2.1).

:func:`skill_mixing_widget` sets the three ECM weights, goal homing's temperature and which
skills are mixed in; every change reruns that SBA variant
(:func:`~priorlab.experiments.gridworld.variants.run_variant`) and redraws its learning curve
(:func:`~priorlab.experiments.gridworld.figures.figure_variant_curves`) with a small table
(:func:`~priorlab.experiments.gridworld.analysis.variant_text`), the library's own runner,
figure and table.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from priorlab.experiments.gridworld import (
    GridConfig,
    Setup,
    figure_variant_curves,
    run_variant,
    variant_text,
)

__all__ = ["skill_mixing_widget"]


def skill_mixing_widget(
    setup: Setup,
    runs: int = 10,
    budget: int = 100_000,
    seed: int = 0,
    config: GridConfig | None = None,
) -> Any:
    """Sliders for the three ECM weights and the GH temperature, a toggle per skill.

    Every change reruns the SBA variant (:func:`run_variant`), called ``SBA*``, and redraws its
    learning curve beside the default SBA (weights 1, 1, 1; temperature 1) and the TRA, run
    once (:func:`figure_variant_curves`), with a small table of the three (:func:`variant_text`).

    Args:
        setup: A world prepared by :func:`~priorlab.experiments.gridworld.experiment.prepare`.
        runs: Runs of each agent per move.
        budget: Learning steps per run.
        seed: Base seed of the runs (the same for every agent and every move).
        config: The notebook's grid-world settings, for every run (default ``GridConfig()``).

    Returns:
        The ipywidgets box to display.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    base = pd.concat(
        [
            run_variant(
                setup, (1.0, 1.0, 1.0), 1.0, False, False, runs, budget, seed, config
            ).assign(agent="TRA"),
            run_variant(setup, (1.0, 1.0, 1.0), 1.0, True, True, runs, budget, seed, config).assign(
                agent="SBA"
            ),
        ],
        ignore_index=True,
    )
    style = {"description_width": "150px"}
    controls = {
        "w0": widgets.FloatSlider(
            1.0, min=0, max=3, step=0.25, description="w_0 (learner)", style=style
        ),
        "w_oa": widgets.FloatSlider(1.0, min=0, max=3, step=0.25, description="w_OA", style=style),
        "w_gh": widgets.FloatSlider(1.0, min=0, max=3, step=0.25, description="w_GH", style=style),
        "temperature": widgets.FloatLogSlider(
            1.0, base=10, min=-2, max=1, step=0.25, description="GH temperature", style=style
        ),
        "use_oa": widgets.Checkbox(True, description="obstacle avoidance (OA)"),
        "use_gh": widgets.Checkbox(True, description="goal homing (GH)"),
    }
    for c in controls.values():
        c.continuous_update = False

    def show(w0, w_oa, w_gh, temperature, use_oa, use_gh):
        try:
            variant = run_variant(
                setup, (w0, w_oa, w_gh), temperature, use_oa, use_gh, runs, budget, seed, config
            )
        except ValueError as exc:
            print(f"cannot run this mixture: {exc}")
            return
        skills = " + ".join(n for n, on in (("OA", use_oa), ("GH", use_gh)) if on) or "no skill"
        w = ", ".join(
            f"{name} {value:g}"
            for name, value, on in (
                ("w_0", w0, True),
                ("w_OA", w_oa, use_oa),
                ("w_GH", w_gh, use_gh),
            )
            if on
        )
        label = f"{skills}, {w}" + (f", GH at T = {temperature:.2g}" if use_gh else "")
        fig = figure_variant_curves(variant, base, label)
        display(fig)
        plt.close(fig)
        print(variant_text(variant, base))

    out = widgets.interactive_output(show, controls)
    return widgets.VBox(
        [
            widgets.HBox(
                [
                    widgets.VBox(list(controls.values())[:4]),
                    widgets.VBox(list(controls.values())[4:]),
                ]
            ),
            out,
        ]
    )
