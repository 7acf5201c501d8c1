#!/usr/bin/env python3
"""ns per right-hand-side call of `motus codegen --lang c` compiled at -O2, beside Symbolica's
compiled C++ evaluator of the same equations (issue 16 item 2; docs/performance.md,
"Generated C").

Models: Foucault's pendulum, the spherical pendulum, the chain of 16 particles joined by
springs (96 states, tests/common/chain.rs's model). For motus, three columns:

- `rhs`: the whole function, parameter-only terms (sin(lambda), g/l) computed at every call;
- `rhs_cached`: the per-call part after `rhs_prelude(p, cache)`, the way the generated code is
  meant to be used (docs/codegen.md);
each compiled with `cc -O2` in its own translation unit (no inlining into the loop), called in a
loop that changes one state per call, best of 5 runs of N calls.

Symbolica (`pip install symbolica`, its unlicensed mode, in a virtual environment): the same
equations (motus derive --format json, symbols renamed), `Expression.evaluator_multiple`, whose
`.compile(...)` writes its C++ evaluator; that source is compiled here with `g++ -O2` (no
`-ffast-math`, as motus's) and its `NAME_realf64(inputs, scratch, out)` called from the same
kind of C loop. Two columns: the parameters as inputs (as motus's `rhs`), and the parameters as
exact constants, folded by Symbolica (as `rhs_cached`). When Symbolica cannot be imported, its
columns are skipped with a printed note.

Usage: python3 benches/baselines/codegen_c_speed.py [path/to/motus]
(default target/release/motus, else target/debug/motus; the generated code does not depend on
how motus was built). Prints a Markdown table and the load average.
"""

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from fractions import Fraction

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CALLS = 2_000_000


def motus_binary():
    if len(sys.argv) > 1:
        return sys.argv[1]
    for profile in ("release", "debug"):
        path = os.path.join(ROOT, "target", profile, "motus")
        if os.path.exists(path):
            return path
    sys.exit("no motus binary: cargo build --release first, or give its path")


def chain_model(n):
    """tests/common/chain.rs's chain_model(n), the same text."""
    s = (
        f'name = "chain of {n} particles joined by springs"\n\n[parameters]\n'
        'm = { value = 0.1, unit = "kg" }\n'
        'k_s = { value = 50.0, unit = "N/m", about = "stiffness of every spring" }\n'
        'L = { value = 0.1, unit = "m", about = "natural length of every spring" }\n'
        'g = { value = 9.81, unit = "m/s^2" }\n\n'
    )

    def spring(d):
        return f"-k_s*(norm({d}) - L)*unit({d})"

    for i in range(1, n + 1):
        forces = [("weight", "-m*g*k")]
        left = "pos_P1" if i == 1 else f"pos_P{i} - pos_P{i - 1}"
        forces.append(("left", spring(left)))
        if i < n:
            forces.append(("right", spring(f"pos_P{i} - pos_P{i + 1}")))
        body = ", ".join(f'{k} = "{v}"' for k, v in forces)
        s += (
            f'[particles.P{i}]\ncoordinates = {{ system = "cartesian", names = ["x{i}", "y{i}", "z{i}"] }}\n'
            f"forces = {{ {body} }}\n\n"
        )
    s += "[initial]\n"
    for i in range(1, n + 1):
        s += f"x{i} = {0.12 * i!r}\ny{i} = {0.01 * i!r}\nz{i} = 0.0\n\"x{i}'\" = 0.0\n\"y{i}'\" = 0.0\n\"z{i}'\" = 0.0\n"
    return s


HARNESS = r"""#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "m.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
  long calls = atol(argv[1]);
  double y[M_N_STATES], dy[M_N_STATES], p[M_N_PARAMETERS] = {PARAMS}, cache[M_RHS_CACHE_LEN];
  double best_full = 1e30, best_cached = 1e30, sink = 0.0;
  (void)argc;
  for (int i = 0; i < M_N_STATES; i++) y[i] = 0.3 + 0.01 * i;
  for (int run = 0; run < 5; run++) {
    double t0 = now();
    for (long k = 0; k < calls; k++) { y[0] = 0.3 + 1e-9 * (double)(k & 1023); m_rhs(0.5, y, p, dy); sink += dy[1]; }
    double t1 = now();
    m_rhs_prelude(p, cache);
    for (long k = 0; k < calls; k++) { y[0] = 0.3 + 1e-9 * (double)(k & 1023); m_rhs_cached(0.5, y, p, cache, dy); sink += dy[1]; }
    double t2 = now();
    if (t1 - t0 < best_full) best_full = t1 - t0;
    if (t2 - t1 < best_cached) best_cached = t2 - t1;
  }
  printf("%.2f %.2f %g\n", 1e9 * best_full / calls, 1e9 * best_cached / calls, sink);
  return 0;
}
"""


SYMBOLICA_HARNESS = r"""#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

void NAME_realf64(const double *params, double *Z, double *out);
unsigned long NAME_realf64_get_buffer_len(void);
size_t NAME_realf64_get_output_len(void);

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
  long calls = atol(argv[1]);
  double in[] = {INPUTS}, best = 1e30, sink = 0.0;
  double *z = calloc(NAME_realf64_get_buffer_len() + 1, sizeof(double));
  double *out = calloc(NAME_realf64_get_output_len() + 1, sizeof(double));
  (void)argc;
  for (int run = 0; run < 5; run++) {
    double t0 = now();
    for (long k = 0; k < calls; k++) { in[0] = 0.3 + 1e-9 * (double)(k & 1023); NAME_realf64(in, z, out); sink += out[1]; }
    double t1 = now();
    if (t1 - t0 < best) best = t1 - t0;
  }
  printf("%.2f %g\n", 1e9 * best / calls, sink);
  return 0;
}
"""


