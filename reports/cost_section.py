"""The accuracy-versus-cost section, the report's first after the overview: per case family
(families.py) one chart of every run's headline error against its wall time, the variant
groups on the same axes and the Pareto front marked, with a one-line reading under it
(cost_reading.py); then, folded per case, every error metric against wall time and particle
count (one line per variant group), the metrics written at many gauges as one chart."""
import charts
import cost_reading
import families
import metric_kinds
import pareto
from html_report import Html, Image, Section, esc
from series import cost_points, gauge_metric_table
from tables import slug

INTRO = ("<p>What accuracy costs. One chart per case: every run that finished, its headline "
         "error (the error metric its variant groups share most widely, judged ones first) "
         "against its wall time, log-log. Runs that differ only in resolution are joined into "
         "one line per variant group (scheme, PPE backend, drag law, …). A run is on the "
         "<em>Pareto front</em> (ringed, dashed staircase) when no other run is both as "
         "cheap and as accurate. The line under each chart compares the groups at the "
         "smallest error that all of them (of more than three, half) reach: the cheapest against the "
         "next and the dearest (the cost of a group between two of its runs interpolated "
         "log-log, ≈; ≤ where its cheapest run is already more accurate); with one group it "
         "says what halving the error costs. Wall times depend on the machine and "
         "thread count (see <a href=\"#overview\">What was run</a>).</p>")
PER_METRIC = ("<p>Every error metric with two or more runs, against wall time (left) and "
              "particle count (right), one line per variant group, folded per case; a "
              "metric written at many gauges is one chart over its gauges.</p>")
GAUGE_SET = 3      # this many metrics that differ only in their gauge are drawn as one chart


def _family_parts(family):
    on_front = pareto.front(family.points)
    title = f"{family.case}: {family.metric}"
    png = charts.pareto_chart(title, family.metric, family.points, on_front, family.labels)
    groups = family.points["group"].nunique()
    words = [f"{family.case}: {family.metric} ({'judged' if family.judged else 'recorded'}) "
             f"against wall time, {len(family.points)} runs in {groups} variant group"
             + ("s" if groups != 1 else "")]
    if (family.points["source"] == "peer").any():
        words.append("the peer runs (benchmarks/peer_taylor_green.py, solve time) included")
    if family.tied:
        words.append("as widely shared: " + ", ".join(family.tied[:4])
                     + (" …" if len(family.tied) > 4 else ""))
    reading = cost_reading.reading(family)
    return [Html(f'<h3 id="cost-family-{slug(family.suite)}-{slug(family.case)}">'
                 f"{esc(family.case)}</h3>"),
            Image(f"pareto_{slug(family.suite)}_{slug(family.case)}", png,
                  "; ".join(words) + ".",
                  alt=f"accuracy versus cost, {family.case}, every variant"),
            Html(f'<p class="reading">{esc(reading)}</p>' if reading else "")]


def _gauge_sets(metrics):
    """{pattern: [metric]} for the patterns with GAUGE_SET or more metrics."""
    sets = {}
    for m in metrics:
        p = metric_kinds.gauge_pattern(m)
        if p is not None:
            sets.setdefault(p, []).append(m)
    return {p: ms for p, ms in sets.items() if len(ms) >= GAUGE_SET}


def _case_charts(latest_df, suite, case, entries):
    """The folded charts of one case: entries [(metric, groups)] from series.cost_points."""
    sets = _gauge_sets([m for m, _ in entries])
    in_set = {m for ms in sets.values() for m in ms}
    parts, drawn = [], set()
    for metric, groups in entries:
        pattern = metric_kinds.gauge_pattern(metric)
        if metric in in_set and pattern not in drawn:
            drawn.add(pattern)
            table = gauge_metric_table(latest_df, suite, case, sets[pattern])
            png = charts.gauge_metrics(f"{case}: {pattern} at each gauge",
                                       charts.metric_axis_label(pattern), table)
            parts.append(Image(
                f"cost_{slug(suite)}_{slug(case)}_{slug(pattern)}", png,
                f"{case}: {pattern} at its {len(sets[pattern])} gauges, one marker series per "
                "variant group (the finest run of each; its wall time in the legend), the "
                "tolerance dashed.", alt=f"{case}, {pattern} at every gauge"))
        elif metric not in in_set:
            parts.append(Image(f"cost_{slug(suite)}_{slug(case)}_{slug(metric)}",
                               charts.accuracy_vs_cost(case, metric, groups),
                               f"{case}: {metric} against wall time and particle count.",
                               alt=f"accuracy versus cost, {case}, {metric}"))
    return parts


def per_metric_parts(latest_df):
    points = cost_points(latest_df)
    by_case = {}
    for (suite, case, metric), groups in points.items():
        by_case.setdefault((suite, case), []).append((metric, groups))
    parts = []
    for (suite, case), entries in by_case.items():
        charts_of_case = _case_charts(latest_df, suite, case, entries)
        n = len(charts_of_case)
        parts.append(Html(f'<details id="cost-{slug(suite)}-{slug(case)}"><summary>'
                          f"{esc(case)}: {n} chart{'s' if n != 1 else ''}</summary>"))
        parts.extend(charts_of_case)
        parts.append(Html("</details>"))
    if not points:
        parts.append(Html("<p>No case has an error metric at two or more runs.</p>"))
    return parts


def section(latest_df, peer_runs=None):
    """peer_runs: the peer script's runs (peer_section.read_runs) or None."""
    found, left_out = families.families(latest_df, peer_runs)
    parts = [Html(INTRO)]
    for family in found:
        parts.extend(_family_parts(family))
    if not found:
        parts.append(Html("<p>No case has two or more runs with an error metric.</p>"))
    if left_out:
        parts.append(Html('<p class="note">Nothing to compare: ' + "; ".join(
            f"{esc(case)} ({esc(why)})" for _, case, why in left_out) + ".</p>"))
    parts.append(Html('<h3 id="cost-per-metric">Every error metric</h3>' + PER_METRIC))
    parts.extend(per_metric_parts(latest_df))
    return Section("cost", "Accuracy versus cost", parts)
