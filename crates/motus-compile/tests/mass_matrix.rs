//! Mass-matrix systems (issue 13, item 3): `M(q) q'' = f(q, q')` compiled and solved at each
//! call, against the textbook double pendulum's explicit accelerations.
//!
//! The double pendulum (point masses m1, m2 on massless rods l1, l2, angles from the
//! downward vertical, d = theta1 - theta2), as every textbook writes it:
//!   (m1 + m2)*l1*theta1'' + m2*l2*cos(d)*theta2'' = -m2*l2*theta2'^2*sin(d) - (m1 + m2)*g*sin(theta1)
//!   l1*cos(d)*theta1'' + l2*theta2'' = l1*theta1'^2*sin(d) - g*sin(theta2)
//! and solved:
//!   theta1'' = (-g*(2*m1 + m2)*sin(theta1) - m2*g*sin(theta1 - 2*theta2)
//!               - 2*sin(d)*m2*(theta2'^2*l2 + theta1'^2*l1*cos(d))) / (l1*(2*m1 + m2 - m2*cos(2*d)))
//!   theta2'' = 2*sin(d)*(theta1'^2*l1*(m1 + m2) + g*(m1 + m2)*cos(theta1) + theta2'^2*l2*m2*cos(d))
//!               / (l2*(2*m1 + m2 - m2*cos(2*d)))

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use motus_compile::{MassMatrixSystem, SingularMassMatrix};
use motus_expr::{Expr, Symbol, parse};
use motus_mechanics::Reaction;

/// Counts this thread's allocations, to show a call allocates nothing.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator; the counter is a const-initialised
// thread-local `Cell`, which allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn s(name: &str) -> Symbol {
    Symbol::new(name)
}

fn p(text: &str) -> Expr {
    parse(text).unwrap_or_else(|e| panic!("{text}: {e:?}"))
}

const PARAMETERS: [(&str, f64); 5] = [("m1", 1.3), ("m2", 0.7), ("l1", 1.1), ("l2", 0.6), ("g", 9.81)];

fn parameters() -> Vec<(Symbol, f64)> {
    PARAMETERS.iter().map(|(n, v)| (s(n), *v)).collect()
}

/// The balance along the second rod, `m2*(row 2 of M q'' - f)`: zero along the motion, a
/// reaction that names both accelerations.
const RESIDUAL: &str =
    "m2*(l1*cos(theta1 - theta2)*theta1'' + l2*theta2'' - l1*theta1'^2*sin(theta1 - theta2) + g*sin(theta2))";

fn double_pendulum() -> MassMatrixSystem {
    let m = vec![
        vec![p("(m1 + m2)*l1"), p("m2*l2*cos(theta1 - theta2)")],
        vec![p("l1*cos(theta1 - theta2)"), p("l2")],
    ];
    let f = vec![
        p("-m2*l2*theta2'^2*sin(theta1 - theta2) - (m1 + m2)*g*sin(theta1)"),
        p("l1*theta1'^2*sin(theta1 - theta2) - g*sin(theta2)"),
    ];
    let reactions = [Reaction { name: s("R"), expr: p(RESIDUAL) }];
    MassMatrixSystem::new(&[s("theta1"), s("theta2")], &m, &f, &reactions, s("t"), &parameters())
        .expect("compiles")
}

/// The textbook's explicit accelerations at `y = [theta1, theta1', theta2, theta2']`.
fn explicit(y: &[f64]) -> [f64; 2] {
    let [m1, m2, l1, l2, g] = PARAMETERS.map(|(_, v)| v);
    let (t1, w1, t2, w2) = (y[0], y[1], y[2], y[3]);
    let d = t1 - t2;
    let den = 2.0 * m1 + m2 - m2 * (2.0 * d).cos();
    let a1 = (-g * (2.0 * m1 + m2) * t1.sin()
        - m2 * g * (t1 - 2.0 * t2).sin()
        - 2.0 * d.sin() * m2 * (w2 * w2 * l2 + w1 * w1 * l1 * d.cos()))
        / (l1 * den);
    let a2 =
        2.0 * d.sin() * (w1 * w1 * l1 * (m1 + m2) + g * (m1 + m2) * t1.cos() + w2 * w2 * l2 * m2 * d.cos())
            / (l2 * den);
    [a1, a2]
}

/// Deterministic points (xorshift64*) in `[-3, 3]`.
fn states(count: usize) -> Vec<[f64; 4]> {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    (0..count).map(|_| [next(), next(), next(), next()]).collect()
}

