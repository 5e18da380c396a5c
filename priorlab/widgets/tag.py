"""Notebook 03's widgets (Sec. 4.1): the curriculum explorer and the quick comparison.

* :func:`curriculum_widget`: sliders for the games of each increment and the multiplexor
  period; "Run curriculum" learns it against tabula rasa on a few seeds and draws
  :func:`priorlab.experiments.tag.figure_curriculum`;
* :func:`show_quick_comparison`: prints P(score) of a curriculum and of tabula rasa
  (:func:`priorlab.experiments.tag.quick_comparison`), for a widget's Run button.

The runs and figures are the experiment's own (called through :mod:`priorlab.experiments.tag`);
``ipywidgets``, ``IPython`` and ``matplotlib`` are imported when a widget is built.
"""

from __future__ import annotations

import time

from priorlab.experiments import tag
from priorlab.paper import paper_facts

__all__ = ["WIDGET_PERIODS", "curriculum_widget", "show_quick_comparison"]


#: Multiplexor periods the widget offers (learning steps per turn).
WIDGET_PERIODS = (1, 2, 5, 10, 25, 50, 100, 250, 1000)


def curriculum_widget(seeds: int = 4, eval_games: int = 300, seed: int | None = None):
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

    Returns:
        The ipywidgets box to display.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    total = int(paper_facts("tag")["tabula_rasa_games"])
    base = tag.EVALUATION_BASE_SEED if seed is None else int(seed)
    which = "reported seeds" if base == tag.EVALUATION_BASE_SEED else f"seeds of base {base}"
    style = {"description_width": "130px"}
    solo = widgets.IntSlider(
        100, 0, 1000, 50, description="1 Runner alone", continuous_update=False, style=style
    )
    vs_defender = widgets.IntSlider(
        1900, 0, 3000, 100, description="1 Runner vs D", continuous_update=False, style=style
    )
    period = widgets.SelectionSlider(
        options=WIDGET_PERIODS,
        value=25,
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
            rows = tag.compare_curriculum(curriculum, period.value, seeds, eval_games, base)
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


def show_quick_comparison(
    solo: int = 100, vs_defender: int = 1900, two_runners: int = 2000, period: int = 25
) -> None:
    """Print P(score) of a curriculum and of tabula rasa (the widget body).

    The run is :func:`~priorlab.experiments.tag.quick_comparison` of
    :func:`~priorlab.experiments.tag.custom_curriculum`. It returns nothing, so that a widget's
    Run button shows only the printed lines; call
    :func:`~priorlab.experiments.tag.quick_comparison` for the numbers.

    Args:
        solo: Games of one Runner alone.
        vs_defender: Games of one Runner vs the Defender.
        two_runners: Games of two Runners vs the Defender.
        period: Multiplexor period.
    """
    start = time.perf_counter()
    s = tag.quick_comparison(tag.custom_curriculum(solo, vs_defender, two_runners), period=period)
    for m in tag.METHODS:
        low, high = s[m]["ci95"]
        print(
            f"{tag.METHOD_LABELS[m]:12s} P(score) = {s[m]['p_score']:.3f}  "
            f"(Wilson CI of the pooled games [{low:.3f}, {high:.3f}])"
        )
    d = s["difference"]
    print(
        f"better in {d['better_seeds']} of {d['seeds']} seeds; with {d['seeds']} seeds only a "
        f"large difference is more than luck ({time.perf_counter() - start:.1f} s)"
    )
