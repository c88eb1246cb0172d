#!/usr/bin/env bash
# The config and record parsers under libFuzzer (fuzz/fuzz_targets/parsers.rs) for S seconds
# (default 600). Needs cargo-fuzz (`cargo install cargo-fuzz --version 0.13.2 --locked`); on
# stable Rust it runs without a sanitizer. Seeds: `motordyn init`, and a short record as CSV.
# Usage: scripts/cargo-fuzz.sh [S]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
cargo build --release --quiet
corpus=fuzz/corpus/parsers
mkdir -p "$corpus"
seeds=$(mktemp -d)
trap 'rm -rf "$seeds"' EXIT
{ printf '\x00'; target/release/motordyn init; } > "$corpus/seed-config"
target/release/motordyn run --set solver.samples=2049 --out "$seeds/run" 2> /dev/null
{ printf '\x01'; head -c 60000 "$seeds/run/response.csv"; } > "$corpus/seed-record-csv"
cd fuzz
cargo +stable fuzz run --sanitizer none -O parsers -- \
    -max_total_time="$seconds" -max_len=65536 -print_final_stats=1
