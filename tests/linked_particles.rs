//! Particles placed relative to another (issue 13 item 1, `origin = "A"`): the double
//! pendulum, the pendulum on a cart and the n-link pendulum derived from the Newton–Euler law
//! (6.1) in cylindrical components (6.4), each particle's acceleration its origin's plus its
//! own, against the textbook equations written out by hand here (by the normal form and at
//! random points), the tensions against a hand computation, and the energy conserved in
//! simulation.

use motus::cli::simulate::{Settings, Trajectory, simulate};
use motus::expr::{Assumptions, Expr, Symbol};
use motus_mechanics::EquationsOfMotion;
use motus_model::{Model, derive_model, load, parse_model};
use motus_ode::Method;

mod common;
use common::{assert_equiv, p};

#[path = "common/n_link.rs"]
mod n_link;
use n_link::NLink;

/// A small deterministic generator of numbers in [-1, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn positive(model: &Model) -> Assumptions {
    Assumptions::positive(model.parameters.iter().filter(|i| i.positive).map(|i| i.symbol))
}

fn equation<'e>(eom: &'e EquationsOfMotion, q: &str) -> &'e Expr {
    &eom.equations.iter().find(|e| e.coordinate.name() == q).unwrap_or_else(|| panic!("no {q}''")).rhs
}

fn reaction<'e>(eom: &'e EquationsOfMotion, r: &str) -> &'e Expr {
    &eom.reactions.iter().find(|e| e.name.name() == r).unwrap_or_else(|| panic!("no {r}")).expr
}

/// `e` with `name` replaced by `by`.
fn subs(e: &Expr, name: &str, by: &Expr) -> Expr {
    e.subs(Symbol::new(name), by)
}

