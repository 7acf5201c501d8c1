#!/bin/sh
# Instructions per right-hand-side call (issue 16 item 2), by callgrind, for the interpreter,
# the JIT and the hand-written closure of `cargo bench --bench simulate -- rhs::`: where the
# machine's load makes wall time useless, instruction counts do not depend on it (they do not
# weigh a division or a cache miss above an addition: read them beside the ns figures).
#
# The bench binary's `--rhs-calls ENGINE MODEL N` makes N calls at the per-call benchmark's
# state inside one function, `rhs_call_loop`, and callgrind counts only inside it
# (`--toggle-collect`): the set-up (derive, compile, the agreement checks) is not counted, and
# the count divided by N is the cost of one call through `&dyn Fn` (the same for the three).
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
calls=10000

# instructions per call: engine, model
run() {
    n=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='simulate::rhs_call_loop' \
        "$bin" --rhs-calls "$1" "$2" "$calls" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    [ -n "$n" ] && [ "$n" -gt 0 ] || { echo "rhs_instructions.sh: no count for $1 $2" >&2; exit 1; }
    echo $(((n + calls / 2) / calls))
}

echo "| model | interpreter | JIT | hand-written | JIT / hand | interpreter / hand |"
echo "|---|---:|---:|---:|---:|---:|"
for m in "$@"; do
    line="| $m"
    for e in interpreter jit hand; do
        per=$(run "$e" "$m")
        line="$line | $per"
        eval "ir_$e=$per"
    done
    # shellcheck disable=SC2154 # set by eval above
    ratios=$(awk -v i="$ir_interpreter" -v j="$ir_jit" -v h="$ir_hand" 'BEGIN { printf "%.2f | %.2f", j / h, i / h }')
    echo "$line | $ratios |"
done
