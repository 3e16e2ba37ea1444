#!/usr/bin/env python3
"""The README's ablation table (markdown) from `dfsr report`'s csv/configs_vs_faithful.csv.

Usage: scripts/ablation-table.py REPORT_DIR/csv/configs_vs_faithful.csv
"""
import csv, sys
def g(x, d=3):
    return "%.*g" % (d, float(x)) if x not in ("", None) else "—"
rows = list(csv.DictReader(open(sys.argv[1])))
print("| configuration | seeds | t_d (ms) | t_r (ms) | t_g (ms) | tick (ms) | t_d× | t_r× | t_g× [95 % CI] | tick× [95 % CI] | checked / unsafe / graph / restore |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
for r in rows:
    ci = lambda k: g(r[k+"_speedup"]) + ("" if r[k+"_speedup_lo"] == "" else " [%s, %s]" % (g(r[k+"_speedup_lo"]), g(r[k+"_speedup_hi"])))
    print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s / %s / %s / %s |" % (
        r["config"], r["seeds"], g(r["decomposition_ms"]), g(r["restoration_ms"]), g(r["graph_update_ms"]),
        g(r["tick_ms"], 4), g(r["decomposition_speedup"]), g(r["restoration_speedup"]), ci("graph_update"), ci("tick"),
        r["checked_events"], r["safety_violations"], r["graph_mismatches"], r["restore_mismatches"]))
