#!/usr/bin/env bash
# report_browser.sh CABLELASH SCRATCH PYTHON [MIN_IMAGES]: makes a report of the bundled laprotek
# parameters and log (and an identify --method rls trace of the polymer log) and opens it
# in headless Chromium (tests/report/browser_check.py). Exit 77: no browser here.
set -euo pipefail
bin=$1 scratch=$2 python=${3:-python3} min_images=${4:-4}
src=${CABLELASH_SOURCE_DIR:?}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch"
"$bin" identify "$src/data/logs/polymer.csv" --input-col motor --output-col output --method rls \
  --trace trace.csv -o rls.json 2>/dev/null
"$bin" report --params "$src/data/params/laprotek.json" --log "$src/data/logs/laprotek.csv" \
  --trace trace.csv -o report -q
"$python" "$src/tests/report/browser_check.py" report/index.html screenshot.png --min-images "$min_images" --min-tables 4
echo "screenshot: $scratch/screenshot.png"