/// The accelerations agree to 1e-12 relative, measured against the size of the terms they
/// come from (an acceleration near zero is a difference of terms of order `g/l`).
#[track_caller]
fn assert_accelerations(dy: &[f64], y: &[f64]) {
    let want = explicit(y);
    let scale = 9.81 / 0.6 + y[1] * y[1] + y[3] * y[3];
    for (i, w) in want.iter().enumerate() {
        let got = dy[2 * i + 1];
        assert!((got - w).abs() <= 1e-12 * w.abs().max(scale), "q{}'' = {got} vs {w} at {y:?}", i + 1);
        assert_eq!(dy[2 * i], y[2 * i + 1], "the rate of q{}", i + 1);
    }
}

#[test]
fn the_interpreted_double_pendulum_gives_the_textbook_accelerations() {
    let system = double_pendulum();
    assert!(!system.is_native());
    let mut dy = [0.0; 4];
    let points = states(200);
    for y in &points {
        system.try_rhs(0.0, y, &mut dy).expect("M is regular: det = l1*l2*(m1 + m2*sin(d)^2) > 0");
        assert_accelerations(&dy, y);
    }
    assert_eq!(points.len(), 200);
}

#[test]
fn the_reactions_see_the_solved_accelerations() {
    let system = double_pendulum();
    let mut r = [f64::NAN];
    for y in states(50) {
        system.reactions(0.0, &y, &mut r).expect("regular");
        // the residual of the second row is zero to rounding (terms of order m2*g)
        assert!(r[0].abs() <= 1e-12 * 100.0, "{r:?} at {y:?}");
    }
}

#[test]
fn a_call_allocates_nothing() {
    let system = double_pendulum();
    let mut dy = [0.0; 4];
    let y = [0.3, -0.2, 1.1, 0.5];
    system.try_rhs(0.0, &y, &mut dy).expect("regular");
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..100 {
        system.try_rhs(0.0, &y, &mut dy).expect("regular");
        system.rhs(0.0, &y, &mut dy);
    }
    assert_eq!(ALLOCATIONS.with(Cell::get), before, "allocations in 200 calls");
    assert_accelerations(&dy, &y);
}

#[test]
fn a_singular_mass_matrix_is_an_error_not_a_silent_nan() {
    // M = [[x, x], [1, 1]] is singular everywhere; M = [[x]] at x = 0 only
    let (x, t) = (s("x"), s("t"));
    let m = vec![vec![p("x"), p("x")], vec![p("1"), p("1")]];
    let f = vec![p("1"), p("2")];
    let system = MassMatrixSystem::new(&[x, s("z")], &m, &f, &[], t, &[]).expect("compiles");
    let mut dy = [0.0; 4];
    let err = system.try_rhs(0.5, &[2.0, 0.0, 0.0, 0.0], &mut dy).expect_err("singular");
    assert_eq!(err.column, 1);
    assert!(err.to_string().contains("singular at t = 0.5"), "{err}");

    let one = MassMatrixSystem::new(&[x], &[vec![p("x")]], &[p("1")], &[], t, &[]).expect("compiles");
    let mut dy = [0.0; 2];
    one.try_rhs(0.0, &[0.25, 1.0], &mut dy).expect("regular at x = 1/4");
    assert_eq!(dy, [1.0, 4.0]);
    assert_eq!(one.take_singular(), None);
    one.rhs(1.5, &[0.0, 1.0], &mut dy);
    assert!(dy.iter().all(|v| v.is_nan()));
    let kept: SingularMassMatrix = one.take_singular().expect("the error is kept");
    assert_eq!((kept.t, kept.column, kept.pivot), (1.5, 0, 0.0));
    assert_eq!(one.take_singular(), None, "taken once");
}

#[test]
fn a_mass_matrix_of_the_wrong_shape_is_refused() {
    let m = vec![vec![p("1"), p("0")]];
    let err =
        MassMatrixSystem::new(&[s("x"), s("y")], &m, &[p("0"), p("0")], &[], s("t"), &[]).expect_err("1 row");
    assert!(err.to_string().contains("expected 2 rows of the mass matrix, got 1"), "{err}");
}

#[cfg(feature = "jit")]
#[test]
fn native_and_interpreted_agree_on_the_double_pendulum() {
    let interpreted = double_pendulum();
    let native = double_pendulum().into_native().expect("native code");
    assert!(native.is_native());
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    let (mut ra, mut rb) = ([0.0], [0.0]);
    let points = states(200);
    for y in &points {
        interpreted.try_rhs(0.0, y, &mut a).expect("regular");
        native.try_rhs(0.0, y, &mut b).expect("regular");
        // the JIT applies the interpreter's operations (Op::apply), and the solve is shared
        assert_eq!(a, b, "at {y:?}");
        assert_accelerations(&b, y);
        interpreted.reactions(0.0, y, &mut ra).expect("regular");
        native.reactions(0.0, y, &mut rb).expect("regular");
        assert_eq!(ra, rb);
    }
    assert_eq!(points.len(), 200);
}
