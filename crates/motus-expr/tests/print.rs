//! The LaTeX and source-code printers, on expressions built with the constructors.

use std::path::PathBuf;
use std::process::Command;

use motus_expr::{CodegenError, Expr, Func, Symbol, default_name, to_c, to_latex, to_rust};

fn v(name: &str) -> Expr {
    Expr::var(name)
}

/// The `order`-th time derivative of `name`.
fn d(name: &str, order: u8) -> Expr {
    Expr::sym(Symbol::with_order(name, order))
}

fn f(func: Func, x: Expr) -> Expr {
    Expr::call1(func, x)
}

fn n(k: i64) -> Expr {
    Expr::int(k)
}

fn q(a: i64, b: i64) -> Expr {
    Expr::rational(a, b)
}

#[track_caller]
fn check(e: Expr, expected: &str) {
    assert_eq!(to_latex(&e), expected, "LaTeX of {e}");
}

#[test]
fn latex_symbols() {
    check(d("x", 1), r"\dot{x}");
    check(d("phi", 2), r"\ddot{\phi}");
    check(d("x", 3), r"\dddot{x}");
    check(d("x", 4), r"x^{(4)}");
    check(d("theta", 1), r"\dot{\theta}");
    check(v("Omega"), r"\Omega");
    check(v("varphi"), r"\varphi");
    check(v("lambda"), r"\lambda");
    check(v("e_r"), r"e_{r}");
    check(v("e_phi"), r"e_{\phi}");
    check(d("e_r", 1), r"\dot{e}_{r}");
    check(v("m0"), r"m_{0}");
    check(v("lambda12"), r"\lambda_{12}");
    check(v("F_max"), r"F_{\mathrm{max}}");
    check(v("kinetic"), r"\mathrm{kinetic}");
    check(Expr::pi(), r"\pi");
}

#[test]
fn latex_products_and_quotients() {
    let (g, l, m, x, y) = (v("g"), v("l"), v("m"), v("x"), v("y"));
    check(&g / &l, r"\frac{g}{l}");
    check(-(&m * &g) / l.clone(), r"-\frac{g m}{l}");
    check(&n(2) * &x, r"2 x");
    check(&n(2) * &Expr::pow(n(3), x.clone()), r"2 \cdot 3^{x}");
    check(&n(2) * &Expr::sqrt(n(3)), r"2 \sqrt{3}");
    check(&Expr::pi() * &Expr::powi(v("r"), 2), r"\pi r^{2}");
    check(Expr::div(n(1), &n(2) * &x), r"\frac{1}{2 x}");
    check(Expr::div(n(-1), &n(2) * &x), r"-\frac{1}{2 x}");
    check(&q(3, 2) * &x, r"\frac{3 x}{2}");
    check(q(-3, 2), r"-\frac{3}{2}");
    check(Expr::div(n(1), Expr::sqrt(x.clone())), r"\frac{1}{\sqrt{x}}");
    check(-(&x + &y), r"-\left(x + y\right)");
    // a negative multiple of a sum, which the constructors do not distribute, inside a sum
    check(&v("c") - &(&x + &y), r"c - \left(x + y\right)");
    check(&v("c") + &(&n(-2) * &(&x + &y)), r"c - 2 \left(x + y\right)");
    check(&v("c") * &(&x + &y), r"c \left(x + y\right)");
    check(&(&x + &y) / &v("c"), r"\frac{x + y}{c}");
    check(-(&(&x + &y) / &v("c")), r"-\frac{x + y}{c}");
    check(Expr::div(n(1), &x + &y), r"\frac{1}{x + y}");
    check(
        Expr::div(&n(2) * &(&x - &y), &v("c") * &(&x + &y)),
        r"\frac{2 \left(x - y\right)}{c \left(x + y\right)}",
    );
    check(&Expr::powi(v("omega"), 2) * &x, r"\omega^{2} x");
}