def motus_ns(motus, model, work):
    src = subprocess.run(
        [motus, "codegen", model, "--lang", "c", "--form", "explicit", "--prefix", "m", "--header", os.path.join(work, "m.h")],
        check=True, capture_output=True, text=True,
    ).stdout
    with open(os.path.join(work, "m.c"), "w") as f:
        f.write(src)
    derived = json.loads(subprocess.run([motus, "derive", model, "--format", "json"], check=True, capture_output=True, text=True).stdout)
    # the parameters in the order of p: the comment line `// p = [name = value, ...]`
    line = next(l for l in src.splitlines() if l.startswith("// p = ["))
    params = [kv.split(" = ")[1] for kv in line[len("// p = ["):-1].split(", ")]
    with open(os.path.join(work, "bench.c"), "w") as f:
        f.write(HARNESS.replace("PARAMS", ", ".join(params)))
    exe = os.path.join(work, "bench")
    subprocess.run(["cc", "-std=c99", "-O2", "-I", work, "-o", exe, os.path.join(work, "bench.c"), os.path.join(work, "m.c"), "-lm"], check=True)
    full, cached, _ = subprocess.run([exe, str(CALLS)], check=True, capture_output=True, text=True).stdout.split()
    names = [kv.split(" = ")[0] for kv in line[len("// p = ["):-1].split(", ")]
    values = [float(v) for v in params]
    states_line = next(l for l in src.splitlines() if l.startswith("// y = ["))
    states = states_line[len("// y = ["):-1].split(", ")
    return float(full), float(cached), derived, states, list(zip(names, values))


TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*'*")


def symbolica_ns(derived, states, params, work, tag):
    from symbolica import Expression, E, S

    rename = {s: f"y{i}" for i, s in enumerate(states)}
    # the rates are the states themselves: dy = [q1', f1, q2', f2, ...]
    rhs = {e["coordinate"]: e["rhs"] for e in derived["equations"]}
    outputs = []
    for i in range(0, len(states), 2):
        outputs.append(states[i + 1])
        outputs.append(rhs[states[i]])

    def convert(text, constants):
        def sub(m):
            name = m.group(0)
            if name in rename:
                return rename[name]
            for k, (p, v) in enumerate(params):
                if p == name:
                    if constants:
                        fr = Fraction(v)  # the exact double
                        return f"({fr.numerator}/{fr.denominator})"
                    return f"p{k}"
            return name  # a function name (sin, cos, sqrt)

        return TOKEN.sub(sub, text)

    result = []
    for constants in (False, True):
        exprs = [E(convert(o, constants)) for o in outputs]
        inputs = [S(f"y{i}") for i in range(len(states))] + ([] if constants else [S(f"p{k}") for k in range(len(params))])
        ev = Expression.evaluator_multiple(exprs, inputs, n_cores=1)
        name = f"{tag}_{'c' if constants else 'p'}"
        cpp = os.path.join(work, name + ".cpp")
        # (compile writes the C++ source; its own shared library is not used here)
        ev.compile(name, cpp, os.path.join(work, name + ".so"), "real", optimization_level=2)
        row = [0.3 + 0.01 * i for i in range(len(states))] + ([] if constants else [v for _, v in params])
        harness = os.path.join(work, name + "_bench.c")
        with open(harness, "w") as f:
            f.write(SYMBOLICA_HARNESS.replace("NAME", name).replace("INPUTS", ", ".join(repr(v) for v in row)))
        exe = os.path.join(work, name + "_bench")
        subprocess.run(["g++", "-O2", "-c", "-o", exe + "_f.o", cpp], check=True)
        subprocess.run(["cc", "-std=c99", "-O2", "-c", "-o", exe + ".o", harness], check=True)
        subprocess.run(["g++", "-o", exe, exe + ".o", exe + "_f.o", "-lm"], check=True)
        ns, _ = subprocess.run([exe, str(CALLS)], check=True, capture_output=True, text=True).stdout.split()
        result.append(float(ns))
    return result


def main():
    motus = motus_binary()
    try:
        import symbolica  # noqa: F401
        have_symbolica = True
    except ImportError:
        have_symbolica = False
        print("note: Symbolica is not installed (pip install symbolica in a virtual environment); its columns are skipped\n")
    rows = []
    with tempfile.TemporaryDirectory() as work:
        chain = os.path.join(work, "chain16.toml")
        with open(chain, "w") as f:
            f.write(chain_model(16))
        models = [
            ("Foucault (4 states)", os.path.join(ROOT, "examples", "foucault.toml")),
            ("spherical pendulum (4)", os.path.join(ROOT, "examples", "spherical-pendulum.toml")),
            ("chain of 16 (96)", chain),
        ]
        for k, (label, model) in enumerate(models):
            full, cached, derived, states, params = motus_ns(motus, model, work)
            symb = symbolica_ns(derived, states, params, work, f"m{k}") if have_symbolica else None
            rows.append((label, full, cached, symb))
    print("| model | motus `rhs` -O2 | motus `rhs_cached` -O2 | Symbolica, p as inputs | Symbolica, p folded | `rhs_cached` / Symbolica folded |")
    print("|---|---|---|---|---|---|")
    for label, full, cached, symb in rows:
        if symb:
            print(f"| {label} | {full:.1f} | {cached:.1f} | {symb[0]:.1f} | {symb[1]:.1f} | {cached / symb[1]:.2f} |")
        else:
            print(f"| {label} | {full:.1f} | {cached:.1f} | - | - | - |")
    print(f"\nns per call; load average {os.getloadavg()[0]:.1f}, {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
