"""The report page: sections of tables, images and HTML snippets, rendered as one
self-contained index.html (small embedded CSS, images as base64 PNG).

Section(id, title, parts), Image(name, png, caption), Html(text); render(title, subtitle,
banner, sections) -> str.
"""
import base64
import html
from dataclasses import dataclass, field

from tables import Table

CSS = """
:root { --fg:#1f2328; --muted:#59636e; --line:#d1d9e0; --bg:#ffffff; --soft:#f6f8fa;
  --pass:#1a7f37; --pass-bg:#dafbe1; --fail:#cf222e; --fail-bg:#ffebe9;
  --div:#8250df; --div-bg:#fbefff; --miss:#bc4c00; --miss-bg:#fff1e5; --warn:#9a6700;
  --warn-bg:#fff8c5; --accent:#0969da; }
* { box-sizing: border-box; }
body { margin:0; color:var(--fg); background:var(--bg); line-height:1.45;
  font:15px/1.45 -apple-system, "Segoe UI", "DejaVu Sans", Helvetica, Arial, sans-serif; }
header { background:#12263a; color:#fff; padding:18px 32px 14px; }
header h1 { margin:0 0 4px; font-size:24px; font-weight:600; }
header .sub { color:#c9d6e3; font-size:14px; }
nav { position:sticky; top:0; z-index:5; background:#fff; border-bottom:1px solid var(--line);
  padding:8px 32px; font-size:14px; }
nav a { color:var(--accent); text-decoration:none; margin-right:18px; white-space:nowrap; }
nav a:hover { text-decoration:underline; }
main { max-width:1240px; margin:0 auto; padding:8px 32px 48px; }
/* Sections off screen are laid out when scrolled to: the page holds thousands of table rows
   and some 200 charts, and laying them all out took most of its opening time. */
main > section { content-visibility:auto; contain-intrinsic-size:auto 1500px; }
h2 { font-size:21px; border-bottom:2px solid var(--line); padding-bottom:4px; margin:34px 0 12px;
  scroll-margin-top:48px; }
h3 { font-size:17px; margin:26px 0 8px; scroll-margin-top:48px; }
h4 { font-size:15px; margin:18px 0 6px; color:var(--muted); }
p { margin:6px 0 10px; max-width:980px; }
.banner { margin:20px 0 8px; padding:16px 20px; border-radius:8px; border-left:8px solid; }
.banner .big { font-size:26px; font-weight:700; letter-spacing:.2px; }
.banner .small { font-size:14px; margin-top:4px; }
.banner.ok { background:var(--pass-bg); border-color:var(--pass); color:#0f4d22; }
.banner.bad { background:var(--fail-bg); border-color:var(--fail); color:#82071e; }
.banner ul { margin:8px 0 0 0; padding-left:20px; font-size:14px; }
.facts { display:grid; grid-template-columns: max-content 1fr; gap:3px 18px; margin:8px 0 14px;
  font-size:14px; }
.facts dt { color:var(--muted); } .facts dd { margin:0; }
.table-wrap { margin:10px 0 18px; overflow-x:auto; }
.caption { font-weight:600; font-size:14px; margin:0 0 4px; }
.caption .dl { font-weight:400; font-size:12px; margin-left:12px; }
.caption .dl a { color:var(--accent); }
.caption .dl.solo { margin-left:0; }
table { border-collapse:collapse; font-size:13.5px; min-width:40%; }
table.wide { width:100%; }
th, td { border:1px solid var(--line); padding:4px 9px; text-align:left; vertical-align:top; }
th { background:var(--soft); font-weight:600; }
td.num, th.num { text-align:right; font-variant-numeric:tabular-nums; }
td.num { white-space:nowrap; }
tbody tr:nth-child(even) td { background:#fbfcfd; }
tbody tr.bad td { background:#fff5f5; }
tbody tr.group-start td { border-top:2px solid #afb8c1; }
.badge { display:inline-block; padding:0 8px; border-radius:10px; font-size:12px; font-weight:600;
  white-space:nowrap; }
.badge.pass { background:var(--pass-bg); color:var(--pass); }
.badge.fail { background:var(--fail); color:#fff; }
.badge.diverged { background:var(--div); color:#fff; }
.badge.missing { background:var(--miss); color:#fff; }
.badge.recorded { background:#eaeef2; color:var(--muted); }
.badge.warn { background:var(--warn-bg); color:var(--warn); }
.note { font-size:13px; color:var(--muted); margin:4px 0; max-width:980px; }
figure { margin:12px 0 22px; }
figure img { max-width:100%; height:auto; border:1px solid var(--line); border-radius:6px; }
figcaption { font-size:13px; color:var(--muted); margin-top:4px; max-width:980px; }
p.reading { font-weight:600; margin:-14px 0 22px; }
details { margin:6px 0; border:1px solid var(--line); border-radius:6px; padding:4px 12px; }
details > summary { cursor:pointer; font-weight:600; font-size:14px; padding:2px 0; }
details[open] > summary { margin-bottom:6px; }
.rules { font-size:13.5px; margin:2px 0 18px; padding-left:18px; }
.swatch { display:inline-block; width:12px; height:12px; border-radius:2px; margin-right:6px;
  vertical-align:-1px; }
code { background:var(--soft); padding:0 4px; border-radius:4px; font-size:92%; }
footer { color:var(--muted); font-size:12px; border-top:1px solid var(--line); padding:10px 32px; }
"""


@dataclass
class Image:
    name: str        # file stem under charts/
    png: bytes
    caption: str = ""
    alt: str = ""


@dataclass
class Html:
    text: str        # trusted HTML built by the report (escape data before putting it here)


@dataclass
class Section:
    id: str
    title: str
    parts: list = field(default_factory=list)
    in_nav: bool = True


def esc(x):
    return html.escape(str(x))


def _part(p):
    if isinstance(p, Table):
        return p.to_html()
    if isinstance(p, Image):
        data = base64.b64encode(p.png).decode("ascii")
        cap = f"<figcaption>{esc(p.caption)}</figcaption>" if p.caption else ""
        return (f'<figure id="f-{esc(p.name)}"><img src="data:image/png;base64,{data}" '
                f'alt="{esc(p.alt or p.caption or p.name)}">{cap}</figure>')
    if isinstance(p, Html):
        return p.text
    raise TypeError(f"unknown report part {type(p).__name__}")


def render(title, subtitle, banner, sections, footer=""):
    nav = "".join(f'<a href="#{esc(s.id)}">{esc(s.title)}</a>' for s in sections if s.in_nav)
    body = []
    for s in sections:
        body.append(f'<section id="{esc(s.id)}"><h2>{esc(s.title)}</h2>')
        body.extend(_part(p) for p in s.parts)
        body.append("</section>")
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
        f"<title>{esc(title)}</title><style>{CSS}</style></head><body>"
        f"<header><h1>{esc(title)}</h1><div class=\"sub\">{esc(subtitle)}</div></header>"
        f"<nav>{nav}</nav><main>{banner}{''.join(body)}</main>"
        f"<footer>{esc(footer)}</footer></body></html>\n")
