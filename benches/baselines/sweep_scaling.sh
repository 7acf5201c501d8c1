#!/usr/bin/env bash
# Sweep scaling from `--jobs 1` to `--jobs 2` (issue 14): the pendulum sweep of docs/performance.md
# ("Sweeps") run with 1 and 2 threads alternately, PAIRS times, each pair's wall times and ratio
# printed, then the median ratio. Alternation spreads the machine's background load over both;
# the two outputs are compared byte for byte in every pair (determinism whatever the threads).
#
# usage: benches/baselines/sweep_scaling.sh [PHI_POINTS [PAIRS]]   (default 100 12: 10,000 runs)
#   after `cargo build --release --bin motus`; run it on a quiet machine and note `uptime`.
set -euo pipefail
cd "$(dirname "$0")/../.."
phi_points=${1:-100}
pairs=${2:-12}
bin=target/release/motus
[ -x "$bin" ] || { echo "sweep_scaling.sh: build $bin first (cargo build --release --bin motus)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
now() { date +%s.%N; }
ratios=()
for k in $(seq 1 "$pairs"); do
    declare -A wall
    for jobs in 1 2; do
        start=$(now)
        "$bin" sweep examples/pendulum-cylindrical.toml --grid "phi=0.1:3.0:$phi_points" \
            --grid l=0.5:2:100 --jobs "$jobs" --out "$out/jobs$jobs.csv" 2>/dev/null
        wall[$jobs]=$(echo "$(now) - $start" | bc)
    done
    cmp -s "$out/jobs1.csv" "$out/jobs2.csv" || { echo "sweep_scaling.sh: --jobs 1 and 2 differ" >&2; exit 1; }
    ratio=$(echo "scale=3; ${wall[1]} / ${wall[2]}" | bc)
    ratios+=("$ratio")
    printf "pair %2d: --jobs 1 %.3f s, --jobs 2 %.3f s, %s x\n" "$k" "${wall[1]}" "${wall[2]}" "$ratio"
done
printf "%s\n" "${ratios[@]}" | sort -n | awk '{r[NR] = $1} END {
    m = (NR % 2) ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2
    printf "median %.2f x over %d pairs (min %.2f, max %.2f); outputs identical in every pair\n", m, NR, r[1], r[NR] }'
