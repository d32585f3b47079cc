"""The V&V report: builds DIR/<date>_<commit>/ from metric records, with a self-contained
index.html (front page with the verdict, accuracy versus cost, snapshots of the validation
flows, accuracy tables, convergence and GCI, stability maps, gauges, piping maps, history),
every table as Markdown and CSV in tables/, every chart as PNG in charts/, report.md, and a
copy of the records as metrics.jsonl.

Usage: /usr/bin/python3 reports/report.py RESULTS.jsonl [MORE.jsonl ...] [--out DIR]
           [--expect CASE ...] [--title TEXT] [--tier NAME ...] [--history ROOT]
           [--problem TEXT ...] [--keep-going] [--name NAME] [--benchmarks FOLDER]
           [--peer FOLDER] [--runs FOLDER]

Put the records files first: --expect, --tier and --problem take every name that follows.
Prints the path of index.html. Exit status: 0 report written and nothing failed, diverged
or is missing; 1 report written and something did (or a --problem was given); 2 bad input
(a records file missing or malformed, unless --keep-going) or the report cannot be written.
"""
import argparse
import multiprocessing
import os
import shutil
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor
from datetime import datetime, timezone

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import accuracy  # noqa: E402
import benchmark_section  # noqa: E402
import convergence_section  # noqa: E402
import peer_section  # noqa: E402
import cost_section  # noqa: E402
import flow_section  # noqa: E402
import frontpage  # noqa: E402
import gauge_section  # noqa: E402
import history  # noqa: E402
import output  # noqa: E402
import piping_section  # noqa: E402
import stability_section  # noqa: E402
from html_report import Html, Section, esc  # noqa: E402
from machine import machine_info  # noqa: E402
from metric_records import REQUIRED, latest, read_records  # noqa: E402
from summary_table import BAD  # noqa: E402

TITLE = "seepsph verification & validation report"
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_inputs(paths, keep_going):
    """(records, raw text per file, problems). Raises SystemExit(2) on a bad file unless
    keep_going, which turns it into a problem listed on the front page."""
    frames, texts, problems = [], [], []
    for path in paths:
        try:
            frames.append(read_records(path))
            with open(path, encoding="utf-8") as f:
                texts.append(f.read())
        except OSError as e:
            msg = f"cannot read records file {path}: {e.strerror or e}"
            if not keep_going:
                raise SystemExit(_fail(msg))
            problems.append(msg)
        except ValueError as e:
            msg = f"malformed record at {e}"
            if not keep_going:
                raise SystemExit(_fail(msg))
            problems.append(msg)
    frames = [f for f in frames if not f.empty]
    records = pd.concat(frames, ignore_index=True) if frames else read_empty()
    return records, texts, problems


def read_empty():
    df = pd.DataFrame(columns=[*REQUIRED, "_file", "_line"])
    return df


def _fail(msg):
    print(f"report: error: {msg}", file=sys.stderr)
    return 2


