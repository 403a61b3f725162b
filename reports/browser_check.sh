#!/bin/sh
# Headless-Chromium check of a report folder written by reports/report.py:
#   reports/browser_check.sh DIR
# Takes a screenshot (DIR/screenshot.png), then dumps the DOM after the page's
# load script ran and checks that every <img> loaded (data-images-loaded="N/N",
# N >= 1). Exit 0: all images loaded; 1: not; 2: usage; 77: no chromium
# (CTest's SKIP_RETURN_CODE).
set -u

if [ $# -ne 1 ] || [ ! -f "$1/index.html" ]; then
  echo "usage: $0 DIR (a folder with index.html from reports/report.py)" >&2
  exit 2
fi
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$CHROMIUM" ]; then
  echo "chromium not installed: browser check skipped"
  exit 77
fi

DIR=$(cd "$1" && pwd)
PROFILE=$(mktemp -d)
DOM=$(mktemp)
trap 'rm -rf "$PROFILE" "$DOM"' EXIT

# Offline, no first-run or background traffic: the page must render from local files only.
run_chromium() {
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$PROFILE" --window-size=1280,4000 "$@"
}

if ! run_chromium --screenshot="$DIR/screenshot.png" "file://$DIR/index.html" >/dev/null 2>&1 ||
   [ ! -s "$DIR/screenshot.png" ]; then
  echo "browser check: chromium could not take a screenshot of $DIR/index.html" >&2
  exit 1
fi
# The virtual-time budget lets the load event fire (and the image count run) before the dump.
if ! run_chromium --virtual-time-budget=5000 --dump-dom "file://$DIR/index.html" >"$DOM" 2>/dev/null; then
  echo "browser check: chromium --dump-dom failed on $DIR/index.html" >&2
  exit 1
fi

N=$(grep -o '<img ' "$DIR/index.html" | wc -l)
GOT=$(sed -n 's/.*data-images-loaded="\([0-9]*\/[0-9]*\)".*/\1/p' "$DOM" | head -n 1)
if [ "$N" -lt 1 ]; then
  echo "browser check: $DIR/index.html has no <img> (no figure drawn)" >&2
  exit 1
fi
if [ "$GOT" != "$N/$N" ]; then
  echo "browser check: images loaded '${GOT:-none: the load script did not run}', expected $N/$N" >&2
  exit 1
fi
echo "browser check: $N/$N images loaded; screenshot $DIR/screenshot.png"
exit 0