#[test]
fn latex_sums() {
    let (a, b, x, y) = (v("a"), v("b"), v("x"), v("y"));
    check(&x - &y, r"x - y");
    check(&(&a - &(&n(2) * &b)) + &n(3), r"a - 2 b + 3");
    check(&x + &q(1, 2), r"x + \frac{1}{2}");
    check(&x - &q(1, 2), r"x - \frac{1}{2}");
    // r phi'' + 2 r' phi' (the transverse acceleration, (6.4))
    let r = v("r");
    let transverse = &(&r * &d("phi", 2)) + &(&n(2) * &(&d("r", 1) * &d("phi", 1)));
    check(transverse, r"r \ddot{\phi} + 2 \dot{\phi} \dot{r}");
    // r'' - r phi'^2
    let radial = &d("r", 2) - &(&r * &Expr::powi(d("phi", 1), 2));
    check(radial, r"\ddot{r} - r \dot{\phi}^{2}");
}

#[test]
fn latex_powers() {
    let (x, y) = (v("x"), v("y"));
    check(Expr::powi(x.clone(), 2), r"x^{2}");
    check(Expr::sqrt(&x + &y), r"\sqrt{x + y}");
    check(Expr::pow(x.clone(), q(3, 2)), r"x^{3/2}");
    check(Expr::pow(&x + &y, q(3, 2)), r"\left(x + y\right)^{3/2}");
    check(Expr::pow(x.clone(), q(1, 3)), r"\sqrt[3]{x}");
    check(Expr::pow(x.clone(), v("n")), r"x^{n}");
    check(Expr::pow(x.clone(), -v("n")), r"x^{-n}");
    check(Expr::pow(n(-2), x.clone()), r"\left(-2\right)^{x}");
    check(Expr::powi(d("x", 4), 2), r"\left(x^{(4)}\right)^{2}");
    check(Expr::powi(d("x", 1), 2), r"\dot{x}^{2}");
    // `0^-1` is the undefined value, which absorbs a product
    check(Expr::powi(n(0), -1), r"\text{undefined}");
    check(&x * &Expr::powi(n(0), -1), r"\text{undefined}");
}

#[test]
fn latex_functions() {
    let (g, l, phi, x, y) = (v("g"), v("l"), v("phi"), v("x"), v("y"));
    check(Expr::sin(phi.clone()), r"\sin\phi");
    check(Expr::cos(x.clone()), r"\cos x");
    check(Expr::sin(&n(2) * &x), r"\sin\left(2 x\right)");
    check(Expr::div(-(&g * &Expr::sin(phi.clone())), l.clone()), r"-\frac{g}{l}\sin\phi");
    check(Expr::div(Expr::sin(phi.clone()), l.clone()), r"\frac{\sin\phi}{l}");
    check(Expr::powi(Expr::sin(x.clone()), 2), r"\sin^{2}x");
    check(Expr::powi(Expr::cos(phi.clone()), 3), r"\cos^{3}\phi");
    check(Expr::sqrt(Expr::sin(x.clone())), r"\sqrt{\sin x}");
    check(Expr::pow(Expr::sin(x.clone()), y.clone()), r"\left(\sin x\right)^{y}");
    check(&v("r") * &Expr::cos(v("theta")), r"r\cos\theta");
    check(&Expr::cos(x.clone()) * &Expr::sin(x.clone()), r"\sin x\cos x");
    check(&(&x * &f(Func::Exp, y.clone())) * &Expr::sin(phi.clone()), r"x e^{y}\sin\phi");
    check(f(Func::Exp, -(&v("t") / &v("tau"))), r"e^{-\frac{t}{\tau}}");
    check(f(Func::Log, x.clone()), r"\ln x");
    check(f(Func::Log, n(2)), r"\ln 2");
    check(Expr::powi(f(Func::Log, n(2)), 2), r"\ln^{2}2");
    check(f(Func::Cosh, Expr::pi()), r"\cosh\pi");
    check(f(Func::Log, q(1, 2)), r"\ln\left(\frac{1}{2}\right)");
    check(f(Func::Tanh, d("x", 1)), r"\tanh\dot{x}");
    check(f(Func::Asin, x.clone()), r"\arcsin x");
    check(f(Func::Atan, &y / &x), r"\arctan\left(\frac{y}{x}\right)");
    check(Expr::powi(f(Func::Atan, x.clone()), 2), r"\left(\arctan x\right)^{2}");
    check(Expr::call(Func::Atan2, vec![y.clone(), x.clone()]), r"\operatorname{atan2}\left(y, x\right)");
    check(f(Func::Abs, d("x", 1)), r"\left|\dot{x}\right|");
    check(f(Func::Sign, v("v")), r"\operatorname{sign} v");
    check(f(Func::Sign, &x - &y), r"\operatorname{sign}\left(x - y\right)");
}

