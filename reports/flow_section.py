"""The flows section (only when validation cases left run files): per validation case with
records, each of its run files in RUNS/<case>/*.h5 as a row of snapshots (flow_pictures.panel):
up to 4 instants spread over the stored ones (after t = 0 when there are more than 4; over
the measured times when the case has measured surface profiles), coloured by head when the run has mound markers (a seepage run,
drawn with head contours and its markers, the movable ones red) and by pressure otherwise;
the measured surfaces (`reference_eta_t<T>:<point>` records with x in the message, gauges.py)
over the particles at their times."""
import glob
import os
import re

import flow_pictures
import gauges
from html_report import Html, Image, Section, esc
from run_files import RunFileError, open_run
from tables import slug

INSTANTS = 4
_PROFILE_TIME = re.compile(r"^eta_t(\d+(?:\.\d*)?)$")


def measured_profiles(latest_df, suite, case):
    """{time: (x, eta)} of the case's measured surface profiles, from its records."""
    out = {}
    for gs in gauges.gauge_sets(latest_df):
        m = _PROFILE_TIME.match(gs.quantity)
        if (gs.suite, gs.case) != (suite, case) or not m or not gs.has_profile():
            continue
        points = [(gs.x[g], gs.ref[g]) for g in gs.gauges if gs.ref.get(g) is not None]
        if points:
            out[float(m.group(1))] = ([p[0] for p in points], [p[1] for p in points])
    return out


def _instants(run, profiles):
    """Indices to draw: spread over the snapshots at measured times when there are any."""
    measured = [k for k, t in enumerate(run.times)
                if any(abs(t - m) <= 1e-6 for m in profiles)]
    if measured:
        return [measured[k] for k in flow_pictures.spread(len(measured), INSTANTS)]
    later = [k for k, t in enumerate(run.times) if t > 0]
    if len(run.times) > INSTANTS and later:
        # Enough to choose from: not t = 0, whose pressure no solve has set yet.
        return [later[k] for k in flow_pictures.spread(len(later), INSTANTS)]
    return flow_pictures.spread(len(run.times), INSTANTS)


def _picture(path, case, profiles):
    """(Image, None) or (None, problem) for one run file."""
    name = os.path.basename(path)
    try:
        with open_run(path) as run:
            field = "head" if run.markers is not None else "pressure"
            png, movable = flow_pictures.panel(run, _instants(run, profiles), field,
                                               profiles=profiles, title=f"{case}: {name}")
            status = run.status if run.status and run.status != "ok" else ""
            message = run.message
    except RunFileError as e:
        return None, str(e)
    words = [f"{name}: the water coloured by {field}"]
    if field == "head":
        words.append("with head contours; markers as dots, head gauges as triangles, "
                     + flow_pictures.movable_text(movable))
    if profiles:
        words.append("the measured surface as open red circles")
    if status:
        words.append(f"run {status}: {message}")
    return Image(f"flow_{slug(case)}_{slug(os.path.splitext(name)[0])}", png,
                 caption="; ".join(words) + ".", alt=f"snapshots of {case}"), None


def section(latest_df, runs_dir):
    if not runs_dir or not os.path.isdir(runs_dir) or latest_df.empty:
        return None
    cases = latest_df[latest_df["suite"] == "validation"]["case"].drop_duplicates()
    parts = []
    for case in cases:
        files = sorted(glob.glob(os.path.join(runs_dir, case, "*.h5")))
        if not files:
            continue
        parts.append(Html(f'<h3 id="flow-{slug(case)}">{esc(case)}</h3>'))
        profiles = measured_profiles(latest_df, "validation", case)
        for path in files:
            image, problem = _picture(path, case, profiles)
            parts.append(image if image is not None else Html(
                f'<p class="note">Not drawn: {esc(problem)}</p>'))
    if not parts:
        return None
    intro = Html(f"<p>Snapshots of the validation runs from their HDF5 run files "
                 f"(<code>{esc(runs_dir)}</code>; any one instant: "
                 "<code>reports/snapshot.py RUN.h5 --time T -o out.png</code>, or the XDMF "
                 "beside it in ParaView). Water particles coloured on one scale per row, walls "
                 "grey, porous regions dashed, solids filled grey.</p>")
    return Section("flows", "Flows", [intro, *parts])
