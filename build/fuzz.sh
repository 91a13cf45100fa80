#!/usr/bin/env bash
# Fuzzes wetmodes' readers with cargo-fuzz (libFuzzer) on the nightly toolchain, each target for
# SECONDS (default 60, shared among the targets) or, with --runs N, for N inputs each.
#
#   build/fuzz.sh                          # the short run of .ci/run: ~60 s in all
#   build/fuzz.sh --asan 3600              # a release check: an hour, under AddressSanitizer
#   build/fuzz.sh --runs 1000000           # a fixed number of inputs per target
#
# Without --asan the targets are built with libFuzzer's coverage but no sanitizer (`-s none`):
# safe Rust needs no sanitizer to turn a bug into a panic, and the sanitizer build of the
# dependencies costs many minutes (build/fuzz/README.md has the figures). Both builds keep debug
# assertions on (`-a`: integer overflow is a finding) and have target folders of their own, so
# switching does not rebuild the other.
#
# The targets are the [[bin]]s of build/fuzz/Cargo.toml; seeds in build/fuzz/seeds/TARGET/,
# the growing corpus and any crash in build/fuzz/target/ (not committed). A crash fails the run
# and names the file that reproduces it:
# `cargo +nightly fuzz run --fuzz-dir build/fuzz -s none -a TARGET FILE`.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitizer=none
if [[ ${1:-} == --asan ]]; then
    sanitizer=address
    shift
fi
budget=60
runs=
if [[ ${1:-} == --runs ]]; then
    runs=$2
elif [[ -n ${1:-} ]]; then
    budget=$1
fi

if ! command -v cargo-fuzz > /dev/null; then
    echo "== installing cargo-fuzz"
    cargo install cargo-fuzz --locked
fi

build=(--fuzz-dir build/fuzz -s "$sanitizer" -a --target-dir "build/fuzz/target/build-$sanitizer")
echo "== build the fuzz targets (sanitizer: $sanitizer)"
start=$(date +%s)
cargo +nightly fuzz build "${build[@]}"
echo "fuzz: built in $(($(date +%s) - start)) s"

targets=$(cargo +nightly fuzz list --fuzz-dir build/fuzz)
count=$(echo "$targets" | wc -w)
for target in $targets; do
    corpus=build/fuzz/target/corpus/$target
    mkdir -p "$corpus" "build/fuzz/seeds/$target"
    if [[ -n $runs ]]; then
        limit=(-runs="$runs")
    else
        limit=(-max_total_time=$((budget / count)))
    fi
    echo "== fuzz $target (${limit[*]})"
    log=build/fuzz/target/$target.log
    # -rss_limit_mb stays at libFuzzer's default (2 GB): a reader that allocates more for a
    # small input is a finding too; so is an input that takes over 10 s (-timeout).
    # libFuzzer's progress goes to the log; its summary is shown.
    status=0
    cargo +nightly fuzz run "${build[@]}" "$target" "$corpus" "build/fuzz/seeds/$target" \
        -- "${limit[@]}" -max_len=65536 -timeout=10 -print_final_stats=1 \
        -artifact_prefix="build/fuzz/target/artifacts-$target-" > "$log" 2>&1 || status=$?
    grep -E "^(#[0-9]+ +DONE|Done [0-9]+ runs|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb|==[0-9]+==|SUMMARY|artifact_prefix|Test unit)|panicked" "$log" || true
    if [[ $status -ne 0 ]]; then
        tail -40 "$log"
        echo "fuzz $target FAILED (full output in $log)"
        exit 1
    fi
done
echo "fuzz: all targets passed"