#[test]
fn latex_vector_functions() {
    let (a, b, c) = (v("a"), v("b"), v("c"));
    let dot = |p: Expr, q: Expr| Expr::call(Func::Dot, vec![p, q]);
    let cross = |p: Expr, q: Expr| Expr::call(Func::Cross, vec![p, q]);
    check(dot(a.clone(), b.clone()), r"a \cdot b");
    check(cross(v("r"), v("F")), r"r \times F");
    check(&v("m") * &dot(a.clone(), b.clone()), r"m \left(a \cdot b\right)");
    check(cross(a.clone(), cross(b.clone(), c.clone())), r"a \times \left(b \times c\right)");
    check(dot(&a + &b, c.clone()), r"\left(a + b\right) \cdot c");
    check(f(Func::Norm, v("v")), r"\lVert v \rVert");
    check(f(Func::Unit, v("r")), r"\hat{r}");
    check(f(Func::Unit, &a + &b), r"\widehat{a + b}");
}

// ----- code --------------------------------------------------------------------------------

#[track_caller]
fn check_code(e: Expr, rust: &str, c: &str) {
    assert_eq!(to_rust(&e, &default_name).as_deref(), Ok(rust), "Rust of {e}");
    assert_eq!(to_c(&e, &default_name).as_deref(), Ok(c), "C of {e}");
}

#[test]
fn code_names() {
    assert_eq!(default_name(Symbol::new("x")), "x");
    assert_eq!(default_name(Symbol::with_order("x", 1)), "x_d1");
    assert_eq!(default_name(Symbol::with_order("phi", 2)), "phi_d2");
    check_code(d("phi", 2), "phi_d2", "phi_d2");
    let state = |s: Symbol| format!("s[{}]", s.order());
    assert_eq!(to_rust(&(&d("q", 1) * &d("q", 0)), &state).as_deref(), Ok("s[0] * s[1]"));
}

#[test]
fn code_numbers() {
    let x = v("x");
    check_code(n(3), "3.0", "3.0");
    check_code(n(-3), "-3.0", "-3.0");
    check_code(q(1, 2), "0.5", "0.5");
    check_code(q(-3, 8), "-0.375", "-0.375");
    check_code(q(1, 3), "1.0 / 3.0", "1.0 / 3.0");
    check_code(&x + &q(1, 3), "x + 1.0 / 3.0", "x + 1.0 / 3.0");
    check_code(&x - &q(1, 3), "x - 1.0 / 3.0", "x - 1.0 / 3.0");
    check_code(&x + &q(1, 2), "x + 0.5", "x + 0.5");
    check_code(Expr::pi(), "std::f64::consts::PI", "M_PI");
    check_code(&(&n(2) * &Expr::pi()) * &v("r"), "2.0 * std::f64::consts::PI * r", "2.0 * M_PI * r");
    check_code(Expr::int(100_000_000_000_000_000), "1e17", "1e17");
    check_code(Expr::sqrt(n(2)), "2.0_f64.sqrt()", "sqrt(2.0)");
    check_code(Expr::sqrt(q(1, 3)), "(1.0_f64 / 3.0).sqrt()", "sqrt(1.0 / 3.0)");
    check_code(Expr::pow(n(-2), x.clone()), "(-2.0_f64).powf(x)", "pow(-2.0, x)");
}

