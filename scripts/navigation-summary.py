#!/usr/bin/env python3
"""Summarises `dfsr navigate` navigation.jsonl files: one row per scenario x v_max x a_max x
replan trigger x tick margin x evade x prediction (trials, success, collisions, navigation-caused
collisions, collisions by cause, replans, evasions,
flown / shortest median, time to goal median, replan latency median / p95 and its share
update / search / trajectory), then with --episodes every collision episode as a table row.
Usage: scripts/navigation-summary.py [--pairs N] [--episodes] [--reread-start] FILE...
--pairs N keeps pairs 0..N-1 (the same pairs in every cell); --reread-start labels an episode
at the flight's first sample start_in_collision (records written before that cause)."""
import argparse
import collections
import json


def quantile(v, p):
    if not v:
        return float('nan')
    v = sorted(v)
    k = (len(v) - 1) * p
    f = int(k)
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


def norm(v):
    return sum(x * x for x in v) ** 0.5


def reading(e, v_max):
    """A plain reading of an episode's facts (what the MEASUREMENTS analysis groups by)."""
    speed = norm(e.get('obstacle_velocity', [0, 0, 0]))
    toward = e['obstacle_normal_speed']
    if e['obstacle'] < 0:
        return 'static'
    if speed > 10:
        return "yaw jump of the box at a waypoint (its corners move %.0f m/s)" % speed
    if e['t'] < 0.05:
        return "start drawn inside the box's path: hit at take-off"
    if toward > v_max and e['holding']:
        return 'box faster than v_max (%g m/s) toward a stopped robot' % v_max
    if e['holding']:
        return 'box at %.2f m/s toward a stopped robot with no exit' % toward
    return 'box toward a slow robot on its plan'


def unavoidable(e, key='unavoidable_from_s'):
    """A look-back (s) of the certificate or the escape search; '-' for records before
    session 19, 'no' if none."""
    if key not in e:
        return '-'
    return '%g' % e[key] if e[key] > 0 else 'no'