/// The value of `e` at the model's parameters and the coordinates and rates in `state`
/// (`("phi1", angle, rate)`).
fn value(model: &Model, e: &Expr, state: &[(&str, f64, f64)]) -> f64 {
    let env = |s: Symbol| {
        model.parameter(s).map(|p| p.value).or_else(|| {
            let (_, a, r) = state.iter().find(|(n, _, _)| *n == s.name())?;
            match s.order() {
                0 => Some(*a),
                1 => Some(*r),
                _ => None,
            }
        })
    };
    e.eval(&env).unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

/// The solution `(x, y)` of `a11 x + a12 y = b1`, `a21 x + a22 y = b2` (Cramer's rule).
fn cramer(a11: &Expr, a12: &Expr, b1: &Expr, a21: &Expr, a22: &Expr, b2: &Expr) -> (Expr, Expr) {
    let det = a11 * a22 - a12 * a21;
    ((b1 * a22 - a12 * b2) / det.clone(), (a11 * b2 - a21 * b1) / det)
}

/// The double pendulum's equations as every textbook writes them, with `d = phi1 - phi2`
/// (both angles from the downward vertical):
/// `(m1 + m2) l1 phi1'' + m2 l2 phi2'' cos d + m2 l2 phi2'^2 sin d + (m1 + m2) g sin phi1 = 0`,
/// `l2 phi2'' + l1 phi1'' cos d - l1 phi1'^2 sin d + g sin phi2 = 0`, solved for
/// `(phi1'', phi2'')`.
fn textbook_double_pendulum() -> (Expr, Expr) {
    cramer(
        &p("(m1 + m2)*l1"),
        &p("m2*l2*cos(phi1 - phi2)"),
        &p("-m2*l2*phi2'^2*sin(phi1 - phi2) - (m1 + m2)*g*sin(phi1)"),
        &p("l1*cos(phi1 - phi2)"),
        &p("l2"),
        &p("l1*phi1'^2*sin(phi1 - phi2) - g*sin(phi2)"),
    )
}

fn settings(t_end: f64, rtol: f64) -> Settings {
    Settings {
        t0: 0.0,
        t_end,
        dt: Some(0.05),
        method: Method::Dop853,
        rtol,
        atol: rtol * 1e-3,
        max_steps: 10_000_000,
        max_step: None,
        jit: false,
    }
}

/// The worst relative change of the n-link energy along `tr` (columns `phi1`, `phi1'`, …).
fn energy_drift(tr: &Trajectory, links: &NLink) -> f64 {
    let col =
        |name: &str| tr.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"));
    let n = links.n();
    let angles: Vec<usize> = (1..=n).map(|i| col(&format!("phi{i}"))).collect();
    let rates: Vec<usize> = (1..=n).map(|i| col(&format!("phi{i}'"))).collect();
    let energy = |row: &[f64]| {
        let phi: Vec<f64> = angles.iter().map(|c| row[*c]).collect();
        let rate: Vec<f64> = rates.iter().map(|c| row[*c]).collect();
        links.energy(&phi, &rate)
    };
    let e0 = energy(&tr.rows[0]);
    assert!(e0.abs() > 1.0, "a test energy away from 0: {e0}");
    tr.rows.iter().map(|r| ((energy(r) - e0) / e0).abs()).fold(0.0, f64::max)
}

fn double_pendulum_links() -> NLink {
    NLink { masses: vec![1.0, 0.5], lengths: vec![1.0, 0.7], g: 9.81 }
}

#[test]
fn double_pendulum_equations_are_the_textbook_ones() {
    let model = load("examples/double-pendulum.toml").expect("reads");
    let eom = derive_model(&model).expect("derives");
    let names: Vec<String> = eom.free_coordinates.iter().map(|s| s.to_string()).collect();
    assert_eq!(names, ["phi1", "phi2"]);
    let (want1, want2) = textbook_double_pendulum();
    let pos = positive(&model);
    assert_equiv(equation(&eom, "phi1"), &want1, &pos, "phi1''");
    assert_equiv(equation(&eom, "phi2"), &want2, &pos, "phi2''");
    // and against the mass matrix solved numerically, at random states
    let links = double_pendulum_links();
    let mut random = Random(13);
    for _ in 0..20 {
        let phi = [3.0 * random.next(), 3.0 * random.next()];
        let rate = [2.0 * random.next(), 2.0 * random.next()];
        let state = [("phi1", phi[0], rate[0]), ("phi2", phi[1], rate[1])];
        let want = links.accelerations(&phi, &rate);
        for (q, w) in ["phi1", "phi2"].iter().zip(&want) {
            let got = value(&model, equation(&eom, q), &state);
            assert!((got - w).abs() <= 1e-9 * (1.0 + w.abs()), "{q}'' at {state:?}: {got} against {w}");
        }
    }
}

#[test]
fn double_pendulum_tensions_are_the_hand_ones() {
    let model = load("examples/double-pendulum.toml").expect("reads");
    let eom = derive_model(&model).expect("derives");
    let pos = positive(&model);
    // B's law along its e_r, then A's (the header of examples/double-pendulum.toml)
    let acc1 = equation(&eom, "phi1");
    let t2 = subs(
        &p("m2*(l2*phi2'^2 + l1*phi1'^2*cos(phi1 - phi2) + g*cos(phi2) + l1*A1*sin(phi1 - phi2))"),
        "A1",
        acc1,
    );
    let t1 = subs(&p("m1*(l1*phi1'^2 + g*cos(phi1)) + T2*cos(phi1 - phi2)"), "T2", &t2);
    assert_equiv(reaction(&eom, "T2"), &t2, &pos, "T2");
    assert_equiv(reaction(&eom, "T1"), &t1, &pos, "T1");
    // at one state, by the numbers (accelerations from the mass matrix)
    let links = double_pendulum_links();
    let (phi, rate) = ([0.7, -1.2], [1.5, -0.4]);
    let acc = links.accelerations(&phi, &rate);
    let want = links.tensions(&phi, &rate, &acc);
    let state = [("phi1", phi[0], rate[0]), ("phi2", phi[1], rate[1])];
    for (t, w) in ["T1", "T2"].iter().zip(&want) {
        let got = value(&model, reaction(&eom, t), &state);
        assert!((got - w).abs() <= 1e-9 * (1.0 + w.abs()), "{t}: {got} against {w}");
    }
}

#[test]
fn double_pendulum_conserves_energy_over_10_s() {
    let model = load("examples/double-pendulum.toml").expect("reads");
    let tr = simulate(&model, &settings(10.0, 1e-12)).expect("simulates");
    assert!(tr.rows.len() > 150, "{} rows", tr.rows.len());
    assert!((tr.rows.last().expect("a row")[0] - 10.0).abs() < 1e-12);
    let drift = energy_drift(&tr, &double_pendulum_links());
    assert!(drift < 1e-9, "energy drift {drift:e}");
}

#[test]
fn pendulum_on_a_cart_is_the_hand_derivation() {
    let model = load("examples/pendulum-on-cart.toml").expect("reads");
    let eom = derive_model(&model).expect("derives");
    let names: Vec<String> = eom.free_coordinates.iter().map(|s| s.to_string()).collect();
    assert_eq!(names, ["y", "phi"]);
    let pos = positive(&model);
    // (M + m) y'' + m l cos(phi) phi'' = m l phi'^2 sin(phi),  cos(phi) y'' + l phi'' = -g sin(phi)
    let (y, phi) = cramer(
        &p("M + m"),
        &p("m*l*cos(phi)"),
        &p("m*l*phi'^2*sin(phi)"),
        &p("cos(phi)"),
        &p("l"),
        &p("-g*sin(phi)"),
    );
    assert_equiv(equation(&eom, "y"), &y, &pos, "y''");
    assert_equiv(equation(&eom, "phi"), &phi, &pos, "phi''");
    let t = subs(&p("m*(l*phi'^2 + g*cos(phi) - Y*sin(phi))"), "Y", equation(&eom, "y"));
    let n = subs(&p("M*g + T*cos(phi)"), "T", &t);
    assert_equiv(reaction(&eom, "T"), &t, &pos, "T");
    assert_equiv(reaction(&eom, "N"), &n, &pos, "N");
    // the cart's momentum along the track is conserved: (M + m) y' + m l cos(phi) phi'
    let tr = simulate(&model, &settings(10.0, 1e-12)).expect("simulates");
    let col = |name: &str| tr.columns.iter().position(|c| c == name).expect("a column");
    let (cy, cp, cpr) = (col("y'"), col("phi"), col("phi'"));
    let (mm, m, l) = (2.0, 0.5, 0.8);
    let momentum = |r: &[f64]| (mm + m) * r[cy] + m * l * r[cp].cos() * r[cpr];
    let energy = |r: &[f64]| {
        let (vy, ph, w) = (r[cy], r[cp], r[cpr]);
        let bob = (-l * w * ph.sin()).powi(2) + (vy + l * w * ph.cos()).powi(2);
        0.5 * mm * vy * vy + 0.5 * m * bob - m * 9.81 * l * ph.cos()
    };
    let (p0, e0) = (momentum(&tr.rows[0]), energy(&tr.rows[0]));
    for r in &tr.rows {
        assert!((momentum(r) - p0).abs() < 1e-9, "momentum {} at t = {}", momentum(r), r[0]);
        assert!(((energy(r) - e0) / e0).abs() < 1e-9, "energy {} at t = {}", energy(r), r[0]);
    }
}

#[test]
fn triple_pendulum_follows_the_mass_matrix_and_conserves_energy() {
    let model = load("examples/triple-pendulum.toml").expect("reads");
    let eom = derive_model(&model).expect("derives");
    let links = NLink { masses: vec![1.0, 0.5, 0.3], lengths: vec![1.0, 0.7, 0.5], g: 9.81 };
    check_against_the_mass_matrix(&model, &eom, &links, 5);
    let tr = simulate(&model, &settings(10.0, 1e-12)).expect("simulates");
    let drift = energy_drift(&tr, &links);
    assert!(drift < 1e-9, "energy drift {drift:e}");
}

/// Every `phii''` and `Ti` of `eom` against [`NLink::accelerations`] and
/// [`NLink::tensions`] at `count` random states.
fn check_against_the_mass_matrix(model: &Model, eom: &EquationsOfMotion, links: &NLink, count: usize) {
    let n = links.n();
    let names: Vec<String> = (1..=n).map(|i| format!("phi{i}")).collect();
    let mut random = Random(n as u64);
    for _ in 0..count {
        let phi: Vec<f64> = (0..n).map(|_| 3.0 * random.next()).collect();
        let rate: Vec<f64> = (0..n).map(|_| 2.0 * random.next()).collect();
        let state: Vec<(&str, f64, f64)> = (0..n).map(|i| (names[i].as_str(), phi[i], rate[i])).collect();
        let acc = links.accelerations(&phi, &rate);
        let tensions = links.tensions(&phi, &rate, &acc);
        for i in 0..n {
            let got = value(model, equation(eom, &names[i]), &state);
            assert!(
                (got - acc[i]).abs() <= 1e-8 * (1.0 + acc[i].abs()),
                "{}'' (n = {n}): {got} against {}",
                names[i],
                acc[i]
            );
            let t = format!("T{}", i + 1);
            let got = value(model, reaction(eom, &t), &state);
            let w = tensions[i];
            assert!((got - w).abs() <= 1e-8 * (1.0 + w.abs()), "{t} (n = {n}): {got} against {w}");
        }
    }
}

/// The n-link pendulum of the generator (tests/common/n_link.rs) for n = 1..3: the explicit
/// solve is exact for every n but grows steeply (about 200 bytes of equations for n = 1,
/// 1,400 for n = 2, 210,000 for n = 3; n = 4 does not finish in 30 s in a debug build), so
/// larger n wait for the mass-matrix form (issue 13 item 3).
#[test]
fn n_link_pendulum_follows_the_mass_matrix_and_conserves_energy() {
    for n in 1..=3 {
        let links = NLink::new(n);
        let model = parse_model(&format!("n{n}.toml"), &links.model()).expect("reads");
        let eom = derive_model(&model).expect("derives");
        assert_eq!(eom.equations.len(), n);
        assert_eq!(eom.reactions.len(), n);
        check_against_the_mass_matrix(&model, &eom, &links, 5);
        let tr = simulate(&model, &settings(2.0, 1e-10)).expect("simulates");
        let drift = energy_drift(&tr, &links);
        assert!(drift < 1e-7, "n = {n}: energy drift {drift:e}");
    }
}

#[test]
fn one_and_two_links_are_the_hand_equations() {
    let one = parse_model("n1.toml", &NLink::new(1).model()).expect("reads");
    let eom = derive_model(&one).expect("derives");
    let pos = positive(&one);
    // the simple pendulum (6.67b), (6.67c): theta'' + (g/l) sin(theta) = 0, T = m l (theta'^2 + (g/l) cos(theta))
    assert_equiv(equation(&eom, "phi1"), &p("-g*sin(phi1)/l1"), &pos, "phi1''");
    assert_equiv(reaction(&eom, "T1"), &p("m1*l1*(phi1'^2 + g*cos(phi1)/l1)"), &pos, "T1");
    let two = parse_model("n2.toml", &NLink::new(2).model()).expect("reads");
    let eom = derive_model(&two).expect("derives");
    let (want1, want2) = textbook_double_pendulum();
    let pos = positive(&two);
    assert_equiv(equation(&eom, "phi1"), &want1, &pos, "phi1''");
    assert_equiv(equation(&eom, "phi2"), &want2, &pos, "phi2''");
}

/// The order of the tables does not matter: B written before its origin A derives the same.
#[test]
fn a_chain_is_resolved_whatever_the_order_of_the_tables() {
    let text = std::fs::read_to_string("examples/double-pendulum.toml").expect("reads");
    let a_at = text.find("[particles.A]").expect("A");
    let b_at = text.find("[particles.B]").expect("B");
    let end = text.find("[initial]").expect("initial");
    let swapped = format!("{}{}\n{}{}", &text[..a_at], &text[b_at..end], &text[a_at..b_at], &text[end..]);
    assert!(swapped.find("[particles.B]") < swapped.find("[particles.A]"));
    let model = parse_model("swapped.toml", &swapped).expect("reads");
    let eom = derive_model(&model).expect("derives");
    let names: Vec<String> = eom.free_coordinates.iter().map(|s| s.to_string()).collect();
    assert_eq!(names, ["phi2", "phi1"]);
    let (want1, want2) = textbook_double_pendulum();
    let pos = positive(&model);
    assert_equiv(equation(&eom, "phi1"), &want1, &pos, "phi1''");
    assert_equiv(equation(&eom, "phi2"), &want2, &pos, "phi2''");
}
