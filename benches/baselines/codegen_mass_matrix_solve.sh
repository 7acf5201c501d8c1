#!/bin/sh
# The exported mass-matrix solve of `motus codegen --lang c --form mass-matrix` at -O2: ns per
# call of its LU (`solve_mass_matrix_lu`) beside the LDLᵀ in front of it (`solve_mass_matrix`,
# for a symmetric M), each on a copy of the same M and f, and of the whole `rhs`, at the n-link
# pendulum's state `phi_i = 0.5 - 0.1 i`, `phi_i' = 0.1 (i - 1)`, three rounds; then the two
# solutions' largest relative difference. MODEL is an n-link pendulum as tests/common/n_link.rs
# writes it (`NLink::new(n).model()`: parameters g, m1, l1, …, mn, ln, with mi = 1 + 0.1 i,
# li = 1 - 0.05 i).
#
# usage: benches/baselines/codegen_mass_matrix_solve.sh MOTUS MODEL.toml N
#   (MOTUS: target/release/motus; needs cc)
set -eu
motus=${1:?usage: codegen_mass_matrix_solve.sh MOTUS MODEL.toml N}
model=${2:?usage: codegen_mass_matrix_solve.sh MOTUS MODEL.toml N}
n=${3:?usage: codegen_mass_matrix_solve.sh MOTUS MODEL.toml N}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$motus" codegen "$model" --form mass-matrix --lang c > "$dir/model.c"
grep -q solve_mass_matrix_lu "$dir/model.c" || { echo "M is not symmetric: no LDLᵀ to time" >&2; exit 1; }
{
    cat "$dir/model.c"
    echo "#define NN $n"
    cat <<'HARNESS'
#include <stdio.h>
#include <string.h>
#include <time.h>
static double now(void) { struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
int main(void) {
  enum { N = NN, NY = 2 * NN };
  double p[1 + 2 * N], y[NY], dy[NY], buf[N * N + N], m[N * N], f[N], lu[N];
  p[0] = 9.81;
  for (int i = 1; i <= N; i++) { p[2 * i - 1] = 1 + 0.1 * i; p[2 * i] = 1 - 0.05 * i; }
  for (int i = 0; i < N; i++) { y[2 * i] = 0.5 - 0.1 * (i + 1); y[2 * i + 1] = 0.1 * i; }
  mass_matrix_and_forcing(0.0, y, p, buf);
  const int R = 200000;
  double sink = 0;
  for (int round = 0; round < 3; round++) {
    double t0 = now();
    for (int r = 0; r < R; r++) { memcpy(m, buf, sizeof m); memcpy(f, buf + N * N, sizeof f); solve_mass_matrix_lu(m, f); sink += f[N - 1]; }
    double t1 = now();
    for (int r = 0; r < R; r++) { memcpy(m, buf, sizeof m); memcpy(f, buf + N * N, sizeof f); solve_mass_matrix(m, f); sink += f[N - 1]; }
    double t2 = now();
    for (int r = 0; r < R; r++) { y[1] = 1e-9 * r; rhs(0.0, y, p, dy); sink += dy[NY - 1]; }
    double t3 = now();
    printf("n = %d: LU %.1f ns, LDLT %.1f ns, rhs (LDLT) %.1f ns\n", N, (t1 - t0) / R * 1e9, (t2 - t1) / R * 1e9, (t3 - t2) / R * 1e9);
  }
  memcpy(m, buf, sizeof m); memcpy(f, buf + N * N, sizeof f); solve_mass_matrix_lu(m, f); memcpy(lu, f, sizeof lu);
  memcpy(m, buf, sizeof m); memcpy(f, buf + N * N, sizeof f); solve_mass_matrix(m, f);
  double e = 0;
  for (int i = 0; i < N; i++) e = fmax(e, fabs(lu[i] - f[i]) / fmax(1, fabs(lu[i])));
  printf("largest relative difference LU / LDLT: %.3g (%g)\n", e, sink);
  return 0;
}
HARNESS
} > "$dir/bench.c"
cc -O2 -o "$dir/bench" "$dir/bench.c" -lm
"$dir/bench"
