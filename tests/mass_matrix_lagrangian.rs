//! The n-link pendulum's mass-matrix form (issue 13; crates/motus-mechanics/src/mass_matrix/)
//! against an independent numeric Lagrangian, for n = 2..6 at random states.
//!
//! The oracle shares no code with the derivation: the bobs' positions are computed as numbers,
//! `x_i = sum_(k<=i) l_k cos(phi_k)` (down, the model's `i`) and `y_i = sum_(k<=i) l_k sin(phi_k)`,
//! the velocities `v_i = sum_(k<=i) l_k phi_k' (-sin(phi_k), cos(phi_k))`, and
//! `L(q, q') = T - V` with `T = 1/2 sum m_i |v_i|^2`, `V = -sum m_i g x_i`. Lagrange's equations
//! `d/dt (dL/dq') - dL/dq = 0` read `M q'' = f` with `M = d^2 T / dq'^2` and
//! `f = dL/dq - (d/dq (dL/dq')) q'`. `T` is quadratic in `q'`, so
//! `M_jk = T(e_j + e_k) - T(e_j) - T(e_k)` exactly (for `j = k`, `2 T(e_j)`); `dL/dq_j` and the
//! derivative of the momenta `p = M q'` along `q'` are central differences (step 1e-5, error
//! about 1e-10, compared at 1e-7 relative).

#[path = "common/n_link.rs"]
mod n_link;

use motus::expr::{Expr, Symbol};
use motus::mechanics::{MassMatrixForm, derive_mass_matrix};
use motus::model::parse_model;
use n_link::NLink;

/// A small deterministic generator of numbers in [0, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The chain's kinetic energy at angles `phi` and rates `rate`.
fn kinetic(chain: &NLink, phi: &[f64], rate: &[f64]) -> f64 {
    let (mut vx, mut vy, mut t) = (0.0, 0.0, 0.0);
    for i in 0..chain.n() {
        vx -= chain.lengths[i] * rate[i] * phi[i].sin();
        vy += chain.lengths[i] * rate[i] * phi[i].cos();
        t += 0.5 * chain.masses[i] * (vx * vx + vy * vy);
    }
    t
}

/// The chain's potential energy (gravity along the downward `x`).
fn potential(chain: &NLink, phi: &[f64]) -> f64 {
    let (mut x, mut v) = (0.0, 0.0);
    for ((l, m), q) in chain.lengths.iter().zip(&chain.masses).zip(phi) {
        x += l * q.cos();
        v -= m * chain.g * x;
    }
    v
}

fn lagrangian(chain: &NLink, phi: &[f64], rate: &[f64]) -> f64 {
    kinetic(chain, phi, rate) - potential(chain, phi)
}

/// `M(q)` from `T` alone (exact for a quadratic form).
fn lagrange_mass_matrix(chain: &NLink, phi: &[f64]) -> Vec<Vec<f64>> {
    let n = chain.n();
    let unit = |j: usize, k: usize| -> Vec<f64> {
        (0..n).map(|i| f64::from(u8::from(i == j)) + f64::from(u8::from(i == k && k != j))).collect()
    };
    let t = |v: &[f64]| kinetic(chain, phi, v);
    (0..n)
        .map(|j| {
            (0..n)
                .map(|k| {
                    if j == k {
                        2.0 * t(&unit(j, j))
                    } else {
                        t(&unit(j, k)) - t(&unit(j, j)) - t(&unit(k, k))
                    }
                })
                .collect()
        })
        .collect()
}

