#!/usr/bin/env bash
# Builds the FMU's shared library for distribution: linked against an old glibc baseline with
# cargo-zigbuild (zig as the linker, from the ziglang package in the project's .venv), so that
# the FMU loads on older Linux (RHEL 8/9, Ubuntu 20.04, Debian 11), and stripped. Without zig
# (no registry, unsupported host) it falls back to a plain `cargo build --release --lib`, which
# needs the glibc of this machine, and says so.
#
# Result: target/release/fmu/libwetmodes.so, and target/release/fmu/BUILD saying how it was built
# (`wetmodes fmu` takes the library from there by default; tests/fmu_library.rs checks it).
#
# Then the same library for Windows, target/release/fmu/wetmodes.dll (binaries/win64 of the FMU),
# cross-built with the x86_64-pc-windows-gnu Rust target and mingw-w64's linker (Debian
# gcc-mingw-w64-x86-64; .ci/run installs both) and stripped. Without them the script says so and
# leaves the DLL out; `wetmodes fmu` then writes an FMU with Linux binaries only.
#
# GLIBC_FLOOR (default 2.17, manylinux2014) chooses the baseline.
set -euo pipefail
cd "$(dirname "$0")/.."

floor=${GLIBC_FLOOR:-2.17}
out=target/release/fmu
mkdir -p "$out"

zigbuild() {
    if [[ ! -x .venv/bin/python ]]; then
        python3 -m venv .venv
    fi
    .venv/bin/pip install --quiet -r build/requirements-fmu-library.txt || return 1
    PATH="$PWD/.venv/bin:$PATH" cargo zigbuild --release --lib \
        --target "x86_64-unknown-linux-gnu.$floor" --target-dir target/glibc || return 1
    cp target/glibc/x86_64-unknown-linux-gnu/release/libwetmodes.so "$out/libwetmodes.so"
    echo "cargo-zigbuild x86_64-unknown-linux-gnu.$floor" > "$out/BUILD"
}

if ! zigbuild; then
    echo "fmu-library: cargo-zigbuild failed; falling back to a plain cargo build (the library" \
         "then needs this machine's glibc)" >&2
    cargo build --release --lib
    cp target/release/libwetmodes.so "$out/libwetmodes.so"
    echo "cargo build (host glibc)" > "$out/BUILD"
fi
# The symbol table is not needed to load the library; the exported functions stay.
strip --strip-unneeded "$out/libwetmodes.so"
highest=$(objdump -T "$out/libwetmodes.so" | grep -o 'GLIBC_[0-9.]*' | sort -Vu | tail -1)
echo "fmu-library: $out/libwetmodes.so ($(cat "$out/BUILD"), $(stat -c %s "$out/libwetmodes.so") bytes, needs $highest)"

# The win64 DLL. A DLL left from an earlier build goes first: it must not outlive its sources.
rm -f "$out/wetmodes.dll"
windows() {
    rustup target list --installed 2> /dev/null | grep -qx x86_64-pc-windows-gnu || {
        echo "fmu-library: no Rust target x86_64-pc-windows-gnu (rustup target add" \
             "x86_64-pc-windows-gnu)" >&2
        return 1
    }
    command -v x86_64-w64-mingw32-gcc > /dev/null || {
        echo "fmu-library: no x86_64-w64-mingw32-gcc (Debian: gcc-mingw-w64-x86-64)" >&2
        return 1
    }
    cargo build --release --lib --target x86_64-pc-windows-gnu || return 1
    cp target/x86_64-pc-windows-gnu/release/wetmodes.dll "$out/wetmodes.dll"
    x86_64-w64-mingw32-strip --strip-unneeded "$out/wetmodes.dll"
}
if windows; then
    echo "fmu-library: $out/wetmodes.dll (x86_64-pc-windows-gnu, $(stat -c %s "$out/wetmodes.dll") bytes)"
else
    echo "fmu-library: no win64 DLL; FMUs get Linux binaries only" >&2
fi
