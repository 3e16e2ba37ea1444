#!/usr/bin/env bash
# bench_jobs.sh DFSR MATRIX DB: `dfsr bench MATRIX --jobs 2` into DB (rerun: --force), and every
# child's log when it fails, so a sanitizer report in a child reaches the ctest output.
set -u
dfsr="$1" matrix="$2" db="$3"
status=0
"$dfsr" bench "$matrix" --jobs 2 --force --db "$db" || status=$?
if ((status != 0)); then
  for log in "$(dirname "$db")"/logs/cell-*.log; do
    echo "== $log"
    cat "$log"
  done
fi
exit "$status"
