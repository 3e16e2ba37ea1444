#!/usr/bin/env bash
# The cells of a matrix under GNU parallel, exactly as bench/configs/README.md documents it
# (one process and one database per cell, then `dfsr merge`), must equal a local
# `dfsr bench --jobs 2` run of the same matrix: the same cells, event counts and checks.
# Then `dfsr report` on the merged database: tables in every format, and the plots embedded
# when python3-matplotlib is there.
#
# Usage: gnu_parallel.sh DFSR_BINARY SOURCE_DIR [MATRIX]
# Exit 0 pass, 1 fail, 77 skip (GNU parallel absent).
set -euo pipefail

dfsr=$(realpath "$1")
src=$(realpath "$2")
M=$(realpath "${3:-$src/bench/configs/smoke.json}")
compare="$src/tests/slurm/compare_results.py"
python=/usr/bin/python3
[[ -x $python ]] || python=python3

if ! command -v parallel >/dev/null 2>&1; then
  echo "[parallel-test] SKIP: GNU parallel absent (Debian package parallel)"
  exit 77
fi
work=$(mktemp -d /tmp/dfsr-parallel.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
export PATH="$(dirname "$dfsr"):$PATH"  # The documented line calls plain `dfsr`.
t0=$SECONDS

# The documented one-liner (bench/configs/README.md), then the merge.
dfsr bench "$M" --list | awk -F'\t' 'NF > 2 {print $1 "\t" $2}' |
  timeout 150 parallel -j2 --colsep '\t' --halt now,fail=1 \
    dfsr bench "$M" --cell {1} --expect-key {2} --db shards/cell{1}.db --quiet
dfsr merge merged.db shards/cell*.db

timeout 150 dfsr bench "$M" --jobs 2 --db local.db --quiet >/dev/null
timeout 60 "$python" "$compare" merged.db local.db
dfsr report merged.db --out report
for f in report/report.md report/report.tex report/csv/variants_stabbing.csv; do
  [[ -s $f ]] || { echo "[parallel-test] missing $f"; exit 1; }
done
grep -q '^## Variant comparison: stabbing index' report/report.md
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  for p in times_decomposition time_vs_obstacles time_vs_polytopes coverage; do
    [[ -s report/plots/$p.png && -s report/plots/$p.svg ]] || {
      echo "[parallel-test] plot $p missing"
      exit 1
    }
    grep -q "](plots/$p.png)" report/report.md
  done
fi
echo "[parallel-test] PASS after $((SECONDS - t0)) s"
