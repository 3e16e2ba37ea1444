#!/usr/bin/env bash
# fuzz/run.sh BUILD_DIR SECONDS [TARGET...]: runs each fuzz target of BUILD_DIR (a DFSR_FUZZ=ON
# tree, `make fuzz`) for SECONDS on its seeds and dictionary, then prints one line per target:
# inputs executed, executions per second and the corpus it ended with. Exits 1 if any target
# found a crash, a leak, undefined behaviour, a timeout or an out-of-memory input; the input is
# kept in BUILD_DIR/fuzz-artifacts/TARGET/ (make it a regression test: fuzz/README.md).
# FUZZ_SEED=N (N > 0) fixes libFuzzer's random seed, so a run's inputs depend only on the seeds
# and the time budget (CI sets it: a landing must not hinge on a lucky draw); unset or 0 draws
# a new seed each run (local bug hunting).
set -euo pipefail

if (($# < 2)); then
  echo "usage: fuzz/run.sh BUILD_DIR SECONDS [TARGET...]" >&2
  exit 2
fi
build="$(cd "$1" && pwd)"
seconds="$2"
shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(octomap voxel_file roadmap_file point_cloud pcd_header variant_spec results_json navigation_json
           matrix)
fi

# Generated seeds (fuzz/make_seeds.cpp), rewritten every run so they follow the formats.
seeds="$build/fuzz-seeds"
rm -rf "$seeds"
# geb079.bt (BSD, liboctomap-dev's example scan) gives a piece of a real tree: the whole scan
# takes seconds per input under ASan.
geb=/usr/share/doc/liboctomap-dev/examples/data/geb079.bt
if [[ -r "$geb" ]]; then
  "$build/fuzz/dfsr_fuzz_seeds" "$seeds" "$geb"
else
  "$build/fuzz/dfsr_fuzz_seeds" "$seeds"
fi

# The real files each target starts from, beside the generated and committed seeds.
real_seeds() {
  case "$1" in
    octomap)
      echo "$root/tests/fixtures/garbage.bt" ;;  # a file that is not a tree
    matrix)
      ls "$root"/bench/configs/*.json "$root"/tests/fixtures/*matrix*.json ;;
  esac
  return 0
}

failed=0
summary="$build/fuzz-summary.txt"
: >"$summary"
for t in "${targets[@]}"; do
  exe="$build/fuzz/${t}_fuzzer"
  [[ -x "$exe" ]] || { echo "fuzz: $exe is not built" >&2; exit 2; }
  corpus="$build/fuzz-corpus/$t"       # grows across local runs; never committed
  artifacts="$build/fuzz-artifacts/$t"
  log="$build/fuzz-logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  # libFuzzer reads seed folders, not single files: the real files go into one.
  real="$build/fuzz-real/$t"
  rm -rf "$real" && mkdir -p "$real"
  while IFS= read -r f; do cp "$f" "$real/"; done < <(real_seeds "$t")
  dirs=("$corpus" "$real")
  [[ -d "$seeds/$t" ]] && dirs+=("$seeds/$t")
  [[ -d "$here/corpus/$t" ]] && dirs+=("$here/corpus/$t")
  # Inputs that once failed (fuzz/README.md): every run replays them first.
  [[ -d "$here/regressions/$t" ]] && dirs+=("$here/regressions/$t")
  args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -print_final_stats=1
        -artifact_prefix="$artifacts/")
  [[ -r "$here/dicts/$t.dict" ]] && args+=(-dict="$here/dicts/$t.dict")
  [[ "${FUZZ_SEED:-0}" != 0 ]] && args+=(-seed="$FUZZ_SEED")
  # Scratch files (fuzz_input.hpp) in the build tree, not in a shared /tmp.
  mkdir -p "$build/fuzz-tmp"
  status=0
  TMPDIR="$build/fuzz-tmp" ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
    "$exe" "${args[@]}" "${dirs[@]}" >"$log" 2>&1 || status=$?
  units=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n1)
  files=$(find "$corpus" -type f | wc -l)
  line=$(printf '%-14s %10s inputs  %7s exec/s  %5s corpus files' "$t" "${units:-?}" "${rate:-?}" "$files")
  if ((status != 0)); then
    line="$line  FAILED (exit $status)"
    failed=1
    echo "== $t: libFuzzer exit $status; the end of $log:"
    tail -n 60 "$log"
    ls "$artifacts"
  fi
  echo "fuzz: $line"
  echo "$line" >>"$summary"
done
echo "fuzz: summary in $summary"
exit "$failed"
