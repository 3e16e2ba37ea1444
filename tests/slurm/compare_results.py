#!/usr/bin/env python3
"""Compares two dfsr results databases as results, not as files.

    compare_results.py A.db B.db

Equal means: the same set of cells (cell_key) and, per cell, the same identity (scenario,
config, seed, variants, parameters), map facts, roadmap (polytopes, edges, samples, rejected),
event counts per kind, number of event samples per kind, coverage-trace length and checks.
Timings (and context: host, date) are not compared: they differ between any two runs.
Exit 0 when equal, 1 with the differences listed, 2 on a bad database.
"""

import sqlite3
import sys


def load(path):
    try:
        con = sqlite3.connect("file:" + path + "?mode=ro", uri=True)
        runs = con.execute(
            "SELECT id, cell_key, scenario, config, seed, map_description, dynamic_obstacles, "
            "ticks FROM runs").fetchall()
    except sqlite3.DatabaseError as e:
        print("compare_results: {}: {}".format(path, e), file=sys.stderr)
        sys.exit(2)
    by_id = {r[0]: r[1] for r in runs}
    cells = {r[1]: {"run": r[2:]} for r in runs}

    def attach(name, sql):
        for row in con.execute(sql):
            cells[by_id[row[0]]].setdefault(name, []).append(tuple(row[1:]))

    attach("variants", "SELECT run_id, seam, spec FROM run_variants ORDER BY run_id, seam")
    attach("parameters", "SELECT run_id, key, value FROM run_parameters ORDER BY run_id, key")
    attach("events", "SELECT run_id, kind, count FROM events ORDER BY run_id, kind")
    attach("samples", "SELECT run_id, kind, count(*) FROM event_samples "
                      "GROUP BY run_id, kind ORDER BY run_id, kind")
    attach("roadmap", "SELECT run_id, polytopes, edges, samples, rejected FROM roadmap")
    attach("coverage_trace", "SELECT run_id, count(*) FROM coverage_trace GROUP BY run_id")
    attach("checks", "SELECT run_id, checked_events, safety_violations, graph_mismatches, "
                     "restore_mismatches, ok FROM checks")
    return cells


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    a, b = load(sys.argv[1]), load(sys.argv[2])
    problems = []
    for key in sorted(set(a) - set(b)):
        problems.append("cell {} only in {}".format(key, sys.argv[1]))
    for key in sorted(set(b) - set(a)):
        problems.append("cell {} only in {}".format(key, sys.argv[2]))
    for key in sorted(set(a) & set(b)):
        for part in sorted(set(a[key]) | set(b[key])):
            if a[key].get(part) != b[key].get(part):
                problems.append("cell {} {}: {} vs {}".format(key, part, a[key].get(part),
                                                               b[key].get(part)))
    for p in problems[:40]:
        print("compare_results: " + p)
    if problems:
        print("compare_results: {} differences".format(len(problems)))
        sys.exit(1)
    n_ok = sum(1 for k in a if a[k].get("checks", [(0,) * 6])[0][-1] == 1)
    print("compare_results: equal: {} cells ({} with every check passed)".format(len(a), n_ok))


if __name__ == "__main__":
    main()
