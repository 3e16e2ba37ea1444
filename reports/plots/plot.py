#!/usr/bin/env python3
"""Plots of a dfsr results database (reports/schema.sql), PNG and SVG each.

    python3 reports/plots/plot.py DB OUT_DIR [--where SQL-EXPR] [--only NAME ...]

Plots (file stems in OUT_DIR):
  times_<kind>        box plots of every event's time per variant combination, one panel per
                      scenario (event_samples; kinds decomposition, restoration, graph_update)
  time_vs_obstacles   mean per-event time vs dynamic obstacles, log-log (events, runs)
  time_vs_polytopes   mean per-event time vs polytope count, log-log (events, roadmap)
  coverage            polyhedronization coverage over time, one line per run (coverage_trace)

--where is the same SQL expression as `dfsr report --where`, over the view runs_with_variants
(the `runs` columns plus one column per seam by its matrix key, e.g. stabbing) (no ';';
the database is opened read-only). OUT_DIR/plots.json lists what was written:
{"plots": [{"name": ..., "caption": ...}, ...]}. `dfsr report` runs this script and embeds
the PNGs in report.md. Needs python3-matplotlib (Debian); no network, no other package.
"""

import argparse
import json
import os
import sqlite3
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")  # No display: files only.
import matplotlib.pyplot as plt  # noqa: E402

matplotlib.rcParams["svg.hashsalt"] = "dfsr"  # Reproducible SVG ids.

KINDS = [("decomposition", "decomposition"), ("restoration", "restoration"),
         ("graph_update", "graph update")]
PAPER_ORDER = {"cluster": 0, "sparse": 1, "real": 2}
PLOTS = ["times_decomposition", "times_restoration", "times_graph_update", "time_vs_obstacles",
         "time_vs_polytopes", "coverage"]


def fail(msg):
    print("plot.py: error: " + msg, file=sys.stderr)
    sys.exit(2)


def connect(path):
    if not os.path.isfile(path):
        fail("no such database file: " + path)
    uri = "file:" + os.path.abspath(path).replace("?", "%3f").replace("#", "%23") + "?mode=ro"
    try:
        con = sqlite3.connect(uri, uri=True)
        con.execute("SELECT count(*) FROM runs").fetchone()
    except sqlite3.DatabaseError as e:
        fail(path + " is not a dfsr results database: " + str(e))
    return con


def seams_of(con):
    """(matrix key, title) of every seam, in the canonical order: the database's seam table."""
    try:
        return list(con.execute("SELECT key, title FROM seams ORDER BY position"))
    except sqlite3.DatabaseError as e:
        fail("no seam table ({}): a database of schema_version 1; open it once with dfsr for "
             "writing (e.g. dfsr merge NEW.db OLD.db) to migrate it".format(e))


def select_runs(con, where, seams):
    """Run rows (dicts) satisfying the expression, in report order."""
    if ";" in where:
        fail("--where must be one SQL expression over the runs table; ';' is not allowed")
    cols = ["id", "scenario", "config", "seed", "dynamic_obstacles"] + [k for k, _ in seams]
    sql = "SELECT {} FROM runs_with_variants WHERE (\n{}\n)".format(
        ", ".join('"{}"'.format(c) for c in cols), where or "1")
    try:
        rows = [dict(zip(cols, r)) for r in con.execute(sql)]
    except sqlite3.DatabaseError as e:
        fail("--where '{}': {}".format(where, e))
    if not rows:
        fail("no run matches --where '{}'".format(where))
    for r in rows:
        for k, _ in seams:
            r[k] = r[k] or ""
    rows.sort(key=lambda r: (PAPER_ORDER.get(r["scenario"], 3), r["scenario"], r["config"],
                             *(r[k] for k, _ in seams), r["seed"]))
    return rows


def short_spec(spec, all_specs):
    """The name alone when no other spec of the seam shares it."""
    name = spec.split("(")[0]
    same = {s for s in all_specs if s.split("(")[0] == name}
    return name if len(same) == 1 else spec


def add_labels(runs, seams):
    """runs[i]["label"]: the specs of the seams that vary, the config when it varies."""
    varying = [(col, title) for col, title in seams if len({r[col] for r in runs}) > 1]
    # The config label only when it tells apart runs of the same variants (a matrix names its
    # configurations after their variants).
    configs_of = defaultdict(set)
    for r in runs:
        configs_of[tuple(r[col] for col, _ in seams)].add(r["config"])
    show_config = any(len(c) > 1 for c in configs_of.values())
    for r in runs:
        parts = [short_spec(r[col], {x[col] for x in runs}) for col, _ in varying]
        if show_config:
            parts.insert(0, r["config"])
        r["label"] = " / ".join(parts) if parts else " / ".join(
            short_spec(r[col], {r[col]}) for col, _ in seams)
    return [t for _, t in varying]


def scenarios_of(runs):
    return list(OrderedDict.fromkeys(r["scenario"] for r in runs))


def labels_of(runs):
    return list(OrderedDict.fromkeys(r["label"] for r in runs))


def save(fig, out, name, caption, manifest):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + ".png"), dpi=110, metadata={"Software": None})
    fig.savefig(os.path.join(out, name + ".svg"), metadata={"Date": None})
    plt.close(fig)
    manifest.append({"name": name, "caption": caption})


def panels(n):
    fig, axes = plt.subplots(1, n, figsize=(max(5.0, 4.6 * n), 4.4), squeeze=False)
    return fig, axes[0]


