"""Notebook 05's sentences (priorlab.narration.nb05) on small hand-made results, both ways.

Each table is written here by hand; each comparison and verdict the notebook's prose makes is
checked for the word its values call for, one way and the other, and no paragraph holds a number
that none of its claims printed.
"""

import pandas as pd
import pytest

from priorlab.narration import nb05 as narrate
from priorlab.notebooks import numbers_in
from priorlab.paper import paper_facts
from priorlab.prose import Prose

PAPER = paper_facts()
CONDITIONS = ("TRA", "OA", "GH", "OA+GH")


def clean(text: Prose) -> Prose:
    """``text`` after checking it as ``prose_problems`` does a notebook's paragraph."""
    stated = {n for c in text.claims for n in numbers_in(c.words)}
    assert [n for n in numbers_in(text.markdown) if n not in stated] == []
    assert all(c.holds() for c in text.claims)
    return text


def words(text: Prose, what: str) -> list[str]:
    """The words of every claim labelled ``what``."""
    found = [c.words for c in text.claims if c.what == what]
    assert found, (what, [c.what for c in text.claims])
    return found


def stats_table(rows: dict) -> pd.DataFrame:
    """Section 1's table: ``{(world, condition): (censored, median, low, high, converged)}``."""
    out = []
    for (w, k), (cm, med, lo, hi, conv) in rows.items():
        runs = 30 if w == "10x10" else 20
        out.append(
            dict(world=w, condition=k, runs=runs, converged_runs=conv if conv else runs, mean=cm,
                 median=med, ci_low=lo, ci_high=hi, censored_mean=cm)
        )  # fmt: skip
    return pd.DataFrame(out)


#: Like the stated setting: OA ahead by the censored mean, GH by the median; TRA censored.
A = stats_table(
    {
        ("10x10", "TRA"): (60000, 8000, 13000, 137000, 0),
        ("10x10", "OA"): (2200, 2100, 1800, 2600, 0),
        ("10x10", "GH"): (3600, 2000, 2000, 5700, 0),
        ("10x10", "OA+GH"): (1400, 1000, 1000, 1900, 0),
        ("25x25", "TRA"): (1_100_000, 110000, 250000, 1_100_000, 16),
        ("25x25", "OA"): (29000, 23000, 23000, 35000, 0),
        ("25x25", "GH"): (116000, 88000, 82000, 153000, 0),
        ("25x25", "OA+GH"): (25800, 23000, 20000, 32000, 0),
    }
)
#: The other way: GH ahead by both, intervals apart, the pair slower than GH, all converged.
B = stats_table(
    {
        ("10x10", "TRA"): (50000, 20000, 30000, 80000, 0),
        ("10x10", "OA"): (12000, 11000, 11000, 13000, 0),
        ("10x10", "GH"): (3000, 2900, 2500, 3500, 0),
        ("10x10", "OA+GH"): (4000, 3800, 3600, 4400, 0),
        ("25x25", "TRA"): (400000, 300000, 300000, 500000, 0),
        ("25x25", "OA"): (50000, 48000, 45000, 55000, 0),
        ("25x25", "GH"): (20000, 19000, 18000, 22000, 0),
        ("25x25", "OA+GH"): (30000, 29000, 28000, 32000, 0),
    }
)
#: A with every interval wide, and a 25x25 TRA slow enough for the paper's ratio.
C = A.assign(ci_low=1.0, ci_high=1e7)
C.loc[(C["world"] == "25x25") & (C["condition"] == "TRA"), "censored_mean"] = 3_000_000


def conv_table(tra10: list[float]) -> pd.DataFrame:
    """Runs as :func:`~priorlab.experiments.ablations.convergence` has them: TRA's on 10x10."""
    return pd.DataFrame(
        {"world": "10x10", "condition": "TRA", "run": range(len(tra10)), "converged": True,
         "convergence_step": tra10, "steps_taken": 1_000_000}
    )  # fmt: skip