#[test]
fn code_arithmetic() {
    let (a, b, c, g, l, m, x, y) = (v("a"), v("b"), v("c"), v("g"), v("l"), v("m"), v("x"), v("y"));
    check_code(&(&m * &g) / &l, "g * m / l", "g * m / l");
    check_code(&x - &(&n(2) * &y), "x - 2.0 * y", "x - 2.0 * y");
    check_code(&a - &(&b / &c), "a - b / c", "a - b / c");
    check_code(&x / &n(3), "x / 3.0", "x / 3.0");
    check_code(&q(3, 2) * &x, "3.0 * x / 2.0", "3.0 * x / 2.0");
    check_code(Expr::div(n(1), &n(2) * &x), "1.0 / (2.0 * x)", "1.0 / (2.0 * x)");
    check_code(Expr::div(n(-1), &n(2) * &x), "-1.0 / (2.0 * x)", "-1.0 / (2.0 * x)");
    check_code(&(&a + &b) * &(&c + &x), "(a + b) * (c + x)", "(a + b) * (c + x)");
    check_code(-(&a + &b), "-(a + b)", "-(a + b)");
    check_code(&a / &(&b * &c), "a / (b * c)", "a / (b * c)");
}

#[test]
fn code_powers() {
    let (x, y) = (v("x"), v("y"));
    check_code(Expr::powi(x.clone(), 2), "x.powi(2)", "x * x");
    check_code(Expr::powi(x.clone(), 3), "x.powi(3)", "x * x * x");
    check_code(Expr::powi(x.clone(), 5), "x.powi(5)", "pow(x, 5.0)");
    check_code(Expr::powi(x.clone(), -2), "1.0 / x.powi(2)", "1.0 / (x * x)");
    check_code(-Expr::powi(x.clone(), 2), "-x.powi(2)", "-x * x");
    check_code(&v("a") / &Expr::powi(x.clone(), 2), "a / x.powi(2)", "a / (x * x)");
    check_code(Expr::powi(&x + &y, 2), "(x + y).powi(2)", "pow(x + y, 2.0)");
    check_code(Expr::powi(Expr::pi(), 2), "std::f64::consts::PI.powi(2)", "M_PI * M_PI");
    check_code(Expr::sqrt(&x + &y), "(x + y).sqrt()", "sqrt(x + y)");
    check_code(Expr::pow(x.clone(), q(-1, 2)), "1.0 / x.sqrt()", "1.0 / sqrt(x)");
    check_code(Expr::pow(x.clone(), q(3, 2)), "x.powf(1.5)", "pow(x, 1.5)");
    check_code(Expr::pow(x.clone(), q(1, 3)), "x.powf(1.0 / 3.0)", "pow(x, 1.0 / 3.0)");
    check_code(Expr::pow(x.clone(), &y + &n(1)), "x.powf(y + 1.0)", "pow(x, y + 1.0)");
    check_code(Expr::pow(-&x, y.clone()), "(-x).powf(y)", "pow(-x, y)");
    // no code for the undefined value `0^-1` (a NaN would go unnoticed)
    assert_eq!(to_rust(&Expr::powi(n(0), -1), &default_name), Err(motus_expr::CodegenError::Undefined));
    assert_eq!(to_c(&Expr::powi(n(0), -1), &default_name), Err(motus_expr::CodegenError::Undefined));
}

#[test]
fn code_functions() {
    let (g, l, phi, t, x, y) = (v("g"), v("l"), v("phi"), v("t"), v("x"), v("y"));
    check_code(Expr::sin(phi.clone()), "phi.sin()", "sin(phi)");
    check_code(Expr::cos(&x + &y), "(x + y).cos()", "cos(x + y)");
    check_code(
        Expr::div(-(&g * &Expr::sin(phi.clone())), l.clone()),
        "-g * phi.sin() / l",
        "-g * sin(phi) / l",
    );
    check_code(Expr::call(Func::Atan2, vec![y.clone(), x.clone()]), "y.atan2(x)", "atan2(y, x)");
    check_code(Expr::call(Func::Atan2, vec![-&y, &x + &n(1)]), "(-y).atan2(x + 1.0)", "atan2(-y, x + 1.0)");
    check_code(f(Func::Abs, x.clone()), "x.abs()", "fabs(x)");
    check_code(f(Func::Log, x.clone()), "x.ln()", "log(x)");
    check_code(f(Func::Exp, -(&t / &v("tau"))), "(-t / tau).exp()", "exp(-t / tau)");
    check_code(f(Func::Asin, d("x", 1)), "x_d1.asin()", "asin(x_d1)");
    check_code(
        f(Func::Sign, x.clone()),
        "(match x { v if v > 0.0 => 1.0_f64, v if v < 0.0 => -1.0, _ => 0.0 })",
        "((double)((x > 0.0) - (x < 0.0)))",
    );
    check_code(
        f(Func::Sign, &x - &y),
        "(match x - y { v if v > 0.0 => 1.0_f64, v if v < 0.0 => -1.0, _ => 0.0 })",
        "((double)((x - y > 0.0) - (x - y < 0.0)))",
    );
}

