#!/usr/bin/env bash
# Short fuzz run: every target of fuzz/ for about a minute each (FUZZ_SECONDS), one AFL job at a
# time, seeded from fuzz/corpus/<target>/. Needs cargo-afl (`cargo install cargo-afl`, then
# `cargo afl config --build`); it is not part of .ci/run for that reason (fuzz/README.md).
# Exits non-zero when a target finds a crash or a hang; findings are under fuzz/out/<target>/.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs="${FUZZ_SECONDS:-60}"
targets="${FUZZ_TARGETS:-scenario envelope perception slam beacon boxes descriptors features mask quant points place local_features}"
target_dir="${CARGO_TARGET_DIR:-target}"
cargo afl build --release
export AFL_SKIP_CPUFREQ=1 AFL_NO_UI=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_AFFINITY=1
found=0
mkdir -p out
for t in $targets; do
    case "$t" in
        scenario) bin=(scenario) ;;
        envelope|perception|slam|beacon) bin=(protocol "$t") ;;
        *) bin=(codec "$t") ;;
    esac
    out="out/$t"
    rm -rf "$out"
    # -m 1024: an allocation over 1 GB (1024 MB of address space) fails the target: a crash.
    timeout --foreground $((secs + 30)) cargo afl fuzz -V "$secs" -m 1024 -t 1000 \
        -i "corpus/$t" -o "$out" -- "$target_dir/release/${bin[0]}" "${bin[@]:1}" >"$out.log" 2>&1 || true
    stats="$out/default/fuzzer_stats"
    if [[ ! -f "$stats" ]]; then
        echo "$t: no fuzzer_stats (see fuzz/$out.log)"; found=1; continue
    fi
    get() { awk -F' *: *' -v k="$1" '$1 == k { print $2 }' "$stats"; }
    echo "$t: execs $(get execs_done), crashes $(get saved_crashes), hangs $(get saved_hangs), corpus $(get corpus_count), edges $(get edges_found)/$(get total_edges)"
    if [[ "$(get saved_crashes)" != "0" || "$(get saved_hangs)" != "0" ]]; then found=1; fi
done
exit "$found"
