"""The front page: the verdict banner (what failed, at the top), then what was run, on
which commit and machine, and how long it took.
"""
import pandas as pd

import accuracy
from html_report import Html, Section, esc
from series import run_rows
from summary_table import MISSING_SUITE
from tables import Table, duration, fixed


def _plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")


def verdict_summary(table, problems=()):
    """(ok, headline, detail, items): the verdict in words; items are (verdict, what,
    detail) for each problem and bad record, in table order."""
    c = accuracy.counts(table)
    bad = accuracy.bad_rows(table)
    ncase = table.loc[table["suite"] != MISSING_SUITE, "case"].nunique()
    judged = c["pass"] + c["FAIL"]
    if len(bad) or problems:
        parts = []
        if problems:
            parts.append(_plural(len(problems), "run problem"))
        if c["FAIL"]:
            parts.append(_plural(c["FAIL"], "failed check"))
        for word in ("failed", "diverged"):
            runs = bad.loc[bad["verdict"] == word, ["suite", "case", "variant"]]
            if len(runs):
                parts.append(_plural(len(runs.drop_duplicates()), f"{word} run"))
        if c["MISSING"]:
            parts.append(_plural(c["MISSING"], "expected case") + " missing")
        items = [("problem", p, "") for p in problems]
        for _, r in bad.iterrows():
            what = " · ".join(str(x) for x in (r["case"], r["variant"], r["metric"]) if x)
            detail = (f"{r['value']} (tolerance {r['tolerance']})" if r["verdict"] == "FAIL"
                      else str(r["message"]))
            items.append((r["verdict"], what, detail))
        detail = (f"{c['records']} records from {_plural(ncase, 'case')}; {c['pass']} of "
                  f"{judged} judged checks pass." if c["records"] else "No records were read.")
        return False, "FAILED — " + ", ".join(parts), detail, items
    if not c["records"]:
        return False, "NO RECORDS", "Nothing was run, or the cases wrote no records.", []

    return (True, f"PASSED — all {judged} judged checks pass",
            f"{c['records']} records from {_plural(ncase, 'case')}; {c['recorded']} recorded "
            "without a tolerance; nothing failed, diverged or is missing.", [])


def banner(table, problems=(), shown=12):
    """The verdict as HTML, impossible to miss: red with what failed, or green."""
    ok, head, detail, items = verdict_summary(table, problems)
    lis = [f"<li><strong>{esc(v)}</strong> {esc(w)}" + (f": {esc(d)}" if d else "") + "</li>"
           for v, w, d in items[:shown]]
    if len(items) > shown:
        lis.append(f'<li>… and {len(items) - shown} more: see <a href="#failures">What '
                   "failed</a></li>")
    ul = f"<ul>{''.join(lis)}</ul>" if lis else ""
    return (f'<div class="banner {"ok" if ok else "bad"}" id="verdict"><div class="big">'
            f'{esc(head)}</div><div class="small">{esc(detail)}</div>{ul}</div>')


def banner_markdown(table, problems=()):
    ok, head, detail, items = verdict_summary(table, problems)
    out = [f"**{head}**", "", detail]
    if items:
        out.append("")
        out += [f"- **{v}** {w}" + (f": {d}" if d else "") for v, w, d in items]
    return "\n".join(out)


def case_table(latest_df, table):
    """Per case: runs, records by verdict, threads and wall time (summed over its runs)."""
    runs = run_rows(latest_df)
    runs = runs[~runs["derived"]] if not runs.empty else runs
    rows = []
    for (suite, case), g in table.groupby(["suite", "case"], sort=False):
        v = g["verdict"]
        r = runs[(runs["suite"] == suite) & (runs["case"] == case)] if not runs.empty else runs
        worst = next((x for x in ("MISSING", "diverged", "failed", "FAIL") if (v == x).any()),
                     "pass" if (v == "pass").any() else "recorded")
        threads = sorted({int(t) for t in r["threads"] if not pd.isna(t)}) if len(r) else []
        wall = r["wall_s"].sum() if len(r) else None
        rows.append({"suite": suite, "case": case, "runs": len(r),
                     "records": int((v != "MISSING").sum()),
                     "pass": int((v == "pass").sum()),
                     "FAIL": int((v == "FAIL").sum()),
                     "failed/diverged": int(v.isin(["failed", "diverged"]).sum()),
                     "recorded": int((v == "recorded").sum()),
                     "threads": ", ".join(map(str, threads)) or "-",
                     "wall time [s]": fixed(wall) if wall is not None else "-",
                     "wall time": duration(wall) if wall is not None else "-",
                     "verdict": worst})
    frame = pd.DataFrame(rows)
    return Table("cases", "Cases: runs, verdicts and time", frame,
                 numeric_columns=("runs", "records", "pass", "FAIL", "failed/diverged",
                                  "recorded", "wall time [s]", "wall time"),
                 notes=("wall time: the sum of the wall_s of the case's runs (one per variant; "
                        "derived records such as a case's own order fit are not runs). Cases "
                        "that ctest ran in parallel overlapped in time.",))


