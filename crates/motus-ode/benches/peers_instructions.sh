#!/usr/bin/env bash
# Instruction counts of the peers bench (benches/peers.rs), which the machine's load does not
# move: for every problem, the right-hand side per call and, for motus-ode DOP853 and
# ode_solvers' DOP853, the instructions per solve with output on the grid and at the steps,
# then the fixed costs as peers.rs derives them from times: per step attempt
# (steps - evaluations * rhs) / attempts, per grid row (grid - evaluations * rhs - attempts *
# per step) / rows. Each figure is the difference of two runs (K2 and K1 repetitions), so the
# process's start-up is not in it.
#
# usage: crates/motus-ode/benches/peers_instructions.sh [PEERS_BINARY]
# (default: the newest target/release/deps/peers-*; build it with
#  `cargo bench -p motus-ode --bench peers --no-run`). Needs valgrind.
set -euo pipefail
bin=${1:-$(ls -t target/release/deps/peers-* | grep -v '\.d$' | head -1)}
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)" >&2; exit 1; }

# instructions of PEERS_REPEAT=$1
collected() {
    PEERS_REPEAT=$1 valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
# instructions per repetition of PROBLEM/SOLVER/OUTPUT between K1 and K2 repetitions
per() {
    local a b
    a=$(collected "$1/$2/$3/$4")
    b=$(collected "$1/$2/$3/$5")
    echo "scale=2; ($b - $a) / ($5 - $4)" | bc
}
# attempts, evaluations, rows of one solve
counts() {
    PEERS_REPEAT="$1/$2/$3/1" "$bin" |
        sed -n 's/.*each \([0-9]*\) + \([0-9]*\) attempts, \([0-9]*\) evaluations, \([0-9]*\) rows/\1 \2 \3 \4/p'
}

echo "binary: $bin"
echo "| problem | solver | rhs Ir/call | grid Ir/solve | steps Ir/solve | attempts | evaluations grid / steps | per step Ir | per row Ir |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for spec in "harmonic 2 12" "spherical 2 12" "Foucault 2 12" "chain 1 3"; do
    set -- $spec
    problem=$1 k1=$2 k2=$3
    rhs=$(per "$problem" rhs grid 100000 1100000)
    for solver in motus-dop853 ode_solvers; do
        grid=$(per "$problem" $solver grid "$k1" "$k2")
        steps=$(per "$problem" $solver steps "$k1" "$k2")
        read -r acc rej ev_grid rows < <(counts "$problem" $solver grid)
        read -r _ _ ev_steps _ < <(counts "$problem" $solver steps)
        attempts=$((acc + rej))
        per_step=$(echo "scale=1; ($steps - $ev_steps * $rhs) / $attempts" | bc)
        per_row=$(echo "scale=1; ($grid - $ev_grid * $rhs - $attempts * $per_step) / $rows" | bc)
        echo "| $problem | $solver | $rhs | $grid | $steps | $attempts | $ev_grid / $ev_steps | $per_step | $per_row |"
    done
done
