"""The stability section (only when there are `stability_class` records): one coloured map
per swept parameter pair, with the rule behind each colour written under it."""
import charts
import stability
from html_report import Html, Image, Section, esc
from tables import slug


def _rules(m):
    items = []
    for cls in (0, 1, 2, None):
        if cls not in m.rules and not any(c[0] == cls for c in m.cells.values()):
            continue
        rules = m.rules.get(cls) or ["(no rule given in the records)"]
        items.append(f'<li><span class="swatch" style="background:{stability.COLOURS[cls]}">'
                     f"</span><strong>{stability.LETTERS[cls]} {stability.CLASSES[cls]}"
                     f"</strong>: {'; '.join(esc(r) for r in rules)}</li>")
    return f'<ul class="rules">{"".join(items)}</ul>'


def section(latest_df):
    maps = stability.stability_maps(latest_df)
    if not maps:
        return None
    parts = [Html("<p>Runs of a sweep over two parameters, each classified by the case as "
                  "<strong>S</strong> stable, <strong>D</strong> degraded or <strong>U</strong>"
                  " unstable (a diverged run counts as unstable; a failed run as no result). "
                  "Under each map: the rule the case applied for each class.</p>")]
    for i, m in enumerate(maps):
        parts.append(Html(f'<h3 id="stab-{slug(m.suite)}-{slug(m.case)}-{i}">{esc(m.case)}'
                          + (f" — {esc(m.fixed)}" if m.fixed else "") + "</h3>"))
        parts.append(Image(f"stability_{slug(m.case)}_{i}", charts.stability_map(m),
                           alt=f"stability map {m.case} {m.x_key} {m.y_key}"))
        parts.append(Html(_rules(m)))
    return Section("stability", "Stability maps", parts)
