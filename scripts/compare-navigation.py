#!/usr/bin/env python3
"""Compares two `dfsr navigate` navigation.jsonl files flight by flight on everything that is
not a timing or the build context (success, collisions and their episodes, replans, QP
attempts and iterations, time, flown length, ...): the check that a change leaves flights
unchanged. Usage: scripts/compare-navigation.py BEFORE.jsonl AFTER.jsonl. Exit 1 on any
difference."""
import json
import sys

TIMINGS = {'context', 'update_ms', 'search_ms', 'trajectory_ms'}


def facts(j):
    out = {k: v for k, v in j.items() if k not in TIMINGS}
    out['collision_episodes'] = [{k: v for k, v in e.items() if k != 'certificate_ms'}
                                 for e in j.get('collision_episodes', [])]
    return out


def load(path):
    flights = {}
    for line in open(path):
        j = json.loads(line)
        flights[(json.dumps(j['cell'], sort_keys=True), j['experiment'], j['index'])] = facts(j)
    return flights


a, b = load(sys.argv[1]), load(sys.argv[2])
bad = 0
for k in sorted(set(a) | set(b)):
    if k not in a or k not in b:
        print('only in', 'before' if k in a else 'after', k)
        bad += 1
        continue
    for f in sorted(set(a[k]) | set(b[k])):
        if a[k].get(f) != b[k].get(f):
            bad += 1
            print(k[1], k[2], f, '\n  before:', a[k].get(f), '\n  after: ', b[k].get(f))
print(f'{len(a)} flights before, {len(b)} after, {bad} differences')
sys.exit(1 if bad else 0)
