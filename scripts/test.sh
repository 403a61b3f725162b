#!/usr/bin/env bash
# The test suite, as CI runs it (.ci/run): set-up, Release build, ctest less the
# long physics validations (label "long"), then the CI-sized ASan + UBSan build,
# its tests and 20 s of fuzzing per parser (scripts/sanitize.sh --ci).
#   --long          also the long physics validations (about 5 more minutes here)
#   SKIP_SANITIZE=1 leaves the sanitizer part out
# Other arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
select=(-LE long)
args=()
for a in "$@"; do
  if [ "$a" = --long ]; then select=(); else args+=("$a"); fi
done
./scripts/setup.sh
./scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)" "${select[@]}" "${args[@]}")
if [ "${SKIP_SANITIZE:-0}" = 1 ]; then
  echo "test: SKIP the sanitizer build and fuzzing (SKIP_SANITIZE=1)"
elif ! command -v clang++ >/dev/null 2>&1; then
  echo "test: FAILED: clang++ not found for the sanitizer build (scripts/setup.sh installs it)" >&2
  exit 1
else
  ./scripts/sanitize.sh --ci
fi