def commit_of(records):
    """(commit, note): the commit of the newest record, else git rev-parse of this checkout."""
    if not records.empty:
        t = pd.to_datetime(records["time"], utc=True)
        newest = records.assign(_t=t).sort_values("_t", kind="stable")
        for g in reversed(list(newest["git"])):
            if isinstance(g, str) and g and g != "unknown":
                return g, ""
    try:
        out = subprocess.run(["git", "-C", REPO, "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, timeout=20)
        if out.returncode == 0 and out.stdout.strip():
            return out.stdout.strip(), "the records name no commit: from git rev-parse"
    except (OSError, subprocess.SubprocessError):
        pass
    return "unknown", "the records name no commit and git rev-parse failed"


def date_of(records):
    if records.empty:
        return datetime.now(timezone.utc).strftime("%Y-%m-%d")
    return pd.to_datetime(records["time"], utc=True).max().strftime("%Y-%m-%d")


def _prepare(folder):
    """Clears what an earlier report left in its own folder (tables/, charts/)."""
    if os.path.isfile(os.path.join(folder, "index.html")):
        for sub in ("tables", "charts"):
            shutil.rmtree(os.path.join(folder, sub), ignore_errors=True)
    os.makedirs(folder, exist_ok=True)


def about_section(argv, files):
    e = esc
    cmd = " ".join(["reports/report.py", *map(e, argv)])
    return Section("about", "About this report", [Html(
        "<p>Built by <code>reports/report.py</code> from the metric records "
        "(<code>docs/metric-records.md</code>); the conventions for order records, stability "
        "sweeps, gauges and piping maps are in <code>reports/README.md</code>. Files beside this page: "
        "<a href=\"report.md\">report.md</a> (every table in Markdown), <code>tables/</code> "
        "(each table as .md and .csv, full precision in the CSV), <code>charts/</code> "
        "(every chart as PNG), <a href=\"metrics.jsonl\">metrics.jsonl</a> (a copy of the "
        f"records read: {', '.join(f'<code>{e(f)}</code>' for f in files)}).</p>"
        f"<p class=\"note\">Command: <code>{cmd}</code></p>")], in_nav=False)


def build(args, argv=()):
    """Builds the report; returns (index path, exit status)."""
    records, texts, problems = read_inputs(args.records, args.keep_going)
    problems = [*problems, *args.problem]
    df = latest(records)
    table, superseded = accuracy.judged(records, args.expect)
    commit, note = commit_of(records)
    name = args.name or f"{date_of(records)}_{commit}"
    out_root = args.out or os.path.join(os.path.dirname(os.path.abspath(args.records[0])),
                                        "reports")
    folder = os.path.join(out_root, name)
    _prepare(folder)
    with open(os.path.join(folder, "metrics.jsonl"), "w", encoding="utf-8") as f:
        for t in texts:
            f.write(t if t.endswith("\n") or not t else t + "\n")

    m = machine_info()
    now = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    ctx = {"files": args.records, "tiers": args.tier, "commit": commit, "commit_note": note,
           "machine": m, "generated": f"{now} on {m['hostname']}"}
    banner = frontpage.banner(table, problems)
    sections = []
    if problems or table["verdict"].isin(BAD).any():
        sections.append(Section("failures", "What failed", [
            accuracy.failure_table(table, problems)]))
    sections.append(frontpage.overview(records, df, table, superseded, ctx))
    runs = args.runs if args.runs is not None else os.path.join(
        os.path.dirname(os.path.abspath(args.records[0])), "runs")
    # The chart sections are independent and draw most of the report's ~170 charts (0.3-0.4 s
    # each, most of its time): one process per core draws them, the largest first.
    with ProcessPoolExecutor(max_workers=max(1, min(os.cpu_count() or 1, 4)),
                             mp_context=multiprocessing.get_context("fork")) as pool:
        cost = pool.submit(cost_section.section, df, peer_section.read_runs(args.peer))
        convergence = pool.submit(convergence_section.section, df)
        flows = pool.submit(flow_section.section, df, runs)
        optional = [pool.submit(f, df) for f in (stability_section.section,
                                                 gauge_section.section, piping_section.section)]
        # Accuracy versus cost leads (the report's question: which method and setting gives
        # what for what it costs), before the pictures of the flows, which judge nothing.
        sections.append(cost.result())
        if flows.result() is not None:
            sections.append(flows.result())
        sections.append(accuracy.section(table, superseded))
        sections.append(convergence.result())
        sections.extend(s for s in (o.result() for o in optional) if s is not None)
    if args.history:
        sections.append(history.section(args.history))
    if args.benchmarks:
        sections.append(benchmark_section.section(args.benchmarks))
    if args.peer:
        sections.append(peer_section.section(args.peer))
    sections.append(about_section(argv, args.records))
    subtitle = f"commit {commit} · {len(df)} records · built {now} on {m['hostname']}"
    title = args.title or TITLE
    index = output.write(folder, title, subtitle, banner, sections,
                         summary_md=frontpage.banner_markdown(table, problems),
                         extra_tables=[accuracy.all_records_table(table)],
                         footer=f"reports/report.py · {now}")
    bad = bool(problems) or table["verdict"].isin(BAD).any()
    return index, 1 if bad else 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("records", nargs="+", metavar="RESULTS.jsonl")
    p.add_argument("--out", metavar="DIR",
                   help="where the report folder goes (default: reports/ beside the first "
                        "records file)")
    p.add_argument("--expect", nargs="+", default=[], metavar="CASE",
                   help="cases that must have records (a missing one is listed and fails)")
    p.add_argument("--title", help=f"page title (default '{TITLE}')")
    p.add_argument("--tier", nargs="+", default=[], metavar="NAME",
                   help="the tiers that were run (quick, nightly), named on the front page")
    p.add_argument("--history", metavar="ROOT",
                   help="add the trends of the report folders under ROOT")
    p.add_argument("--problem", nargs="+", default=[], metavar="TEXT",
                   help="problems of the run to list at the top (e.g. 'build failed')")
    p.add_argument("--keep-going", action="store_true",
                   help="list a missing or malformed records file as a problem instead of "
                        "stopping with status 2")
    p.add_argument("--name", help="the report folder's name (default DATE_COMMIT)")
    p.add_argument("--benchmarks", metavar="FOLDER",
                   help="add the benchmark-regression table and chart that ci/bench --check "
                        "left in FOLDER")
    p.add_argument("--peer", metavar="FOLDER",
                   help="add the peer comparisons (tables and charts) that ci/peer "
                        "(benchmarks/peer_taylor_green.py, peer_dam_break.py) wrote to FOLDER")
    p.add_argument("--runs", metavar="FOLDER",
                   help="draw the validation cases' run files FOLDER/<case>/*.h5 (default: "
                        "runs/ beside the first records file; '' for none)")
    argv = sys.argv[1:] if argv is None else list(argv)
    args = p.parse_args(argv)
    try:
        index, status = build(args, argv)
    except SystemExit as e:
        return e.code
    except OSError as e:
        print(f"report: error: cannot write the report: {e}", file=sys.stderr)
        return 2
    print(index)
    return status


if __name__ == "__main__":
    sys.exit(main())
