"""The accuracy-versus-cost section: for each case and error metric with two or more
points, the error against wall time and against particle count (log-log), one line per
variant group (the variant without its resolution key)."""
import charts
from html_report import Html, Image, Section, esc
from series import cost_points
from tables import slug

INTRO = ("<p>What an error costs: each point is one run that finished, its error against "
         "its wall time (left) and its particle count (right), on log-log axes. Runs that "
         "differ only in resolution are joined into one line per variant group (PPE backend, "
         "α, kernel, shifting, …); points are labelled with their resolution. Wall times "
         "depend on the machine and thread count (see <a href=\"#overview\">What was "
         "run</a>).</p>")


def section(latest_df):
    points = cost_points(latest_df)
    parts = [Html(INTRO)]
    case_now = None
    for (suite, case, metric), groups in points.items():
        if case != case_now:
            parts.append(Html(f'<h3 id="cost-{slug(suite)}-{slug(case)}">{esc(case)}</h3>'))
            case_now = case
        png = charts.accuracy_vs_cost(case, metric, groups)
        parts.append(Image(f"cost_{slug(suite)}_{slug(case)}_{slug(metric)}", png,
                           f"{case}: {metric} against wall time and particle count.",
                           alt=f"accuracy versus cost, {case}, {metric}"))
    if not points:
        parts.append(Html("<p>No case has an error metric at two or more runs.</p>"))
    return Section("cost", "Accuracy versus cost", parts)
