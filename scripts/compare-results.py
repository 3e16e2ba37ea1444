#!/usr/bin/env python3
"""Compares two results.jsonl files on everything that is not a timing or context:
scenario, config, seed, variants, map, roadmap counts, event counts, checks, counters,
parameters. Usage: scripts/compare-results.py BEFORE.jsonl AFTER.jsonl (e.g. two `dfsr paper` runs,
before and after a refactor that must not change any result). Exit 1 on any difference."""
import json, sys

def key(r): return (r["scenario"], r["config"], r["seed"])

def facts(r):
    ev = {k: v["count"] for k, v in r["events"].items()}
    rm = {k: r["roadmap"][k] for k in ("polytopes", "edges", "coverage", "samples", "rejected")}
    return {"variants": r["variants"], "map": r["map"], "roadmap": rm, "events": ev,
            "checks": r["checks"], "counters": r.get("counters", {}),
            "parameters": r.get("parameters", {})}

def load(p): return {key(r): facts(r) for r in map(json.loads, open(p))}

a, b = load(sys.argv[1]), load(sys.argv[2])
bad = 0
for k in sorted(set(a) | set(b)):
    if k not in a or k not in b:
        print("only in", "before" if k in a else "after", k); bad += 1; continue
    for f in a[k]:
        if a[k][f] != b[k][f]:
            bad += 1
            print(k, f, "\n  before:", a[k][f], "\n  after: ", b[k][f])
print(f"{len(a)} runs before, {len(b)} after, {bad} differences")
sys.exit(1 if bad else 0)