#[test]
fn code_rejects_vector_functions() {
    let (a, b) = (v("a"), v("b"));
    for (e, name) in [
        (Expr::call(Func::Dot, vec![a.clone(), b.clone()]), "dot"),
        (&n(2) * &Expr::call(Func::Cross, vec![a.clone(), b.clone()]), "cross"),
        (Expr::sin(f(Func::Norm, a.clone())), "norm"),
        (&b + &f(Func::Unit, a.clone()), "unit"),
    ] {
        for result in [to_rust(&e, &default_name), to_c(&e, &default_name)] {
            let err = result.expect_err("vector function");
            assert!(matches!(err, CodegenError::VectorFunction(_)));
            let message = err.to_string();
            assert!(message.contains(&format!("`{name}`")), "{message}");
            assert!(!message.ends_with('.'), "{message}");
        }
    }
}

// ----- compiled code agrees with f64 arithmetic ------------------------------------------------

/// The point at which the compiled expressions are evaluated.
const POINT: [(&str, u8, f64); 11] = [
    ("x", 0, 0.7),
    ("y", 0, -1.3),
    ("z", 0, 0.0),
    ("phi", 0, 0.4),
    ("phi", 1, 1.1),
    ("g", 0, 9.81),
    ("l", 0, 2.0),
    ("m", 0, 1.5),
    ("r", 0, 1.2),
    ("t", 0, 0.3),
    ("tau", 0, 2.5),
];

