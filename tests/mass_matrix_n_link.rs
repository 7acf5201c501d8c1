//! The n-link pendulum's mass-matrix form by projection on the partial velocities (issue 13,
//! item 3's goals; crates/motus-mechanics/src/mass_matrix/projection.rs), for n = 1..10 and
//! 16, against the hand derivation of tests/common/n_link.rs: Lagrange's equations (Newton's
//! law (6.1) of each bob in cylindrical components (6.4), summed from the tip along each
//! `e_phi`), `M_jk = S_max(j,k) l_j l_k cos(phi_j - phi_k)`,
//! `f_j = -sum_k S_max(j,k) l_j l_k sin(phi_j - phi_k) phi_k'^2 - S_j g l_j sin(phi_j)`,
//! `S_i = m_i + … + m_n`, and the tensions from each bob's law along its `e_r`, from the tip.

mod common;
use common::p;

#[path = "common/n_link.rs"]
mod n_link;

#[path = "common/dense.rs"]
mod dense;

use motus::expr::{Expr, Symbol};
use motus::mechanics::{MassMatrixForm, derive_mass_matrix};
use motus::model::{Model, derive_model, parse_model};
use motus_compile::{Inputs, MassMatrixSystem, Op, Tape, TapeBuilder};
use motus_ode::{FnSystem, Method, Options, Output, solve};
use n_link::NLink;

/// `x` solving `m x = f` (M is regular at every state these tests draw).
fn solve_dense(m: Vec<Vec<f64>>, f: Vec<f64>) -> Vec<f64> {
    dense::solve(m, f).expect("a regular mass matrix")
}

/// A small deterministic generator of numbers in [0, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn eval(e: &Expr, values: &[(Symbol, f64)]) -> f64 {
    e.eval(&|s| values.iter().find(|(v, _)| *v == s).map(|(_, x)| *x))
        .unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

fn close(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "{what}: {got} against {want}");
}

fn derive(n: usize) -> (NLink, Model, MassMatrixForm) {
    let chain = NLink::new(n);
    let model = parse_model(&format!("n{n}.toml"), &chain.model()).expect("the generated model reads");
    let form = derive_mass_matrix(&model.problem).unwrap_or_else(|e| panic!("n = {n}: {e}"));
    assert_eq!(form.mass_matrix.len(), n);
    assert_eq!(form.reactions.len(), n);
    (chain, model, form)
}

/// The model's parameters and a state (angles, rates) as symbol values.
fn state(model: &Model, form: &MassMatrixForm, phi: &[f64], rate: &[f64]) -> Vec<(Symbol, f64)> {
    let mut values = model.parameter_values();
    for (i, q) in form.free_coordinates.iter().enumerate() {
        values.push((*q, phi[i]));
        values.push((q.derivative(), rate[i]));
    }
    values
}

