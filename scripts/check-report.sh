#!/usr/bin/env bash
# Render a study's index.html in headless Chromium (Debian's `chromium` package), save a
# screenshot, and confirm that the page's figures are in the rendered DOM.
#   scripts/check-report.sh [STUDY_DIR]     (default: runs `motordyn study --out study`)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-study}
if [ ! -f "$dir/index.html" ]; then
  cargo run --release -- study --out "$dir"
fi
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "chromium not found: apt-get install chromium" >&2
  exit 2
fi
page="file://$(realpath "$dir/index.html")"
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$(mktemp -d)")
"$browser" "${flags[@]}" --window-size=1400,2600 --screenshot="$dir/report-screenshot.png" "$page" 2>/dev/null
dom=$("$browser" "${flags[@]}" --dump-dom "$page" 2>/dev/null)
figures=$(grep -o '<figure' <<<"$dom" | wc -l)
svgs=$(grep -o '<svg' <<<"$dom" | wc -l)
polylines=$(grep -o '<polyline' <<<"$dom" | wc -l)
size=$(stat -c %s "$dir/report-screenshot.png")
echo "rendered: $figures figures, $svgs SVG elements, $polylines polylines; screenshot $dir/report-screenshot.png ($size bytes)"
if [ "$figures" -lt 24 ] || [ "$svgs" -lt "$figures" ] || [ "$polylines" -lt 50 ] || [ "$size" -lt 50000 ]; then
  echo "the report did not render its figures" >&2
  exit 1
fi