def test_table_reading_both_ways():
    """Section 1's table: OA against GH by each statistic, the intervals, the censored runs."""
    a, b = clean(narrate.table_reading(A)), clean(narrate.table_reading(B))
    assert words(a, "OA vs GH 10x10") == ["faster than"]
    assert words(b, "OA vs GH 10x10") == ["slower than"]
    assert words(a, "intervals overlap 10x10 OA GH") == ["overlap"]
    assert words(b, "intervals overlap 10x10 OA GH") == ["do not overlap"]
    assert words(a, "statistics agree 10x10") == [
        "the statistic decides the ranking, so say which one you use. "
    ]
    assert words(b, "statistics agree 10x10") == ["the two statistics agree. "]
    assert "GH alone has the lower median" in a.markdown and "lower median" not in b.markdown
    assert words(a, "all converged") == ["Not every run converged"]
    assert words(a, "converged 25x25 TRA") == ["16"]
    assert words(b, "all converged")[0].startswith("Every run of every condition converged")


def test_savings_both_ways():
    """The shares of the pair's saving, the factors, the pair against the faster single skill."""
    conv = conv_table([1000.0, 2000.0, 3000.0, 900_000.0])
    a, b = clean(narrate.savings(A, conv)), clean(narrate.savings(B, conv))
    assert words(a, "shares saturate")[0].startswith("Either skill alone gives more than 90%")
    assert words(b, "shares saturate")[0].startswith("Not every skill alone")
    assert words(a, "share 10x10 OA") == ["98.6%"]
    assert words(a, "slowest TRA") == ["900,000"]
    assert words(a, "pair vs OA 10x10") == ["faster than"]
    assert words(b, "pair vs GH 10x10") == ["slower than"]
    assert words(a, "intervals overlap 10x10 OA pair") == ["their intervals overlap"]
    assert words(b, "intervals overlap 10x10 GH pair") == ["their intervals do not overlap"]
    assert words(a, "speed-up 10x10 GH") == ["16.7x"]


def test_savings_when_the_pair_saves_nothing():
    """A pair slower than TRA has no share to give."""
    slow = A.copy()
    slow.loc[(slow["world"] == "10x10") & (slow["condition"] == "OA+GH"), "censored_mean"] = 70000
    text = clean(narrate.savings(slow, conv_table([1000.0, 5000.0])))
    assert "on 10x10 the pair saves nothing over TRA" in text.markdown


def test_beside_paper_every_word():
    """Each of the paper's relations (under, ~, more than), met and not; the growth with size."""
    a, b, c = (clean(narrate.beside_paper(s, PAPER)) for s in (A, B, C))
    assert words(a, "SBA steps 10x10") == ["within"] and words(b, "SBA steps 10x10") == ["above"]
    assert words(a, "ratio 10x10") == ["above"] and words(b, "ratio 10x10") == ["near"]
    assert words(a, "ratio 25x25") == ["short of"] and words(c, "ratio 25x25") == ["beyond"]
    assert words(a, "speed-up growth") == ["smaller than"]
    assert words(b, "speed-up growth") == ["larger than"]
    assert "a lower bound" in a.markdown and "a lower bound" not in b.markdown
    low = stats_table(
        {
            ("10x10", k): (v, v, v, v, 0)
            for k, v in zip(CONDITIONS, (5000, 2000, 2000, 1000), strict=True)
        }
    )
    assert words(clean(narrate.beside_paper(low, PAPER)), "ratio 10x10") == ["below"]


def sweep_table(mean, converged=30) -> pd.DataFrame:
    """A full weight grid, ``mean(w_oa, w_gh)`` in each cell."""
    grid = (0.0, 0.5, 1.0, 2.0, 4.0)
    return pd.DataFrame(
        [{"w_oa": a, "w_gh": b, "runs": 30, "converged_runs": converged,
          "censored_mean": mean(a, b)}
         for a in grid for b in grid]
    )  # fmt: skip


#: The stated setting's heat map (rows w_OA, columns w_GH).
SEED0 = {
    0.0: (61958, 3650, 3650, 3650, 3433),
    0.5: (8533, 2708, 2708, 3400, 2767),
    1.0: (2183, 1433, 1433, 1433, 1442),
    2.0: (1767, 1367, 1367, 1367, 1367),
    4.0: (1767, 1367, 1367, 1367, 1367),
}