/// Six expressions covering every scalar construct, with their values computed by hand.
fn numeric_cases() -> Vec<(Expr, f64)> {
    let (x, y, z, phi, phi_d, g, l, m, r, t, tau) =
        (v("x"), v("y"), v("z"), v("phi"), d("phi", 1), v("g"), v("l"), v("m"), v("r"), v("t"), v("tau"));
    let (xv, yv, zv, phiv, phidv, gv, lv, mv, rv, tv, tauv) =
        (0.7_f64, -1.3_f64, 0.0_f64, 0.4_f64, 1.1_f64, 9.81_f64, 2.0_f64, 1.5_f64, 1.2_f64, 0.3_f64, 2.5_f64);
    let sign = |a: f64| {
        if a > 0.0 {
            1.0
        } else if a < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let pi = std::f64::consts::PI;
    vec![
        // -g sin(phi)/l - 2 phi' cos(phi)^2 / 3 + 1/3
        (
            Expr::add(vec![
                Expr::div(-(&g * &Expr::sin(phi.clone())), l.clone()),
                &q(-2, 3) * &(&phi_d * &Expr::powi(Expr::cos(phi.clone()), 2)),
                q(1, 3),
            ]),
            -gv * phiv.sin() / lv - 2.0 * phidv * phiv.cos().powi(2) / 3.0 + 1.0 / 3.0,
        ),
        // m (x^2 + y^2)^(3/2) / r^5 + pi y^3 - sqrt(x^2 + 1)
        (
            Expr::add(vec![
                Expr::div(
                    &m * &Expr::pow(&Expr::powi(x.clone(), 2) + &Expr::powi(y.clone(), 2), q(3, 2)),
                    Expr::powi(r.clone(), 5),
                ),
                &Expr::pi() * &Expr::powi(y.clone(), 3),
                -Expr::sqrt(&Expr::powi(x.clone(), 2) + &n(1)),
            ]),
            mv * (xv * xv + yv * yv).powf(1.5) / rv.powi(5) + pi * yv.powi(3) - (xv * xv + 1.0).sqrt(),
        ),
        // atan2(y, x) + asin(x/2) + acos(x) + atan(y) + tanh(y) cosh(x) - sinh(x) + tan(phi)
        (
            Expr::add(vec![
                Expr::call(Func::Atan2, vec![y.clone(), x.clone()]),
                f(Func::Asin, &x / &n(2)),
                f(Func::Acos, x.clone()),
                f(Func::Atan, y.clone()),
                &f(Func::Tanh, y.clone()) * &f(Func::Cosh, x.clone()),
                -f(Func::Sinh, x.clone()),
                f(Func::Tan, phi.clone()),
            ]),
            yv.atan2(xv) + (xv / 2.0).asin() + xv.acos() + yv.atan() + yv.tanh() * xv.cosh() - xv.sinh()
                + phiv.tan(),
        ),
        // exp(-t/tau) log(r) + abs(y) sign(y) + sign(z) + 3 sign(x - y)
        (
            Expr::add(vec![
                &f(Func::Exp, -(&t / &tau)) * &f(Func::Log, r.clone()),
                &f(Func::Abs, y.clone()) * &f(Func::Sign, y.clone()),
                f(Func::Sign, z.clone()),
                &n(3) * &f(Func::Sign, &x - &y),
            ]),
            (-tv / tauv).exp() * rv.ln() + yv.abs() * sign(yv) + sign(zv) + 3.0 * sign(xv - yv),
        ),
        // 1/(2 x y) - tan(phi)^-2 + x^(1/3) + r^y + sqrt(2)
        (
            Expr::add(vec![
                Expr::div(n(1), &n(2) * &(&x * &y)),
                -Expr::powi(f(Func::Tan, phi.clone()), -2),
                Expr::pow(x.clone(), q(1, 3)),
                Expr::pow(r.clone(), y.clone()),
                Expr::sqrt(n(2)),
            ]),
            1.0 / (2.0 * xv * yv) - 1.0 / phiv.tan().powi(2)
                + xv.powf(1.0 / 3.0)
                + rv.powf(yv)
                + 2.0_f64.sqrt(),
        ),
        // (x + y)^4 - (x - y)^-3 + 5/8 x^(5/2) phi'^2 - phi'^-1/r^(1/2) + pi^2
        (
            Expr::add(vec![
                Expr::powi(&x + &y, 4),
                -Expr::powi(&x - &y, -3),
                &q(5, 8) * &(&Expr::pow(x.clone(), q(5, 2)) * &Expr::powi(phi_d.clone(), 2)),
                -Expr::div(Expr::powi(phi_d.clone(), -1), Expr::sqrt(r.clone())),
                Expr::powi(Expr::pi(), 2),
            ]),
            (xv + yv).powi(4) - 1.0 / (xv - yv).powi(3) + 5.0 * xv.powf(2.5) * phidv.powi(2) / 8.0
                - 1.0 / (phidv * rv.sqrt())
                + pi * pi,
        ),
    ]
}

fn scratch_dir(tag: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("print-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// Fails the test when `tool` is not on PATH: a check that needs a compiler must not pass
/// without one (.ci/run installs `cc`; `rustc` comes with the toolchain).
fn require_tool(tool: &str) {
    if let Err(e) = Command::new(tool).arg("--version").output() {
        panic!(
            "`{tool}` is needed by this test and could not be run ({e}): install it (e.g. `apt-get install gcc` for cc)"
        );
    }
}

fn run(command: &mut Command) -> String {
    let out = command.output().expect("run");
    assert!(
        out.status.success(),
        "{command:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

#[track_caller]
fn compare(output: &str, cases: &[(Expr, f64)], language: &str) {
    let values: Vec<f64> = output.lines().map(|s| s.trim().parse().expect("a number")).collect();
    assert_eq!(values.len(), cases.len(), "{language} printed {output}");
    for ((e, expected), got) in cases.iter().zip(values) {
        let error = (got - expected).abs() / expected.abs().max(1e-300);
        assert!(error <= 1e-12, "{language}: {e} is {got}, by hand {expected} (relative error {error:e})");
    }
}

#[test]
fn generated_c_compiles_and_agrees() {
    require_tool("cc");
    let cases = numeric_cases();
    let params: Vec<String> = POINT
        .iter()
        .map(|(name, order, _)| format!("double {}", default_name(Symbol::with_order(name, *order))))
        .collect();
    let args: Vec<String> = POINT.iter().map(|(_, _, value)| format!("{value:?}")).collect();
    let mut src = String::from("#include <math.h>\n#include <stdio.h>\n\n");
    src.push_str(&format!("static void eval({}, double *out) {{\n", params.join(", ")));
    for (i, (e, _)) in cases.iter().enumerate() {
        src.push_str(&format!("    out[{i}] = {};\n", to_c(e, &default_name).expect("scalar")));
    }
    src.push_str("}\n\nint main(void) {\n");
    src.push_str(&format!("    double out[{}];\n", cases.len()));
    src.push_str(&format!("    eval({}, out);\n", args.join(", ")));
    src.push_str(&format!(
        "    for (int i = 0; i < {}; i++) printf(\"%.17g\\n\", out[i]);\n    return 0;\n}}\n",
        cases.len()
    ));
    let dir = scratch_dir("c");
    let (file, exe) = (dir.join("eval.c"), dir.join("eval"));
    std::fs::write(&file, &src).expect("write C");
    run(Command::new("cc").args(["-O1", "-Wall", "-Werror", "-o"]).arg(&exe).arg(&file).arg("-lm"));
    compare(&run(&mut Command::new(&exe)), &cases, "C");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn generated_rust_compiles_and_agrees() {
    require_tool("rustc");
    let cases = numeric_cases();
    let params: Vec<String> = POINT
        .iter()
        .map(|(name, order, _)| format!("{}: f64", default_name(Symbol::with_order(name, *order))))
        .collect();
    let args: Vec<String> = POINT.iter().map(|(_, _, value)| format!("{value:?}")).collect();
    let mut src = String::from("#![allow(clippy::all)]\n\n");
    src.push_str(&format!("fn eval({}) -> [f64; {}] {{\n    [\n", params.join(", "), cases.len()));
    for (e, _) in &cases {
        src.push_str(&format!("        {},\n", to_rust(e, &default_name).expect("scalar")));
    }
    src.push_str("    ]\n}\n\nfn main() {\n");
    src.push_str(&format!(
        "    for v in eval({}) {{\n        println!(\"{{v:?}}\");\n    }}\n}}\n",
        args.join(", ")
    ));
    let dir = scratch_dir("rust");
    let (file, exe) = (dir.join("eval.rs"), dir.join("eval"));
    std::fs::write(&file, &src).expect("write Rust");
    run(Command::new("rustc").args(["--edition", "2024", "-D", "warnings", "-o"]).arg(&exe).arg(&file));
    compare(&run(&mut Command::new(&exe)), &cases, "Rust");
    std::fs::remove_dir_all(&dir).ok();
}

// ----- random expressions: compiled code agrees with a direct evaluation of the tree -----------

/// A small deterministic generator (an LCG), so that failures reproduce.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 33) % n
    }
}

fn random_expr(rng: &mut Rng, depth: u32) -> Expr {
    let leaf = depth == 0 || rng.below(4) == 0;
    if leaf {
        return match rng.below(6) {
            0 => v("x"),
            1 => v("y"),
            2 => d("x", 1),
            3 => Expr::pi(),
            4 => n(i64::try_from(rng.below(7)).expect("small") - 3),
            _ => q(i64::try_from(rng.below(9)).expect("small") + 1, [2, 3, 4, 7][rng.below(4) as usize]),
        };
    }
    let sub = |rng: &mut Rng| random_expr(rng, depth - 1);
    match rng.below(9) {
        0 | 1 => Expr::add(vec![sub(rng), sub(rng), sub(rng)]),
        2 => Expr::sub(sub(rng), sub(rng)),
        3 | 4 => Expr::mul(vec![sub(rng), sub(rng)]),
        5 => Expr::div(sub(rng), sub(rng)),
        6 => {
            let e = sub(rng);
            let k = i64::try_from(rng.below(9)).expect("small") - 4;
            match rng.below(3) {
                0 => Expr::powi(e, k),
                1 => Expr::pow(e, q(k, 2)),
                _ => Expr::pow(Expr::add(vec![e, v("y")]), v("x")),
            }
        }
        _ => {
            let funcs = [
                Func::Sin,
                Func::Cos,
                Func::Tan,
                Func::Atan,
                Func::Sinh,
                Func::Tanh,
                Func::Exp,
                Func::Log,
                Func::Abs,
                Func::Sign,
                Func::Atan2,
                Func::Asin,
            ];
            let func = funcs[rng.below(funcs.len() as u64) as usize];
            let args = (0..func.arity()).map(|_| sub(rng)).collect();
            Expr::call(func, args)
        }
    }
}

/// The value of an expression at x = 0.7, y = 1.3, x' = -0.4, by the library's evaluator
/// (NaN where it is undefined).
fn evaluate(e: &Expr) -> f64 {
    e.eval(&|s| match (s.name(), s.order()) {
        ("x", 0) => Some(0.7),
        ("y", 0) => Some(1.3),
        ("x", 1) => Some(-0.4),
        _ => None,
    })
    .unwrap_or(f64::NAN)
}

/// Random expressions whose value is a moderate finite number (no domain errors, no overflow).
fn random_cases(count: usize) -> Vec<(Expr, f64)> {
    let mut rng = Rng(0x6d6f747573);
    let mut out = Vec::new();
    while out.len() < count {
        let e = random_expr(&mut rng, 4);
        let value = evaluate(&e);
        if value.is_finite() && value.abs() < 1e6 && (value == 0.0 || value.abs() > 1e-6) {
            out.push((e, value));
        }
    }
    out
}

/// Compile `cases` in a program of `language`, run it, and compare with the direct evaluation.
fn compile_and_compare(language: &str, cases: &[(Expr, f64)]) {
    let (compiler, file_name) = if language == "C" { ("cc", "random.c") } else { ("rustc", "random.rs") };
    require_tool(compiler);
    let mut src = String::new();
    if language == "C" {
        src.push_str("#include <math.h>\n#include <stdio.h>\n\nint main(void) {\n");
        src.push_str("    double x = 0.7, y = 1.3, x_d1 = -0.4;\n");
        for (e, _) in cases {
            let code = to_c(e, &default_name).expect("scalar");
            src.push_str(&format!("    printf(\"%.17g\\n\", (double)({code}));\n"));
        }
        src.push_str("    return 0;\n}\n");
    } else {
        src.push_str("#![allow(unused_parens)]\n\nfn main() {\n");
        src.push_str("    let (x, y, x_d1) = (0.7_f64, 1.3_f64, -0.4_f64);\n");
        for (e, _) in cases {
            let code = to_rust(e, &default_name).expect("scalar");
            src.push_str(&format!("    println!(\"{{:?}}\", {code});\n"));
        }
        src.push_str("}\n");
    }
    let dir = scratch_dir(&format!("random-{compiler}"));
    let (file, exe) = (dir.join(file_name), dir.join("random"));
    std::fs::write(&file, &src).expect("write source");
    let mut command = Command::new(compiler);
    if language == "C" {
        command.args(["-O1", "-o"]).arg(&exe).arg(&file).arg("-lm");
    } else {
        command.args(["--edition", "2024", "-o"]).arg(&exe).arg(&file);
    }
    run(&mut command);
    let output = run(&mut Command::new(&exe));
    let values: Vec<f64> = output.lines().map(|s| s.trim().parse().expect("a number")).collect();
    assert_eq!(values.len(), cases.len());
    for ((e, expected), got) in cases.iter().zip(values) {
        // evaluation orders differ (x*x against powf), so allow for rounding and mild cancellation
        let error = (got - expected).abs() / expected.abs().max(1.0);
        assert!(error <= 1e-9, "{language}: {e} is {got}, evaluated {expected}\n  code: {src}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn random_expressions_compile_and_agree() {
    let cases = random_cases(300);
    compile_and_compare("C", &cases);
    compile_and_compare("Rust", &cases);
}

#[test]
fn random_expressions_give_balanced_latex() {
    for (e, _) in random_cases(300) {
        let tex = to_latex(&e);
        let mut depth = 0i32;
        for c in tex.chars() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            assert!(depth >= 0, "{tex}");
        }
        assert_eq!(depth, 0, "{tex}");
        assert_eq!(tex.matches("\\left").count(), tex.matches("\\right").count(), "{tex}");
        assert!(!tex.contains("  ") && !tex.starts_with(' ') && !tex.ends_with(' '), "{tex}");
    }
}
