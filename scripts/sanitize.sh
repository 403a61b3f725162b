#!/usr/bin/env bash
# ASan + UBSan (clang) builds and their tests, then each fuzz target for
# FUZZ_SECONDS (default 20) from its seed corpus and tests/fuzz/regressions.
#   (no flag)    dca, dca_tests and the fuzz targets in ./build-asan; ctest less
#                the long physics validations in tests/sanitizer_skip.txt
#   --all        the same with every test
#   --ci         what CI runs (scripts/test.sh): the sanitizer tests (label
#                sanitizer_ci: parsers, bad input, store, fits, neighbour
#                search; the engine briefly: every scene, force, probe and
#                pair-loop precision, and the study runner) and the fuzz
#                targets, in ./build-asan-ci
#   --fuzz-only  build and run the fuzz targets only
# Fails on a failing test, any sanitizer report (also from a dca process a test
# starts) and any fuzz finding. tests/fuzz/README.md describes it.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=default
for a in "$@"; do
  case "$a" in
    --all) mode=all ;;
    --ci) mode=ci ;;
    --fuzz-only) mode=fuzz_only ;;
    -h | --help)
      sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "sanitize: unknown argument '$a' (allowed --all, --ci, --fuzz-only)" >&2
      exit 2
      ;;
  esac
done
[ "$mode" = ci ] && export SANITIZE_BUILD_DIR=${SANITIZE_BUILD_DIR:-build-asan-ci}
# One OpenMP thread per test (ctest runs one per core; see scripts/test.sh).
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
# shellcheck source=scripts/sanitizer_env.sh
source scripts/sanitizer_env.sh
fuzz_seconds=${FUZZ_SECONDS:-20}

# Reports go to files, so that one from a process whose stderr a test captures
# is not lost; any file there fails the run.
reports=$PWD/$DCA_ASAN_BUILD/sanitizer-reports
rm -rf "$reports"
mkdir -p "$reports"
check_reports() {
  if compgen -G "$reports/*" >/dev/null; then
    for f in "$reports"/*; do
      echo "---- $f" >&2
      cat "$f" >&2
    done
    echo "sanitize: FAILED: sanitizer reports in $reports ($1)" >&2
    exit 1
  fi
}

start=$SECONDS
fuzz_bins=()
for t in "${DCA_FUZZ_TARGETS[@]}"; do fuzz_bins+=("fuzz_$t"); done
case "$mode" in
  ci) targets=(dca_sanitizer_tests dca_sanitizer_engine_tests "${fuzz_bins[@]}") ;;
  fuzz_only) targets=("${fuzz_bins[@]}") ;;
  *) targets=(dca dca_tests "${fuzz_bins[@]}") ;;
esac
ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$reports/asan" UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$reports/ubsan" \
  dca_asan_build "${targets[@]}"
check_reports "build"
echo "sanitize: build $((SECONDS - start)) s"

if [ "$mode" != fuzz_only ]; then
  start=$SECONDS
  select=()
  if [ "$mode" = ci ]; then
    select=(-L sanitizer_ci)
  else
    # The MPI tests run apart, below. tests/sanitizer_skip.txt: one ctest
    # regex per line, then " # reason" (--all runs them too).
    regex='^MPI: '
    if [ "$mode" = default ]; then
      regex="$regex|$(sed -e 's/[[:space:]]#.*$//' -e '/^#/d' -e '/^[[:space:]]*$/d' tests/sanitizer_skip.txt | paste -sd '|')"
    fi
    select=(-E "$regex")
  fi
  status=0
  ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$reports/asan" UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$reports/ubsan" \
    ctest --test-dir "$DCA_ASAN_BUILD" --output-on-failure -j "$(nproc)" --timeout 1200 "${select[@]}" || status=$?
  check_reports "ctest"
  if [ "$mode" != ci ] && [ "$status" -eq 0 ]; then
    # Under mpirun, without LeakSanitizer: Open MPI never frees some of what its
    # plugins allocate, and unloads them, so the reports have no frame to
    # suppress. ASan and UBSan stay on for dca's code in every rank.
    ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0:log_path=$reports/asan" \
      UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$reports/ubsan" \
      ctest --test-dir "$DCA_ASAN_BUILD" --output-on-failure -j 1 --timeout 1200 -R '^MPI: ' \
      --no-tests=ignore || status=$?
    check_reports "ctest (MPI, no leak check)"
  fi
  if [ "$status" -ne 0 ]; then
    echo "sanitize: FAILED: ctest under ASan + UBSan" >&2
    exit "$status"
  fi
  echo "sanitize: ctest $((SECONDS - start)) s"
fi

# Each target from a copy of its seeds (the repo's corpus stays as it is) plus
# the saved regressions, all three at once (FUZZ_SECONDS of wall time each,
# sharing the cores); findings are kept in build-asan/fuzz-findings.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
findings=$PWD/$DCA_ASAN_BUILD/fuzz-findings
fuzz_one() {
  local t=$1
  mkdir -p "$work/$t" "$work/$t-tmp" "tests/fuzz/regressions/$t"
  cp -R "tests/fuzz/corpus/$t/." "$work/$t/"
  TMPDIR="$work/$t-tmp" "$DCA_ASAN_BUILD/tests/fuzz/fuzz_$t" -max_total_time="$fuzz_seconds" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -dict="tests/fuzz/$t.dict" \
    -artifact_prefix="$work/$t-" "$work/$t" "tests/fuzz/regressions/$t" >"$work/$t.log" 2>&1
}
start=$SECONDS
pids=()
for t in "${DCA_FUZZ_TARGETS[@]}"; do
  fuzz_one "$t" &
  pids+=("$!")
done
failed=0
for k in "${!DCA_FUZZ_TARGETS[@]}"; do
  t=${DCA_FUZZ_TARGETS[$k]}
  if ! wait "${pids[$k]}"; then
    tail -n 60 "$work/$t.log" >&2
    mkdir -p "$findings"
    cp "$work/$t".log "$findings/" 2>/dev/null || true
    for f in "$work/$t"-crash-* "$work/$t"-leak-* "$work/$t"-timeout-* "$work/$t"-oom-*; do
      [ -e "$f" ] && cp "$f" "$findings/"
    done
    echo "sanitize: FAILED: fuzz_$t found a problem; input and log in $findings" >&2
    failed=1
    continue
  fi
  stats=$(grep -E "^stat::(number_of_executed_units|new_units_added)" "$work/$t.log" | sed -e 's/^stat:://' -e 's/:[[:space:]]*/=/' | paste -sd ' ')
  cov=$(grep -E "^#[0-9]+[[:space:]]+DONE" "$work/$t.log" | tail -1 | grep -oE "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" || true)
  echo "sanitize: fuzz_$t: $stats $cov"
done
[ "$failed" -eq 0 ] || exit 1
echo "sanitize: fuzzing $((SECONDS - start)) s, no findings"