def test_weights_both_ways():
    """The heat map: tied fastest cells or one, a weight that hurts or none, GH helping or not."""
    grid = (0.0, 0.5, 1.0, 2.0, 4.0)
    a = clean(narrate.weights(sweep_table(lambda w, g: SEED0[w][grid.index(g)])))
    assert "8 cells (w_OA = 2 or 4 with w_GH = 0.5 or 1 or 2 or 4) share" in a.markdown
    assert words(a, "equal weights over fastest") == ["5%"]
    assert words(a, "more weight hurts") == ["More weight on a skill is not always better"]
    assert words(a, "weight that hurts") == ["3,400"]
    assert words(a, "GH always helps")[0].startswith("without GH every w_OA is slower")
    assert words(a, "sweep all converged") == ["Every run of every cell converged."]
    b = clean(narrate.weights(sweep_table(lambda w, g: 10000 / (1 + w + g), converged=29)))
    assert "(w_OA = 4 with w_GH = 4) has the lowest" in b.markdown
    assert words(b, "more weight hurts")[0].startswith("Raising a weight already above zero")
    assert words(b, "sweep all converged")[0].startswith("In 25 cells not every run")
    c = clean(
        narrate.weights(
            sweep_table(lambda w, g: 100 if (w, g) == (1.0, 0.0) else 10000 / (1 + w + g))
        )
    )
    assert words(c, "GH always helps")[0].startswith("not every w_OA gains from GH")


def temperature_table(gh, pair10, pair25, converged=None) -> pd.DataFrame:
    """The temperature table: ``(censored, ci_low, ci_high)`` per temperature per group."""
    rows = []
    for w, k, values in (
        ("10x10", "GH", gh),
        ("10x10", "OA+GH", pair10),
        ("25x25", "OA+GH", pair25),
    ):
        for t, (cm, lo, hi) in zip((0.05, 0.1, 0.3, 1.0), values, strict=True):
            runs = 30 if w == "10x10" else 20
            rows.append(dict(world=w, condition=k, temperature=t, runs=runs,
                             converged_runs=converged or runs, censored_mean=cm,
                             ci_low=lo, ci_high=hi))  # fmt: skip
    return pd.DataFrame(rows)


def test_temperatures_both_ways():
    """Overlapping intervals or not, the best temperature, converged runs or not."""
    wide = [(2000 + 100 * i, 1000, 9000) for i in range(4)]
    a = clean(narrate.temperatures(temperature_table(wide, wide, wide)))
    assert words(a, "GH temperatures overlap")[0].startswith("every pair of its intervals overlaps")
    assert words(a, "pair temperatures overlap 25x25") == ["overlapping"]
    assert words(a, "best T") == ["0.05"]
    assert words(a, "temperatures all converged") == ["Every run of every temperature converged."]
    apart = [(2000, 1900, 2100), (5000, 4900, 5100), (3000, 2900, 3100), (1500, 1400, 1600)]
    b = clean(narrate.temperatures(temperature_table(apart, wide, apart, converged=19)))
    assert words(b, "GH temperatures overlap") == ["not every pair of its intervals overlaps"]
    assert words(b, "pair temperatures overlap 25x25") == ["not all overlapping"]
    assert words(b, "best T") == ["1"]
    assert words(b, "temperatures all converged")[0].startswith("Not every run converged")


def rule_table(converged: dict, apart: bool) -> pd.DataFrame:
    """The rule table on 10x10: runs converged under sampling; the rules' intervals apart or not."""
    rows = []
    for k in CONDITIONS:
        for rule in ("sample", "epsilon_greedy"):
            lo, hi = (1000, 1200) if rule == "sample" or not apart else (3000, 3200)
            rows.append(dict(world="10x10", condition=k, rule=rule, runs=30,
                             converged_runs=converged[k] if rule == "sample" else 27,
                             censored_mean=(lo + hi) / 2, ci_low=lo, ci_high=hi))  # fmt: skip
    return pd.DataFrame(rows)


def test_rules_both_ways():
    """GH alone against OA alone under sampling, the pair's two rules together or apart."""
    a = clean(narrate.rules(rule_table({"TRA": 0, "OA": 6, "GH": 28, "OA+GH": 30}, False), 100_000))
    assert words(a, "GH vs OA sample") == ["more than"] and words(a, "TRA sample converged") == [
        "0"
    ]
    assert words(a, "rules overlap 10x10") == ["overlapping"]
    b = clean(narrate.rules(rule_table({"TRA": 2, "OA": 10, "GH": 3, "OA+GH": 30}, True), 100_000))
    assert words(b, "GH vs OA sample") == ["fewer than"] and words(b, "rules overlap 10x10") == [
        "apart"
    ]


