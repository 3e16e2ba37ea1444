#!/usr/bin/env bash
# dfsr_event_profile --per-event: one line per event, whose counters add up to the run's totals.
# Usage: event_profile_per_event.sh DFSR_EVENT_PROFILE
set -euo pipefail
out=$("$1" --scenario cluster --ticks 3 --per-event)
echo "$out"
awk '
  /^  event [0-9]+ \(obstacle/ {
    ++n
    if ($2 != n) { print "event " $2 " out of order (expected " n ")"; bad = 1 }
    for (i = 1; i <= NF; ++i) {
      v = $(i + 1); gsub(/[,;]/, "", v)
      if ($i == "pairs") p += v
      if ($i == "LPs") l += v
      if ($i == "doors") d += v
      if ($i == "roots") r += v
      if ($i == "warm") { split(v, w, "/"); wt += w[1]; wh += w[2] }
      if ($i == "certified") c += v
      if ($i == "pieces") pc += v
      if ($i == "unchanged") u += v
    }
  }
  / events, wall / { for (i = 1; i <= NF; ++i) if ($(i + 1) ~ /^events,/) events = $i }
  /^  door pairs [0-9]/ {
    line = $0; gsub(/[,(]/, " ", line); split(line, f, " ")
    tp = f[3]; tl = f[5]; td = f[7]; tr = f[10]
  }
  /^  warm-started door LPs/ { line = $0; gsub(/[,;]/, " ", line); split(line, f, " "); twt = f[4]; twh = f[10]; tc = f[NF] }
  /^  pieces [0-9]/ { line = $0; gsub(/,/, " ", line); split(line, f, " "); tpc = f[2]; tu = f[NF] }
  END {
    if (n == 0 || n != events) { print "event lines " n " != events " events; bad = 1 }
    got = p " " l " " d " " r " " wt " " wh " " c " " pc " " u
    want = tp " " tl " " td " " tr " " twt " " twh " " tc " " tpc " " tu
    if (got != want) { print "per-event sums " got " != totals " want; bad = 1 }
    if (p == 0 || wt == 0 || u == 0) { print "a counter is never non-zero: " got; bad = 1 }
    if (bad) exit 1
    print "ok: " n " events, sums " got
  }' <<<"$out"
