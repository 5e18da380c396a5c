"""Notebook 03's widget (Sec. 4.1): the curriculum explorer.

:func:`curriculum_widget`: sliders for the games of each increment and the multiplexor period;
"Run curriculum" learns it against tabula rasa on a few seeds and draws
:func:`priorlab.experiments.tag.figure_curriculum`.

The runs and figures are the experiment's own (called through :mod:`priorlab.experiments.tag`);
``ipywidgets``, ``IPython`` and ``matplotlib`` are imported when a widget is built.
"""

from __future__ import annotations

import time

from priorlab.envs.tag import TagConfig
from priorlab.experiments import tag
from priorlab.paper import paper_facts

__all__ = ["WIDGET_PERIODS", "curriculum_widget"]


#: Multiplexor periods the widget offers (learning steps per turn).
WIDGET_PERIODS = (1, 2, 5, 10, 25, 50, 100, 250, 1000)


def curriculum_widget(
    seeds: int = 4,
    eval_games: int = 300,
    seed: int | None = None,
    game: TagConfig | None = None,
    learning: tag.LearningConfig | None = None,
):
    """The curriculum explorer: games per increment and the multiplexor period, then "Run".

    Two sliders set the games of one Runner alone and of one Runner vs the Defender; the target
    task (two Runners vs the Defender) gets the rest of the 4,000 games, so every curriculum is
    compared with the notebook's tabula rasa baseline of 4,000 games. A third slider sets the
    multiplexor period. "Run curriculum" learns the curriculum on the first ``seeds`` seeds of
    base ``seed`` (default: the reported seeds,
    :data:`~priorlab.experiments.tag.EVALUATION_BASE_SEED`), evaluates it on
    ``eval_games`` games per seed, and draws it seed by seed beside tabula rasa
    (:func:`~priorlab.experiments.tag.figure_curriculum`), with the paired difference's 95% t
    interval over those seeds. Tabula rasa and every curriculum already run are cached
    (:func:`~priorlab.experiments.tag.compare_curriculum`): the baseline is learned once, when
    the widget is built, with the paper's curriculum.

    Args:
        seeds: Seeds per run (the first ``seeds`` of base ``seed``).
        eval_games: Evaluation games per method and seed.
        seed: Base seed of the runs (default: the reported seeds'). Notebook 03 passes
            :data:`~priorlab.experiments.tag.EXPLORATION_BASE_SEED`, so that trying curricula
            out is not done on the reported seeds.
        game: The notebook's game (default ``TagConfig()``), passed to every run.
        learning: The notebook's learning settings (default ``LearningConfig()``); the
            period slider starts at its period and overrides it.

    Returns:
        The ipywidgets box to display.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    total = int(paper_facts("tag")["tabula_rasa_games"])
    base = tag.EVALUATION_BASE_SEED if seed is None else int(seed)
    which = "reported seeds" if base == tag.EVALUATION_BASE_SEED else f"seeds of base {base}"
    # the sliders start at the paper's curriculum and our period
    paper_solo, paper_vs_defender, _ = (i.games for i in tag.paper_curriculum())
    style = {"description_width": "130px"}
    solo = widgets.IntSlider(
        paper_solo, 0, 1000, 50, description="1 Runner alone", continuous_update=False, style=style
    )
    vs_defender = widgets.IntSlider(
        paper_vs_defender,
        0,
        3000,
        100,
        description="1 Runner vs D",
        continuous_update=False,
        style=style,
    )
    start_period = (learning or tag.LearningConfig()).period
    period = widgets.SelectionSlider(
        options=sorted({*WIDGET_PERIODS, start_period}),
        value=start_period,
        description="period (steps)",
        continuous_update=False,
        style=style,
    )
    rest = widgets.HTML()
    button = widgets.Button(description="Run curriculum", button_style="primary")
    out = widgets.Output()

    def show_rest(_=None) -> None:
        games = total - solo.value - vs_defender.value
        rest.value = f"2 Runners vs D: <b>{games:,}</b> games (the rest of {total:,})"

    def run(_=None, first: bool = False) -> None:
        games = total - solo.value - vs_defender.value
        with out:
            out.clear_output(wait=True)
            if games < 1:
                print(
                    f"Not run: {solo.value + vs_defender.value:,} games before the target task "
                    f"leave none of the {total:,} for it; lower a slider."
                )
                return
            start = time.perf_counter()
            curriculum = tag.custom_curriculum(solo.value, vs_defender.value, games)
            rows = tag.compare_curriculum(
                curriculum, period.value, seeds, eval_games, base, game=game, learning=learning
            )
            title = (
                f"alone {solo.value:,} / 1 vs D {vs_defender.value:,} / 2 vs D {games:,} games, "
                f"period {period.value}: first {seeds} {which}, {eval_games} games each"
            )
            fig = tag.figure_curriculum(rows, title)
            display(fig)
            plt.close(fig)
            if first:
                print(
                    f"tabula rasa and this curriculum learned once in "
                    f"{time.perf_counter() - start:.1f} s (tabula rasa is cached from now on); "
                    f"move a slider and press Run curriculum"
                )
            else:
                print(f"learned, evaluated and drawn in {time.perf_counter() - start:.1f} s")

    for slider in (solo, vs_defender):
        slider.observe(show_rest, names="value")
    button.on_click(run)
    show_rest()
    run(first=True)
    return widgets.VBox(
        [
            widgets.HBox([widgets.VBox([solo, vs_defender, period]), widgets.VBox([rest, button])]),
            out,
        ]
    )