#[test]
fn m_f_and_the_tensions_are_the_hand_ones_for_1_to_10_links() {
    let mut random = Random(0x5eed_1234);
    let mut compared = 0;
    for n in 1..=10 {
        let (chain, model, form) = derive(n);
        for _ in 0..5 {
            let phi: Vec<f64> = (0..n).map(|_| 6.0 * random.next() - 3.0).collect();
            let rate: Vec<f64> = (0..n).map(|_| 4.0 * random.next() - 2.0).collect();
            let mut values = state(&model, &form, &phi, &rate);
            let m = chain.mass_matrix(&phi);
            let f = chain.forcing(&phi, &rate);
            for (j, (row, want)) in form.mass_matrix.iter().zip(&m).enumerate() {
                for (k, (e, w)) in row.iter().zip(want).enumerate() {
                    close(eval(e, &values), *w, &format!("n = {n}: M_{j}{k}"));
                }
                close(eval(&form.forcing[j], &values), f[j], &format!("n = {n}: f_{j}"));
            }
            let acc = chain.accelerations(&phi, &rate);
            values.extend(form.accelerations().into_iter().zip(acc.iter().copied()));
            for (r, want) in form.reactions.iter().zip(chain.tensions(&phi, &rate, &acc)) {
                close(eval(&r.expr, &values), want, &format!("n = {n}: {}", r.name));
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 50);
}

#[test]
fn the_mass_matrix_form_conserves_energy_in_simulation_for_1_to_10_links() {
    for n in 1..=10 {
        let (chain, model, form) = derive(n);
        let system = MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values())
            .expect("compiles");
        let rhs = FnSystem::new(system.dimension(), |t, y: &[f64], dy: &mut [f64]| system.rhs(t, y, dy));
        // y = [phi1, phi1', phi2, phi2', …]
        let y0: Vec<f64> = chain.initial_angles().iter().flat_map(|a| [*a, 0.0]).collect();
        let options = Options {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-13,
            output: Output::Grid(0.05),
            max_steps: 1_000_000,
            ..Options::new(0.0, 2.0)
        };
        let solution = solve(&rhs, &y0, &options, &[]).unwrap_or_else(|e| panic!("n = {n}: {e}"));
        let energy = |y: &[f64]| {
            let phi: Vec<f64> = y.iter().step_by(2).copied().collect();
            let rate: Vec<f64> = y.iter().skip(1).step_by(2).copied().collect();
            chain.energy(&phi, &rate)
        };
        let e0 = energy(&y0);
        assert!(e0.abs() > 1.0, "a test energy away from 0: {e0}");
        assert_eq!(solution.t.len(), 41, "n = {n}: rows every 0.05 s over 2 s");
        let drift = solution.y.chunks(2 * n).map(|y| ((energy(y) - e0) / e0).abs()).fold(0.0, f64::max);
        assert!(drift < 1e-7, "n = {n}: energy drift {drift:e}");
        // and the chain moved: the last bob swung away from its start
        let last = &solution.y[solution.y.len() - 2 * n..];
        assert!((last[2 * n - 2] - y0[2 * n - 2]).abs() > 1e-3, "n = {n}: the tip did not move");
    }
}

#[test]
fn the_explicit_solve_agrees_with_the_mass_matrix_form_for_1_to_3_links() {
    let mut random = Random(42);
    let mut compared = 0;
    for n in 1..=3 {
        let (_, model, form) = derive(n);
        let explicit = derive_model(&model).expect("derives");
        for _ in 0..10 {
            let phi: Vec<f64> = (0..n).map(|_| 6.0 * random.next() - 3.0).collect();
            let rate: Vec<f64> = (0..n).map(|_| 4.0 * random.next() - 2.0).collect();
            let mut values = state(&model, &form, &phi, &rate);
            let m = form.mass_matrix.iter().map(|r| r.iter().map(|e| eval(e, &values)).collect()).collect();
            let f = form.forcing.iter().map(|e| eval(e, &values)).collect();
            let acc = solve_dense(m, f);
            for (a, eq) in acc.iter().zip(&explicit.equations) {
                close(*a, eval(&eq.rhs, &values), &format!("n = {n}: {}''", eq.coordinate));
            }
            values.extend(form.accelerations().into_iter().zip(acc.iter().copied()));
            for (r, e) in form.reactions.iter().zip(&explicit.reactions) {
                assert_eq!(r.name, e.name);
                close(eval(&r.expr, &values), eval(&e.expr, &values), &format!("n = {n}: {}", r.name));
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 30);
}

/// The printed size of `M`, `f` and the tensions (the operation count of `Expr`).
fn printed_size(form: &MassMatrixForm) -> (usize, usize, usize) {
    let m = form.mass_matrix.iter().flatten().map(Expr::operation_count).sum();
    let f = form.forcing.iter().map(Expr::operation_count).sum();
    let t = form.reactions.iter().map(|r| r.expr.operation_count()).sum();
    (m, f, t)
}

/// The tensions written by hand for n links: the law of the bobs below rod i along `e_r_i`,
/// `T_i = S_i (l_i phi_i'^2 + g cos(phi_i)) + sum_(j != i) S_max(i,j) l_j (phi_j'' sin(phi_j - phi_i)
/// + phi_j'^2 cos(phi_j - phi_i))`, `S_i = m_i + … + m_n`.
fn hand_tensions(n: usize) -> Vec<Expr> {
    let below = |i: usize| format!("({})", (i..=n).map(|k| format!("m{k}")).collect::<Vec<_>>().join(" + "));
    (1..=n)
        .map(|i| {
            let mut t = format!("{}*(l{i}*phi{i}'^2 + g*cos(phi{i}))", below(i));
            for j in (1..=n).filter(|j| *j != i) {
                t += &format!(
                    " + {}*l{j}*(phi{j}''*sin(phi{j} - phi{i}) + phi{j}'^2*cos(phi{j} - phi{i}))",
                    below(i.max(j))
                );
            }
            p(&t)
        })
        .collect()
}

/// Sizes, not times: the printed `M`, `f` and tensions grow as the hand derivation does, as
/// n^3 (n^2 entries of `M` and n^2 terms of `f` and of the tensions, each with a sum of up to
/// n masses and at most 14 other operations: `3 n^2 (n + 14)`, 23,040 at n = 16), within a
/// factor 2 of it; and from 8 to 16 links by at most 9x (the fraction-free elimination grew
/// 250x from 4 to 8 links: 31 kB to 7.7 MB). For n <= 3 each tension is no longer than the
/// hand one (and equal to it in value: see the test above).
#[test]
fn the_printed_form_grows_as_the_hand_derivation_for_up_to_16_links() {
    let (_, _, eight) = derive(8);
    let (_, _, sixteen) = derive(16);
    let (m8, f8, t8) = printed_size(&eight);
    let (m16, f16, t16) = printed_size(&sixteen);
    let hand = |n: usize| 3 * n * n * (n + 14);
    assert!(m16 + f16 + t16 <= 2 * hand(16), "n = 16: M {m16}, f {f16}, T {t16} against {}", hand(16));
    assert!(m16 + f16 + t16 <= 9 * (m8 + f8 + t8), "n = 8 to 16: {} to {}", m8 + f8 + t8, m16 + f16 + t16);
    // M is the textbook one, entry by entry: S_max(j,k) l_j l_k cos(phi_j - phi_k)
    assert_eq!(
        sixteen.mass_matrix[2][9].to_string(),
        "l10*l3*(m10 + m11 + m12 + m13 + m14 + m15 + m16)*cos(phi10 - phi3)"
    );
    for n in 1..=3 {
        let (_, _, form) = derive(n);
        for (r, hand) in form.reactions.iter().zip(hand_tensions(n)) {
            assert!(
                r.expr.operation_count() <= hand.operation_count(),
                "n = {n}: {} = {} is longer than {hand}",
                r.name,
                r.expr
            );
        }
    }
}

/// The tape of `M` and `f` (as `MassMatrixSystem` builds it) from builder `builder`.
fn m_and_f_tape(
    form: &MassMatrixForm,
    model: &Model,
    builder: fn(Inputs) -> Result<TapeBuilder, motus_compile::CompileError>,
) -> Tape {
    let states: Vec<Symbol> = form.free_coordinates.iter().flat_map(|q| [*q, q.derivative()]).collect();
    let symbols: Vec<Symbol> = model.parameter_values().iter().map(|(s, _)| *s).collect();
    let mut b = builder(Inputs::new(model.problem.time, states, symbols)).expect("inputs");
    let entries = form.mass_matrix.iter().flatten().chain(&form.forcing);
    let outputs: Vec<_> = entries.map(|e| b.expr(e, "an entry").expect("lowers")).collect();
    b.tape(&outputs).expect("a tape")
}

/// The angle differences (crates/motus-compile/src/lower/angle_differences.rs) on the n-link
/// tape: `sin` and `cos` of each `phi_j` instead of both of each `phi_j - phi_k` beside
/// gravity's `sin(phi_j)` (`n^2` nodes and `n(n-1)/2` `sincos` calls before, `2n` and `n`
/// after; not at n = 2, the same 4 nodes either way), and the compiled right-hand side still
/// the hand derivation's accelerations.
#[test]
fn the_tape_takes_sin_and_cos_of_each_angle_not_of_each_pair_for_2_to_16_links() {
    let mut random = Random(0x7219_0001);
    for n in 2..=16 {
        let (chain, model, form) = derive(n);
        let with = m_and_f_tape(&form, &model, TapeBuilder::new);
        let without = m_and_f_tape(&form, &model, TapeBuilder::without_angle_differences);
        let counts = |t: &Tape| (t.count(Op::Sin), t.count(Op::Cos));
        let pairs = n * (n - 1) / 2;
        assert_eq!(counts(&without), (pairs + n, pairs), "n = {n}");
        let rewritten = if n == 2 { (pairs + n, pairs) } else { (n, n) };
        assert_eq!(counts(&with), rewritten, "n = {n}");
        let system = MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values())
            .expect("compiles");
        assert_eq!(counts(system.tape()), rewritten, "n = {n}");
        #[cfg(feature = "jit")]
        {
            let sincos = |t: &Tape| t.jit().expect("native code").sin_cos_calls();
            assert_eq!((sincos(&without), sincos(&with)), (pairs, if n == 2 { pairs } else { n }), "n = {n}");
        }
        for _ in 0..3 {
            let phi: Vec<f64> = (0..n).map(|_| 6.0 * random.next() - 3.0).collect();
            let rate: Vec<f64> = (0..n).map(|_| 4.0 * random.next() - 2.0).collect();
            let y: Vec<f64> = phi.iter().zip(&rate).flat_map(|(q, r)| [*q, *r]).collect();
            let mut dy = vec![0.0; 2 * n];
            system.rhs(0.0, &y, &mut dy);
            for (k, want) in chain.accelerations(&phi, &rate).iter().enumerate() {
                close(dy[2 * k + 1], *want, &format!("n = {n}: phi{}''", k + 1));
            }
        }
    }
}
