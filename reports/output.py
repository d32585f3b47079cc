"""Writes a rendered report to its folder: index.html, every table as tables/NAME.md and
tables/NAME.csv, every chart as charts/NAME.png, and report.md (all tables in one
Markdown file, in page order)."""
import html
import os
import re

from html_report import Html, Image, render
from tables import Table


def _unique(parts):
    """Makes table and image names unique across the page (a second 'x' becomes 'x-2')."""
    seen = {}
    for p in parts:
        if isinstance(p, (Table, Image)):
            key = (type(p).__name__, p.name)
            n = seen.get(key, 0) + 1
            seen[key] = n
            if n > 1:
                p.name = f"{p.name}-{n}"


def _strip_tags(text):
    return html.unescape(re.sub(r"<[^>]+>", "", text))


def write(folder, title, subtitle, banner, sections, summary_md="", footer="",
          extra_tables=()):
    """Writes everything; extra_tables are written as files only (not on the page).
    Returns the path of index.html."""
    os.makedirs(folder, exist_ok=True)
    parts = [p for s in sections for p in s.parts]
    _unique(parts)
    md = [f"# {title}", "", subtitle, ""]
    if summary_md:
        md += [summary_md, ""]
    for s in sections:
        md += [f"## {s.title}", ""]
        for p in s.parts:
            if isinstance(p, Table):
                p.write(folder)
                md.append(p.to_markdown(heading="**"))
            elif isinstance(p, Image):
                os.makedirs(os.path.join(folder, "charts"), exist_ok=True)
                with open(os.path.join(folder, "charts", f"{p.name}.png"), "wb") as f:
                    f.write(p.png)
                md += [f"![{p.caption or p.name}](charts/{p.name}.png)", ""]
            elif isinstance(p, Html) and p.text.startswith("<h"):
                level = "###" if p.text.startswith("<h3") else "####"
                md += [f"{level} {_strip_tags(p.text)}", ""]
            elif isinstance(p, Html) and p.text.startswith("<p"):
                md += [_strip_tags(p.text).strip(), ""]
            elif isinstance(p, Html) and p.text.startswith("<dl"):
                pairs = re.findall(r"<dt>(.*?)</dt><dd>(.*?)</dd>", p.text, re.S)
                md += [f"- **{_strip_tags(k)}**: {_strip_tags(v)}" for k, v in pairs] + [""]
            elif isinstance(p, Html) and p.text.startswith("<ul"):
                items = re.findall(r"<li>(.*?)</li>", p.text, re.S)
                md += [f"- {_strip_tags(i)}" for i in items] + [""]
    for t in extra_tables:
        t.write(folder)
    with open(os.path.join(folder, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(md))
    index = os.path.join(folder, "index.html")
    with open(index, "w", encoding="utf-8") as f:
        f.write(render(title, subtitle, banner, sections, footer))
    return index