def _facts(items):
    return ('<dl class="facts">' + "".join(f"<dt>{esc(k)}</dt><dd>{v}</dd>" for k, v in items)
            + "</dl>")


def overview(records, latest_df, table, superseded, ctx):
    """The "What was run" section. ctx: dict with files, tiers, commit, commit_note,
    machine, generated."""
    runs = run_rows(latest_df)
    runs = runs[~runs["derived"]] if not runs.empty else runs
    m = ctx["machine"]
    items = []
    commits = latest_df["git"].value_counts() if not latest_df.empty else pd.Series(dtype=int)
    if len(commits) > 1:
        listing = ", ".join(f"<code>{esc(k)}</code> ({v} records)" for k, v in commits.items())
        items.append(("Commit", f"<strong>{len(commits)} commits mixed</strong>: {listing} — "
                      "these records come from different builds"))
    else:
        items.append(("Commit", f"<code>{esc(ctx['commit'])}</code>"
                      + (f" <span class=\"note\">({esc(ctx['commit_note'])})</span>"
                         if ctx.get("commit_note") else "")))
    suites = latest_df.groupby("suite")["case"].nunique() if not latest_df.empty else {}
    items.append(("Suites", ", ".join(f"{esc(s)} ({_plural(n, 'case')})"
                                      for s, n in dict(suites).items()) or "-"))
    links = []
    for _, r in table.drop_duplicates(["suite", "case"]).iterrows():
        anchor = accuracy.case_anchor(r["suite"], r["case"])
        links.append(f'<a href="#{anchor}">{esc(r["case"])}</a>'
                     + (" (missing)" if r["suite"] == MISSING_SUITE else ""))
    items.append(("Cases", ", ".join(links) or "-"))
    items.append(("Tiers", esc(", ".join(ctx["tiers"])) if ctx["tiers"]
                  else '<span class="note">not stated (report.py --tier NAME)</span>'))
    items.append(("Records", f"{len(latest_df)} newest of {len(records)} read from "
                  + ", ".join(f"<code>{esc(f)}</code>" for f in ctx["files"])
                  + (f"; {superseded} superseded" if superseded else "")))
    if not latest_df.empty:
        t = pd.to_datetime(latest_df["time"], utc=True)
        items.append(("Written",
                      f"{t.min():%Y-%m-%d %H:%M:%S} – {t.max():%Y-%m-%d %H:%M:%S} UTC"))
    if "host" in latest_df.columns and latest_df["host"].notna().any():
        items.append(("Hosts (records)", esc(", ".join(sorted(latest_df["host"].dropna()
                                                             .astype(str).unique())))))
    cores = f"{m['logical_cpus']} logical CPUs" + (
        f", {m['physical_cores']} physical cores" if m.get("physical_cores") else "")
    mem = f", {m['memory_gib']:.0f} GiB memory" if m.get("memory_gib") else ""
    items.append(("Machine", f"<code>{esc(m['hostname'])}</code>: {esc(m['cpu'])}; "
                  f"{esc(cores)}{esc(mem)}; {esc(m['os'])} "
                  '<span class="note">(the machine that built this report; the records do '
                  "not name theirs)</span>"))
    threads = sorted({int(x) for x in runs["threads"] if not pd.isna(x)}) if len(runs) else []
    items.append(("Threads", (", ".join(map(str, threads)) + " OpenMP thread(s) per run")
                  if threads else "-"))
    total = runs["wall_s"].sum() if len(runs) else 0.0
    items.append(("Wall time", f"<strong>{esc(duration(total))}</strong> "
                  f"({len(runs)} runs; sum of their wall_s)"))
    items.append(("Report built", esc(ctx["generated"])))
    return Section("overview", "What was run", [Html(_facts(items)), case_table(latest_df,
                                                                               table)])