def evade_mode(j):
    """The flight's evasion as the tables name it: off, on, sweep or predicted."""
    if j.get('evade_against_sweep'):
        return 'sweep'
    if j.get('evade_predicted'):
        return 'predicted'
    return 'on' if j.get('evade', False) else 'off'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--pairs', type=int)
    ap.add_argument('--episodes', action='store_true')
    ap.add_argument('--reread-start', action='store_true')
    ap.add_argument('files', nargs='+')
    a = ap.parse_args()
    rows = collections.OrderedDict()
    episodes = []
    for path in a.files:
        for line in open(path):
            j = json.loads(line)
            if a.pairs is not None and j['index'] >= a.pairs:
                continue
            key = (j['scenario'], j.get('v_max', 1.0), j.get('a_max', 3.0),
                   j.get('replan_trigger', 'corridor_changed'),
                   j.get('tick_margin', False), evade_mode(j), j['prediction_horizon_s'])
            r = rows.setdefault(key, dict(n=0, succ=0, coll=0, nav=0, causes=collections.Counter(),
                                          replans=0, ev=0, ratio=[], time=[], lat=[], up=0.0,
                                          se=0.0, tr=0.0))
            r['n'] += 1
            r['succ'] += j['success']
            r['coll'] += j['collisions']
            r['replans'] += j['replans']
            r['ev'] += j.get('evasions', 0)
            for e in j.get('collision_episodes', []):
                if a.reread_start and e['t'] <= 0.01 + 1e-9:
                    e['cause'] = 'start_in_collision'
                r['causes'][e['cause']] += 1
                # reports::CausedByNavigation: every cause but these two.
                r['nav'] += e['cause'] not in ('obstacle_overtook_robot', 'start_in_collision')
                episodes.append((j, e))
            if j['reached']:
                r['time'].append(j['time_s'])
                if j['shortest_m']:
                    r['ratio'].append(j['flown_m'] / j['shortest_m'])
            for u, s, t in zip(j['update_ms'], j['search_ms'], j['trajectory_ms']):
                r['lat'].append(u + s + t)
                r['up'] += u
                r['se'] += s
                r['tr'] += t
    print('| scenario | v_max (m/s) | a_max (m/s²) | replan trigger | tick margin | evade | '
          'prediction (s) | trials | success | collisions | navigation-caused | by cause | replans | evasions | flown / shortest median | time to goal '
          'median (s) | replan latency median / p95 (ms) | share update / search / trajectory |')
    print('|---|---:|---:|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---|---|')
    for k, r in rows.items():
        tot = r['up'] + r['se'] + r['tr']
        share = ('%.0f / %.0f / %.0f %%' % (100 * r['up'] / tot, 100 * r['se'] / tot,
                                            100 * r['tr'] / tot)) if tot else '-'
        causes = ', '.join('%s %d' % c for c in sorted(r['causes'].items())) or '-'
        print('| %s | %g | %g | %s | %s | %s | %g | %d | %d | %d | %d | %s | %d | %d | %.3f | %.2f '
              '| %.0f / %.0f | %s |' % (k[0], k[1], k[2], k[3], 'on' if k[4] else 'off', k[5], k[6],
                          r['n'], r['succ'], r['coll'], r['nav'], causes, r['replans'], r['ev'],
                          quantile(r['ratio'], .5), quantile(r['time'], .5),
                          quantile(r['lat'], .5), quantile(r['lat'], .95), share))
    if not a.episodes:
        return
    print()
    print('| scenario | evade | prediction (s) | pair | t (s) | cause | obstacle: id, speed, toward robot '
          '(m/s) | robot: speed, toward box (m/s) | robot state | box placed over robot at last '
          'tick | in a leaf | since plan (s) | unavoidable from (s) | escapable from (s) | reading |')
    print('|---|---|---:|---:|---:|---|---|---|---|---|---|---:|---:|---:|---|')
    for j, e in episodes:
        since = e['since_replan_s']
        print('| %s | %s | %g | %d | %.2f | %s | %d, %.2f, %.2f | %.2f, %.2f | %s | %s | %s | %s | %s | %s | %s |' % (
            j['scenario'], evade_mode(j), j['prediction_horizon_s'], j['index'], e['t'], e['cause'],
            e['obstacle'], norm(e.get('obstacle_velocity', [0, 0, 0])),
            e['obstacle_normal_speed'], norm(e['velocity']), -e['robot_normal_speed'],
            'stopped' if e['holding'] else 'on plan', 'yes' if e['covered_at_tick'] else 'no',
            'yes' if e['in_roadmap_leaf'] else 'no',
            '%.2f' % since if since is not None else 'never', unavoidable(e),
            unavoidable(e, 'escapable_from_s'), reading(e, j.get('v_max', 1.0))))
    # The certificate's counts per scenario, evasion and prediction (obstacle episodes only).
    print()
    print('| scenario | evade | prediction (s) | obstacle collisions | certified unavoidable (any) | '
          'certified unavoidable >= 0.5 s | not certified | of which a straight escape found | '
          'certificate ms median / max |')
    print('|---|---|---:|---:|---:|---:|---:|---:|---|')
    groups = collections.OrderedDict()
    for j, e in episodes:
        if e['obstacle'] >= 0:
            groups.setdefault((j['scenario'], evade_mode(j), j['prediction_horizon_s']),
                              []).append(e)
    for (sc, ev, pred), es in groups.items():
        known = [e for e in es if 'unavoidable_from_s' in e]
        ms = [e.get('certificate_ms', 0.0) for e in known]
        print('| %s | %s | %g | %d | %s | %s | %s | %s | %s |' % (
            sc, ev, pred, len(es),
            len([e for e in known if e['unavoidable_from_s'] > 0]) if known else '-',
            len([e for e in known if e['unavoidable_from_s'] >= 0.5]) if known else '-',
            len([e for e in known if e['unavoidable_from_s'] == 0]) if known else '-',
            len([e for e in known if e['unavoidable_from_s'] == 0 and
                 e.get('escapable_from_s', 0) > 0]) if known else '-',
            '%.1f / %.1f' % (quantile(ms, .5), max(ms)) if ms else '-'))


if __name__ == '__main__':
    main()
