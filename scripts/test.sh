#!/usr/bin/env bash
# The test suite, as CI runs it (.ci/run): set-up, style (scripts/lint.sh:
# clang-format and flake8), Release build, every ctest
# test, then the CI-sized ASan + UBSan build, its tests and 20 s of fuzzing
# per parser (scripts/sanitize.sh --ci).
#   --quick         leaves out the long physics validations (ctest label "long")
#   SKIP_SANITIZE=1 leaves the sanitizer part out
# Other arguments go to ctest. Each test gets one OpenMP thread unless
# OMP_NUM_THREADS says otherwise: ctest runs one test per core, and tests that
# each took every core spun 4 threads on 2 cores, 2 to 4 times slower (the
# slip-channel Eq. 18 test: 47 s beside others, 12 s alone, 19 s like this).
# Tests of thread counts set theirs explicitly.
set -euo pipefail
cd "$(dirname "$0")/.."
select=()
args=()
for a in "$@"; do
  if [ "$a" = --quick ]; then select=(-LE long); else args+=("$a"); fi
done
# Each phase's wall time, printed at the end (and at a failure) so a slow or
# failed CI log says where the time went.
phases=""
phase_start=$SECONDS
phase_done() {
  phases+="$1 $((SECONDS - phase_start)) s, "
  phase_start=$SECONDS
}
trap 'echo "test: phases: ${phases}then stopped (rc $?) after $SECONDS s"' ERR
./scripts/setup.sh
phase_done setup
./scripts/lint.sh
phase_done lint
./scripts/build.sh
phase_done build
(cd build && OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} ctest --output-on-failure -j "$(nproc)" \
  "${select[@]}" "${args[@]}")
phase_done ctest
if [ "${SKIP_SANITIZE:-0}" = 1 ]; then
  echo "test: SKIP the sanitizer build and fuzzing (SKIP_SANITIZE=1)"
elif ! command -v clang++ >/dev/null 2>&1; then
  echo "test: FAILED: clang++ not found for the sanitizer build (scripts/setup.sh installs it)" >&2
  exit 1
else
  ./scripts/sanitize.sh --ci
  phase_done sanitizer
fi
echo "test: phases: ${phases}total $SECONDS s"
