#!/bin/sh
# Instructions per right-hand-side call (issue 16 item 2), by callgrind, for the interpreter,
# the JIT and the hand-written closure of `cargo bench --bench simulate -- rhs::`: where the
# machine's load makes wall time useless, instruction counts do not depend on it (they do not
# weigh a division or a cache miss above an addition: read them beside the ns figures).
#
# Each count is the difference of two runs of the bench binary, of 1000 and 21000 calls in one
# sample, over 20000: the set-up (derive, compile, the agreement checks) cancels.
#
# usage: benches/baselines/rhs_instructions.sh target/release/deps/simulate-HASH [MODEL ...]
#   (build it with `cargo bench --bench simulate --no-run`; the models of benches/simulate.rs
#   by default)
set -eu
bin=${1:?usage: rhs_instructions.sh target/release/deps/simulate-HASH [MODEL ...]}
shift
[ $# -gt 0 ] || set -- pendulum-cylindrical damped-oscillator projectile-stokes charged-particle \
    spherical-pendulum foucault two-charges slider-spring chain-16
command -v valgrind >/dev/null || { echo "rhs_instructions.sh: valgrind is needed" >&2; exit 1; }

# instructions of one run: engine, model, calls
run() {
    n=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" --bench --exact \
        "rhs::$1::$2" --sample-count 1 --sample-size "$3" 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    [ -n "$n" ] || { echo "rhs_instructions.sh: no count for $1 $2" >&2; exit 1; }
    echo "$n"
}

echo "| model | interpreter | JIT | hand-written | JIT / hand | interpreter / hand |"
echo "|---|---:|---:|---:|---:|---:|"
for m in "$@"; do
    line="| $m"
    for e in interpreter jit hand; do
        a=$(run "$e" "$m" 1000)
        b=$(run "$e" "$m" 21000)
        per=$(( (b - a + 10000) / 20000 ))
        line="$line | $per"
        eval "ir_$e=$per"
    done
    # shellcheck disable=SC2154 # set by eval above
    ratios=$(awk -v i="$ir_interpreter" -v j="$ir_jit" -v h="$ir_hand" 'BEGIN { printf "%.2f | %.2f", j / h, i / h }')
    echo "$line | $ratios |"
done
