#!/usr/bin/env bash
# Runs one fuzz target by hand: scripts/fuzz.sh TARGET SECONDS [libFuzzer flags]
# (TARGET: scene, study or lab_csv). Builds it in ./build-asan if needed; its
# corpus grows in build-asan/fuzz-corpus/TARGET (seeded from tests/fuzz/corpus
# and tests/fuzz/regressions), crash, leak and timeout inputs go to
# build-asan/fuzz-corpus/TARGET-crashes/. Exits non-zero on a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
target=$1 seconds=$2
shift 2
case "$target" in
  scene | study | lab_csv) ;;
  *)
    echo "fuzz: unknown target '$target' (allowed scene, study, lab_csv)" >&2
    exit 2
    ;;
esac
# shellcheck source=scripts/sanitizer_env.sh
source scripts/sanitizer_env.sh
dca_asan_build "fuzz_$target"
corpus=$DCA_ASAN_BUILD/fuzz-corpus/$target
crashes=$DCA_ASAN_BUILD/fuzz-corpus/$target-crashes
mkdir -p "$corpus" "$crashes" "$DCA_ASAN_BUILD/fuzz-corpus/tmp" "tests/fuzz/regressions/$target"
[ -n "$(ls -A "$corpus")" ] || cp -R "tests/fuzz/corpus/$target/." "$corpus/"
TMPDIR=$PWD/$DCA_ASAN_BUILD/fuzz-corpus/tmp exec "$DCA_ASAN_BUILD/tests/fuzz/fuzz_$target" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -dict="tests/fuzz/$target.dict" -artifact_prefix="$crashes/" "$@" "$corpus" \
  "tests/fuzz/regressions/$target"