def plot_times(con, runs, kind, title, out, manifest):
    ids = {r["id"]: r for r in runs}
    samples = defaultdict(list)  # (scenario, label) -> ms
    for run_id, ms in con.execute(
            "SELECT run_id, ms FROM event_samples WHERE kind = ? AND ms IS NOT NULL", (kind,)):
        r = ids.get(run_id)
        if r is not None and ms > 0:
            samples[(r["scenario"], r["label"])].append(ms)
    if not samples:
        return
    scen = [s for s in scenarios_of(runs) if any(k[0] == s for k in samples)]
    labels = labels_of(runs)
    fig, axes = panels(len(scen))
    for ax, s in zip(axes, scen):
        present = [lab for lab in labels if samples.get((s, lab))]
        ax.boxplot([samples[(s, lab)] for lab in present], labels=present, showfliers=True,
                   flierprops={"markersize": 2, "alpha": 0.4})
        ax.set_yscale("log")
        ax.set_title(s)
        ax.set_ylabel(title + " time (ms)")
        ax.tick_params(axis="x", labelrotation=30, labelsize=8)
        for t in ax.get_xticklabels():
            t.set_horizontalalignment("right")
    save(fig, out, "times_" + kind,
         "Per-event {} time per variant (box plots over every event of the selected runs)"
         .format(title), manifest)


def event_means(con, runs):
    """(run id, kind) -> mean_ms for runs with events of that kind."""
    ids = {r["id"] for r in runs}
    means = {}
    for run_id, kind, count, mean in con.execute(
            "SELECT run_id, kind, count, mean_ms FROM events"):
        if run_id in ids and count and mean is not None and mean > 0:
            means[(run_id, kind)] = mean
    return means


def plot_versus(con, runs, xs, xlabel, name, caption, out, manifest, lines=True):
    """Mean per-event time against xs[run id] (log-log), a series per (scenario, label), the
    points averaged over seeds; `lines` joins a series' points (a swept x), else scatter."""
    means = event_means(con, runs)
    if not means:
        return
    fig, axes = panels(len(KINDS))
    markers = "osD^vP*X"
    scen = scenarios_of(runs)
    for ax, (kind, title) in zip(axes, KINDS):
        series = defaultdict(lambda: defaultdict(list))  # (scenario, label) -> x -> [y]
        for r in runs:
            y = means.get((r["id"], kind))
            x = xs.get(r["id"])
            if y is not None and x:
                series[(r["scenario"], r["label"])][x].append(y)
        for (s, lab), pts in sorted(series.items(), key=lambda kv: (scen.index(kv[0][0]),
                                                                    kv[0][1])):
            px = sorted(pts)
            py = [sum(pts[x]) / len(pts[x]) for x in px]
            ax.plot(px, py, marker=markers[scen.index(s) % len(markers)], linestyle="-" if lines else "none",
                    label="{}: {}".format(s, lab))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("mean {} time (ms)".format(title))
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        axes[-1].legend(handles, labels, fontsize=7, loc="best")
    save(fig, out, name, caption, manifest)


def plot_coverage(con, runs, out, manifest):
    ids = {r["id"]: r for r in runs}
    traces = defaultdict(list)
    for run_id, seconds, coverage in con.execute(
            "SELECT run_id, seconds, coverage FROM coverage_trace ORDER BY run_id, idx"):
        if run_id in ids and seconds is not None and coverage is not None:
            traces[run_id].append((seconds, coverage))
    if not traces:
        return
    scen = [s for s in scenarios_of(runs) if any(ids[i]["scenario"] == s for i in traces)]
    labels = labels_of(runs)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = panels(len(scen))
    for ax, s in zip(axes, scen):
        shown = set()
        for r in runs:
            t = traces.get(r["id"])
            if r["scenario"] != s or not t:
                continue
            i = labels.index(r["label"])
            ax.plot([p[0] for p in t], [p[1] for p in t], color=colors[i % len(colors)],
                    linewidth=1, alpha=0.8, label=None if r["label"] in shown else r["label"])
            shown.add(r["label"])
        ax.set_title(s)
        ax.set_xlabel("polyhedronization time (s)")
        ax.set_ylabel("coverage ρ")
        ax.set_ylim(0, 1)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    save(fig, out, "coverage", "Polyhedronization coverage over time (one line per run)",
         manifest)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("db")
    ap.add_argument("out")
    ap.add_argument("--where", default="")
    ap.add_argument("--only", nargs="*", choices=PLOTS, help="plots to write (default all)")
    a = ap.parse_args()
    con = connect(a.db)
    seams = seams_of(con)
    runs = select_runs(con, a.where, seams)
    add_labels(runs, seams)
    os.makedirs(a.out, exist_ok=True)
    want = set(a.only or PLOTS)
    manifest = []
    for kind, title in KINDS:
        if "times_" + kind in want:
            plot_times(con, runs, kind, title, a.out, manifest)
    if "time_vs_obstacles" in want:
        plot_versus(con, runs, {r["id"]: r["dynamic_obstacles"] for r in runs},
                    "dynamic obstacles", "time_vs_obstacles",
                    "Mean per-event time vs number of dynamic obstacles (log-log, mean over "
                    "seeds)", a.out, manifest)
    if "time_vs_polytopes" in want:
        xs = {i: n for i, n in con.execute("SELECT run_id, polytopes FROM roadmap")}
        plot_versus(con, runs, xs, "polytopes", "time_vs_polytopes",
                    "Mean per-event time vs polytope count (log-log, one point per polytope count, "
                    "mean over its runs)", a.out, manifest, lines=False)
    if "coverage" in want:
        plot_coverage(con, runs, a.out, manifest)
    with open(os.path.join(a.out, "plots.json"), "w") as f:
        json.dump({"plots": manifest}, f, indent=1)
        f.write("\n")
    for p in manifest:
        print(os.path.join(a.out, p["name"] + ".png"))


if __name__ == "__main__":
    main()
