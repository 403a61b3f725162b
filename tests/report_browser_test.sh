#!/usr/bin/env bash
# dca report end to end, then the page in headless Chromium: a store from
# tests/data/tiny_calibration.json (one figure), the report built by the
# dca binary, and reports/browser_check.sh (exit 77 = skipped without Chromium).
#   tests/report_browser_test.sh DCA WORKDIR
set -euo pipefail
dca=$1 work=$2
src=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work"
mkdir -p "$work"
"$dca" study "$src/tests/data/tiny_calibration.json" --db "$work/store.db" -q --json > /dev/null
"$dca" report --db "$work/store.db" --out "$work/report"
exec "$src/reports/browser_check.sh" "$work/report"