def family_inputs(small, large, ci, ratios25, stuck=0):
    """A per-map table and a summary with the given medians, size-effect interval and ratios."""
    rows = []
    for s, ratios in (("10x10", [2.0, small, 19.0]), ("25x25", ratios25)):
        for m, r in enumerate(ratios):
            rows.append(dict(size=s, map=m, tra_mean=1000.0 * r, sba_mean=1000.0 + m,
                             tra_censored=stuck if (s, m) == ("25x25", 0) else 0,
                             sba_censored=0, ratio=r))  # fmt: skip
    summary = {
        "10x10": {"ratio_median": small, "ratio_ci95": [small / 2, small * 2], "maps": 3},
        "25x25": {"ratio_median": large, "ratio_ci95": [large / 2, large * 2], "maps": 3},
        "size_effect": {"ratio_of_median_ratios": large / small, "ci95": ci},
    }
    return pd.DataFrame(rows), summary


def test_family_both_ways():
    """The family's medians, the paper's claim, the size effect's interval, our map as typical."""
    table, summary = family_inputs(3.6, 2.8, [0.37, 2.92], [2.0, 2.8, 173.6], stuck=2)
    a = clean(narrate.family(table, summary, A, PAPER))
    assert words(a, "family 25x25 vs 10x10") == ["smaller"]
    assert words(a, "family bears out the paper")[0].startswith("which does not bear out")
    assert words(a, "size effect holds both answers")[0].startswith("holds both answers")
    assert words(a, "our map is typical")[0].startswith("so the comparison with the paper does not")
    assert words(a, "maps beyond the paper") == ["1"] and "map 0 (unconverged runs: 2" in a.markdown
    assert words(a, "f10") == ["below"] and words(a, "f25") == ["short of"]
    table, summary = family_inputs(10.0, 30.0, [1.5, 4.0], [20.0, 30.0, 40.0])
    b = clean(narrate.family(table, summary, C, PAPER))
    assert words(b, "family 25x25 vs 10x10") == ["larger"]
    assert words(b, "family bears out the paper")[0].startswith("as the paper's")
    assert words(b, "size effect holds both answers")[0].startswith("lies on one side of one")
    assert words(b, "our map is typical") == [
        "so our map is not a typical one for this comparison. "
    ]
    assert words(b, "f10") == ["near"] and "unconverged" not in b.markdown
    assert words(b, "spread 10x10") == ["less"]


def test_conclusions_both_ways():
    """Sec. 6's two halves, each holding and not, in a numbered list of five points."""
    grid = (0.0, 0.5, 1.0, 2.0, 4.0)
    sweep = sweep_table(lambda w, g: SEED0[w][grid.index(g)])
    wide = [(2000 + 100 * i, 1000, 9000) for i in range(4)]
    temps = temperature_table(wide, wide, wide)
    rules = rule_table({"TRA": 0, "OA": 6, "GH": 28, "OA+GH": 30}, False)
    _, summary = family_inputs(3.6, 2.8, [0.37, 2.92], [2.0, 2.8, 173.6])
    a = clean(narrate.conclusions(A, sweep, temps, rules, summary, PAPER, 100_000))
    assert words(a, "guess 1") == ["holds"] and words(a, "guess 2") == ["does not hold"]
    assert words(a, "small increases") == ["2"]
    assert words(a, "temperature matters") == ["singles out no best value here"]
    c = clean(narrate.conclusions(C, sweep, temps, rules, summary, PAPER, 100_000))
    assert words(c, "guess 2") == ["holds"] and words(c, "small increases") == ["4"]
    b = clean(narrate.conclusions(B, sweep, temps, rules, summary, PAPER, 100_000))
    assert words(b, "guess 1") == ["does not hold"]
    assert [line[:3] for line in a.markdown.splitlines()] == ["1. ", "2. ", "3. ", "4. ", "5. "]


@pytest.mark.parametrize("label", ["10x10", "25x25"])
def test_no_interval_is_said_when_no_run_converged(label):
    """A condition with no converged run has no interval and no median to rank by."""
    none = A.copy()
    row = (none["world"] == label) & (none["condition"] == "GH")
    none.loc[row, ["ci_low", "ci_high", "median"]] = float("nan")
    text = clean(narrate.table_reading(none))
    assert "no interval (no run converged)" in text.markdown
    assert "no median to rank them by" in text.markdown
