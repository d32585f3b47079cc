"""A table of the report, written three ways: HTML (inside index.html), Markdown and CSV
(beside it, in tables/).

Table(name, title, frame, raw=None, notes=(), verdict_columns=("verdict",)):
frame holds the display strings, raw (default frame) the full-precision values for the CSV.
"""
import html
import os
import re
from dataclasses import dataclass, field

import pandas as pd

# Verdict words -> CSS class; the report's colours key on these.
VERDICT_CLASS = {"pass": "pass", "FAIL": "fail", "failed": "fail", "diverged": "diverged",
                 "MISSING": "missing", "recorded": "recorded", "yes": "pass", "no": "warn",
                 "monotone": "pass", "oscillatory": "warn", "divergent": "fail",
                 "undetermined": "warn", "stable": "pass", "degraded": "warn",
                 "mapped": "recorded", "unstable": "fail", "no result": "missing", "in band": "pass",
                 "outside band": "fail"}


def slug(text):
    return re.sub(r"[^A-Za-z0-9]+", "-", str(text)).strip("-").lower() or "table"


@dataclass
class Table:
    name: str                      # file stem and HTML id, made unique by the report
    title: str
    frame: pd.DataFrame
    raw: pd.DataFrame = None
    notes: tuple = ()
    verdict_columns: tuple = ("verdict",)
    numeric_columns: tuple = field(default_factory=tuple)   # right-aligned
    group_column: str = ""         # a non-empty cell here starts a new block of rows
    caption: str = None            # the HTML caption (default: title; "" for links only)
    wide: bool = False             # spans the page, wrapping text cells to fit

    def csv_frame(self):
        return self.frame if self.raw is None else self.raw

    def to_markdown(self, heading="###"):
        cols = list(self.frame.columns)
        right = set(self.numeric_columns)

        def cell(x):
            return str(x).replace("|", "\\|").replace("\n", " ")

        title = f"**{self.title}**" if heading == "**" else f"{heading} {self.title}"
        out = [title, "", "| " + " | ".join(cell(c) for c in cols) + " |",
               "|" + "|".join("---:" if c in right else "---" for c in cols) + "|"]
        out += ["| " + " | ".join(cell(r[c]) for c in cols) + " |"
                for _, r in self.frame.iterrows()]
        out += [""] + [f"{n}" for n in self.notes] + ([""] if self.notes else [])
        return "\n".join(out) + "\n"

    def write(self, folder):
        """Writes tables/NAME.md and tables/NAME.csv under folder; returns their paths
        relative to folder."""
        os.makedirs(os.path.join(folder, "tables"), exist_ok=True)
        md, csv = f"tables/{self.name}.md", f"tables/{self.name}.csv"
        with open(os.path.join(folder, md), "w", encoding="utf-8") as f:
            f.write(self.to_markdown())
        self.csv_frame().to_csv(os.path.join(folder, csv), index=False)
        return md, csv

    def to_html(self, links=True):
        cols = list(self.frame.columns)
        right = set(self.numeric_columns)
        e = html.escape
        head = "".join(f'<th class="num">{e(str(c))}</th>' if c in right
                       else f"<th>{e(str(c))}</th>" for c in cols)
        body = []
        for n, (_, r) in enumerate(self.frame.iterrows()):
            tds = []
            row_class = ("group-start" if self.group_column and n and
                         str(r[self.group_column]) else "")
            for c in cols:
                text = "" if r[c] is None or (not isinstance(r[c], str) and pd.isna(r[c])) \
                    else str(r[c])
                cls = []
                if c in right:
                    cls.append("num")
                if c in self.verdict_columns and text in VERDICT_CLASS:
                    v = VERDICT_CLASS[text]
                    text_html = f'<span class="badge {v}">{e(text)}</span>'
                    if v in ("fail", "diverged", "missing"):
                        row_class = (row_class + " bad").strip()
                elif c in right:
                    text_html = e(text)
                else:   # let long variants wrap after their commas
                    text_html = re.sub(r",(?=\S)", ",<wbr>", e(text))
                attr = f' class="{" ".join(cls)}"' if cls else ""
                tds.append(f"<td{attr}>{text_html}</td>")
            rc = f' class="{row_class}"' if row_class else ""
            body.append(f"<tr{rc}>{''.join(tds)}</tr>")
        dl = (f'<span class="dl{" solo" if self.caption == "" else ""}">'
              f'<a href="tables/{e(self.name)}.csv">CSV</a> · '
              f'<a href="tables/{e(self.name)}.md">Markdown</a></span>') if links else ""
        notes = "".join(f'<p class="note">{e(n)}</p>' for n in self.notes)
        cap = self.title if self.caption is None else self.caption
        cls = ' class="wide"' if self.wide else ""
        return (f'<div class="table-wrap" id="t-{e(self.name)}"><div class="caption">'
                f"{e(cap)}{dl}</div><table{cls}><thead><tr>{head}</tr></thead>"
                f"<tbody>{''.join(body)}</tbody></table>{notes}</div>")


def g4(x, dash="-"):
    """A number to 4 significant digits; dash for None/NaN."""
    if x is None or (not isinstance(x, str) and pd.isna(x)):
        return dash
    if isinstance(x, str):
        return x
    return f"{x:.4g}"


def integer(x, dash="-"):
    if x is None or (not isinstance(x, str) and pd.isna(x)):
        return dash
    return f"{int(round(float(x))):,}".replace(",", "\u2009")


def fixed(x, digits=2, dash="-"):
    if x is None or pd.isna(x):
        return dash
    return f"{x:.{digits}f}"


def percent(x, dash="-"):
    if x is None or pd.isna(x):
        return dash
    return f"{100 * x:.3g} %"


def duration(seconds):
    """A wall time as a reader takes it in: 7.2 s, 4 min 21 s, 1 h 05 min; "-" for none."""
    if seconds is None or pd.isna(seconds):
        return "-"
    s = float(seconds)
    if s < 59.95:
        return f"{s:.1f} s"
    whole = int(round(s))  # rounded first, so that 119.6 s reads 2 min 00 s, not 1 min 60 s
    if whole < 3600:
        return f"{whole // 60} min {whole % 60:02d} s"
    minutes = int(round(s / 60))
    return f"{minutes // 60} h {minutes % 60:02d} min"
