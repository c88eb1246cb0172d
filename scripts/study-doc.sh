#!/usr/bin/env bash
# Regenerate docs/study.md and docs/figures/ from a fresh `motordyn study` at the defaults:
# the page is the study's findings.md, and its figures are the PNGs it names. No number on the
# page is typed by hand.
#   scripts/study-doc.sh [OUT_DIR]      (default: target/study-doc)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/study-doc}
rm -rf "$out"
cargo run --release --quiet -- study --out "$out"
rm -rf docs/figures
mkdir -p docs/figures
grep -o 'figures/[A-Za-z0-9_.+-]*\.png' "$out/findings.md" | sort -u | while read -r f; do
  cp "$out/$f" "docs/$f"
done
cp "$out/findings.md" docs/study.md
echo "docs/study.md and $(find docs/figures -name '*.png' | wc -l) figures written from $out"
