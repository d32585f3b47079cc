"""What the peer comparisons (peer_taylor_green.py, peer_dam_break.py) do alike: run a program
on a given number of threads and time it, read PySPH's own run time from its output, read a
case's records, and draw the error against the solve time of each code's runs."""
import json
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "reports"))


def run_timed(cmd, threads):
    """cmd run with OMP_NUM_THREADS = threads: (its return code, stdout + stderr, wall [s])."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
    return proc.returncode, proc.stdout + proc.stderr, time.monotonic() - start


def pysph_run_seconds(text):
    """PySPH's "Run took" (the solve: without the setup and its one-time Cython build), or None
    when the output has none (the run failed)."""
    found = re.search(r"Run took:\s*([0-9.eE+-]+)", text)
    return float(found.group(1)) if found else None


def fresh_results(folder):
    """FOLDER, made, and its records file, removed: the cases append to it, and only this run's
    records are wanted."""
    os.makedirs(folder, exist_ok=True)
    records_file = os.path.join(folder, "metrics.jsonl")
    if os.path.exists(records_file):
        os.remove(records_file)
    return records_file


def read_records(records_file):
    if not os.path.isfile(records_file):
        return []
    with open(records_file, encoding="utf-8") as f:
        return [json.loads(line) for line in f]


def write_outputs(folder, outputs):
    """Each of outputs (file name: a DataFrame, written as CSV; text; or PNG bytes) into
    folder."""
    for name, content in outputs.items():
        path = os.path.join(folder, name)
        if isinstance(content, bytes):
            with open(path, "wb") as f:
                f.write(content)
        elif isinstance(content, str):
            with open(path, "w", encoding="utf-8") as f:
                f.write(content)
        else:
            content.to_csv(path, index=False)


def pysph_missing(script):
    """A message when PySPH cannot be imported, else None."""
    try:
        import pysph  # noqa: F401
    except ImportError:
        return f"{script}: PySPH is missing (Debian package python3-pysph)"
    return None


def error_against_time(df, group, order, error, label, ylabel, title):
    """A PNG: error against solve_s, one line a group (in the order of df), along the column
    order, each point labelled by label(row); a run without a positive error and time (a
    failed one) is left out."""
    from charts import STYLE, _legend_below, _png, _style, log_axis
    import matplotlib.pyplot as plt
    shown = df[(df["solve_s"] > 0) & (df[error] > 0)]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        handles, labels = [], []
        for i, (name, g) in enumerate(shown.groupby(group, sort=False)):
            g = g.sort_values(order)
            (line,) = ax.plot(g["solve_s"], g[error], lw=1.6, ms=6, **_style(i))
            for _, r in g.iterrows():
                ax.annotate(label(r), (r["solve_s"], r[error]), textcoords="offset points",
                            xytext=(5, 5), fontsize=8)
            handles.append(line)
            labels.append(name)
        log_axis(ax, "x", list(shown["solve_s"]), plain=True)
        log_axis(ax, "y", list(shown[error]))
        ax.set_xlabel("solve time [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        _legend_below(fig, handles, labels)
        return _png(fig)
