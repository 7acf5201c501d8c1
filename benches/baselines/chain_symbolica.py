"""The spring chain's equations and their solve for the accelerations with Symbolica (issue 16,
item 4), beside `cargo bench --bench chain_derive`: the chain of tests/common/chain.rs (n
particles, Cartesian, a spring of stiffness k_s and natural length L from the origin to P1 and
between neighbours, gravity -m g k), built as Newton's second law m a_i - F_i = 0 for the 3n
acceleration symbols, then solved for them as issue 16 measured it: the coefficients of the
accelerations taken, and the linear system solved over rational functions (Symbolica's
`Matrix.solve` on `RationalPolynomial` entries, the square roots of the spring lengths among
the variables).

Per n: the median wall time of the build + solve (repeats below), the operations of the solved
accelerations (counted as motus counts its printed results: every + - * / ^ and unary minus,
every function call, the / of a rational; on Symbolica's printed text), and each solution
checked numerically against the forces at a random point.

usage: python benches/baselines/chain_symbolica.py [N ...]   (default 4 8 16 32 64)
Symbolica: `python3 -m venv /tmp/v && /tmp/v/bin/pip install symbolica` (unlicensed mode is
enough for this size); without it the script prints a note and exits with status 0.
"""

import math
import random
import re
import statistics
import sys
import time

try:
    import symbolica
    from symbolica import Expression, Matrix, S
except ImportError:
    print("note: symbolica is not installed (pip install symbolica): the Symbolica route is skipped")
    sys.exit(0)


def chain(n):
    """The equations m a_i - F_i = 0 (3n of them) and the 3n acceleration symbols."""
    m, k_s, L, g = S("m", "k_s", "L", "g")
    pos = [S(f"x{i}", f"y{i}", f"z{i}") for i in range(1, n + 1)]
    acc = [S(f"ax{i}", f"ay{i}", f"az{i}") for i in range(1, n + 1)]
    zero = Expression.num(0)
    force = [[zero, zero, -m * g] for _ in range(n)]
    for i in range(n):
        # the spring from P_{i-1} (the origin for P1) to P_i
        d = [pos[i][c] - (pos[i - 1][c] if i > 0 else 0) for c in range(3)]
        r = (d[0] ** 2 + d[1] ** 2 + d[2] ** 2) ** Expression.parse("1/2")
        for c in range(3):
            f = -k_s * (r - L) * d[c] / r
            force[i][c] = force[i][c] + f
            if i > 0:
                force[i - 1][c] = force[i - 1][c] - f
    equations = [m * acc[i][c] - force[i][c] for i in range(n) for c in range(3)]
    return equations, [a for row in acc for a in row]


def solve(n):
    """The route of issue 16: build the equations, take the coefficients of the accelerations,
    solve the linear system over rational functions (a `Matrix` of `RationalPolynomial`s; the
    spring lengths' square roots are variables of the rational functions)."""
    equations, unknowns = chain(n)
    coefficients = [[e.coefficient(a).to_rational_polynomial() for a in unknowns] for e in equations]
    rest = []
    for e in equations:
        for a in unknowns:
            e = e.replace(a, 0)
        rest.append([(-e).to_rational_polynomial()])
    x = Matrix.from_nested(coefficients).solve(Matrix.from_nested(rest))
    return x, equations, unknowns


def entries(column):
    """The entries of a column matrix, as Expressions (from its printed form `{{a},{b},...}`)."""
    text = str(column)
    assert text.startswith("{{") and text.endswith("}}"), text[:40]
    return [Expression.parse(t) for t in text[2:-2].split("},{")]


OPERATION = re.compile(r"[-+*/^]|[A-Za-z_][A-Za-z_0-9]*\(")


def operations(e):
    """motus's operation count of a printed result (see crates/motus-expr/src/expr/count.rs)."""
    text = str(e).replace("**", "^")
    return len(OPERATION.findall(text))


def check(n, values, equations, unknowns):
    """The solved accelerations satisfy the equations at a random point (relative 1e-9)."""
    rng = random.Random(n)
    point = {S("m"): 0.1 + rng.random(), S("k_s"): 10 + rng.random(), S("L"): 0.1, S("g"): 9.81}
    for i in range(1, n + 1):
        for c in "xyz":
            point[S(f"{c}{i}")] = 0.1 * i + 0.05 * rng.random()
    sub = dict(zip(unknowns, values))
    for eq in equations:
        e = eq
        for a, v in sub.items():
            e = e.replace(a, v)
        force = eq
        for a in unknowns:
            force = force.replace(a, 0)
        scale = 1.0 + abs(complex(force.evaluate(point)))
        residual = complex(e.evaluate(point))
        assert abs(residual) < 1e-9 * scale, f"n = {n}: residual {residual}"


def main():
    ns = [int(a) for a in sys.argv[1:]] or [4, 8, 16, 32, 64]
    print(f"Symbolica {symbolica.__version__}, unlicensed mode (one thread)")
    print("| n | states | build + solve ms (median) | fastest | runs | operations of the 3n accelerations |")
    print("|---:|---:|---:|---:|---:|---:|")
    rows = []
    for n in ns:
        runs = 11 if n <= 16 else (5 if n <= 32 else 3)
        times = []
        for _ in range(runs):
            t0 = time.perf_counter()
            values, equations, unknowns = solve(n)
            times.append(time.perf_counter() - t0)
        values = entries(values)
        assert len(values) == 3 * n
        check(n, values, equations, unknowns)
        ms = statistics.median(times) * 1e3
        rows.append((n, ms))
        ops = sum(operations(v) for v in values)
        print(f"| {n} | {6 * n} | {ms:.2f} | {min(times) * 1e3:.2f} | {runs} | {ops} |", flush=True)
    if len(rows) > 1:
        xs = [math.log(n) for n, _ in rows]
        ys = [math.log(t) for _, t in rows]
        mx, my = statistics.mean(xs), statistics.mean(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        print(f"growth exponent (least-squares fit of log t against log n): {slope:.2f}")


if __name__ == "__main__":
    main()
