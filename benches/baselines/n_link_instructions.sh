#!/bin/sh
# Instructions per right-hand-side call of the n-link pendulum (issue 13, issue 16 item 2), by
# callgrind, for the interpreter and the JIT, as benches/baselines/rhs_instructions.sh counts
# the examples: `--rhs-calls ENGINE N CALLS` of the bench binary makes CALLS calls (the tape,
# then the LU solve) at the initial state inside `rhs_call_loop`, the only function counted.
#
# usage: benches/baselines/n_link_instructions.sh target/release/deps/n_link-HASH [N ...]
#   (build it with `cargo bench --bench n_link --no-run`; n = 1 2 4 8 16 by default)
set -eu
bin=${1:?usage: n_link_instructions.sh target/release/deps/n_link-HASH [N ...]}
shift
[ $# -gt 0 ] || set -- 1 2 4 8 16
command -v valgrind >/dev/null || { echo "n_link_instructions.sh: valgrind is needed" >&2; exit 1; }
calls=2000

# instructions per call: engine, n
run() {
    c=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='n_link::rhs_call_loop' \
        "$bin" --rhs-calls "$1" "$2" "$calls" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    [ -n "$c" ] && [ "$c" -gt 0 ] || { echo "n_link_instructions.sh: no count for $1 $2" >&2; exit 1; }
    echo $(((c + calls / 2) / calls))
}

echo "| n | interpreter | JIT | JIT / interpreter |"
echo "|---:|---:|---:|---:|"
for n in "$@"; do
    i=$(run interpreter "$n")
    j=$(run jit "$n")
    echo "| $n | $i | $j | $(awk -v i="$i" -v j="$j" 'BEGIN { printf "%.2f", j / i }') |"
done