/// `f(q, q') = dL/dq - (d/dq (M q')) q'`, by central differences.
fn lagrange_forcing(chain: &NLink, phi: &[f64], rate: &[f64]) -> Vec<f64> {
    let n = chain.n();
    let h = 1e-5;
    let momenta = |q: &[f64]| -> Vec<f64> {
        let m = lagrange_mass_matrix(chain, q);
        (0..n).map(|j| (0..n).map(|k| m[j][k] * rate[k]).sum()).collect()
    };
    let along = |s: f64| -> Vec<f64> { phi.iter().zip(rate).map(|(q, r)| q + s * r).collect() };
    let (ahead, behind) = (momenta(&along(h)), momenta(&along(-h)));
    (0..n)
        .map(|j| {
            let mut plus = phi.to_vec();
            let mut minus = phi.to_vec();
            plus[j] += h;
            minus[j] -= h;
            let dl_dq = (lagrangian(chain, &plus, rate) - lagrangian(chain, &minus, rate)) / (2.0 * h);
            dl_dq - (ahead[j] - behind[j]) / (2.0 * h)
        })
        .collect()
}

/// The values of the chain's parameters and of a state, by name (as the generated model
/// names them: `m1.., l1.., g`, `phi1..`).
fn values(chain: &NLink, phi: &[f64], rate: &[f64]) -> Vec<(Symbol, f64)> {
    let mut v = vec![(Symbol::new("g"), chain.g)];
    for i in 0..chain.n() {
        v.push((Symbol::new(&format!("m{}", i + 1)), chain.masses[i]));
        v.push((Symbol::new(&format!("l{}", i + 1)), chain.lengths[i]));
        let q = Symbol::new(&format!("phi{}", i + 1));
        v.push((q, phi[i]));
        v.push((q.derivative(), rate[i]));
    }
    v
}

fn eval(e: &Expr, values: &[(Symbol, f64)]) -> f64 {
    e.eval(&|s| values.iter().find(|(v, _)| *v == s).map(|(_, x)| *x))
        .unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

fn close(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() <= 1e-7 * (1.0 + want.abs()), "{what}: {got} against {want}");
}

fn derive(chain: &NLink) -> MassMatrixForm {
    let n = chain.n();
    let model = parse_model(&format!("n{n}.toml"), &chain.model()).expect("the generated model reads");
    let form = derive_mass_matrix(&model.problem).unwrap_or_else(|e| panic!("n = {n}: {e}"));
    let names: Vec<String> = form.free_coordinates.iter().map(|q| q.to_string()).collect();
    let want: Vec<String> = (1..=n).map(|i| format!("phi{i}")).collect();
    assert_eq!(names, want, "n = {n}: one row per angle, in order");
    form
}

/// `M` is symmetric (printed entry by entry, and in value) and `M`, `f` equal the numeric
/// Lagrangian's at 5 random states for each n = 2..6 (angles in [-pi, pi], rates in [-3, 3]).
#[test]
fn m_is_symmetric_and_m_f_match_a_numeric_lagrangian_for_2_to_6_links() {
    let mut random = Random(0x1a9_2a71);
    let mut compared = 0;
    for n in 2..=6 {
        let chain = NLink::new(n);
        let form = derive(&chain);
        for j in 0..n {
            for k in 0..n {
                assert_eq!(form.mass_matrix[j][k], form.mass_matrix[k][j], "n = {n}: M_{j}{k} printed");
            }
        }
        for _ in 0..5 {
            let phi: Vec<f64> = (0..n).map(|_| std::f64::consts::PI * (2.0 * random.next() - 1.0)).collect();
            let rate: Vec<f64> = (0..n).map(|_| 3.0 * (2.0 * random.next() - 1.0)).collect();
            let v = values(&chain, &phi, &rate);
            let m = lagrange_mass_matrix(&chain, &phi);
            let f = lagrange_forcing(&chain, &phi, &rate);
            for j in 0..n {
                for (k, want) in m[j].iter().enumerate() {
                    let got = eval(&form.mass_matrix[j][k], &v);
                    close(got, *want, &format!("n = {n}: M_{j}{k}"));
                    close(got, eval(&form.mass_matrix[k][j], &v), &format!("n = {n}: M_{j}{k} = M_{k}{j}"));
                }
                close(eval(&form.forcing[j], &v), f[j], &format!("n = {n}: f_{j} at {phi:?}, {rate:?}"));
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 25);
}
