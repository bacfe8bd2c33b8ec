#!/usr/bin/env bash
# Screenshots RUN/report.html in headless Chromium into RUN/images/report_screenshot.png,
# to check that the self-contained report renders in a real browser (images decode, tables
# and text are legible). Needs the Debian package `chromium`.
#   scripts/check_report_browser.sh RUN [WIDTHxHEIGHT]
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 RUN [WIDTHxHEIGHT]" >&2
  exit 2
fi
run_dir=$(cd "$1" && pwd)
size=${2:-1280x2400}
report="$run_dir/report.html"
out="$run_dir/images/report_screenshot.png"
if [[ ! -f "$report" ]]; then
  echo "error: $report not found (run 'panto report $1' first)" >&2
  exit 1
fi
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  echo "error: chromium not installed (apt-get install -y chromium)" >&2
  exit 1
fi
mkdir -p "$run_dir/images"
rm -f "$out"
# A private profile keeps the check independent of any user profile; --virtual-time-budget
# lets the page finish decoding its data-URI images before the shot.
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
  --user-data-dir="$profile" --virtual-time-budget=5000 \
  --screenshot="$out" --window-size="${size/x/,}" "file://$report" >/dev/null 2>&1 || true
if [[ ! -s "$out" ]]; then
  echo "error: chromium wrote no screenshot for $report" >&2
  exit 1
fi
echo "$out"
