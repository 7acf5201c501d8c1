//! The mass-matrix form of a tree of particles, not a chain (crates/motus-mechanics/src/mass_matrix/tree.rs:
//! `mu(a, b)`, the mass at or below the lower of two particles, is zero when neither is below
//! the other): a Y pendulum, bob `P1` on rod 1 from the pin, bobs `P2` and `P3` each on its own
//! rod from `P1`, in cylindrical coordinates (6.4) with `i` pointing down. Against the hand
//! derivation (Lagrange's equations of the positions `x_1 = l1 e_r(phi1)`,
//! `x_k = x_1 + l_k e_r(phi_k)`, and each rod's tension from the law (6.1) of the bobs below
//! it along its `e_r`), `S = m1 + m2 + m3`, `k = 2, 3`:
//! - `M_11 = S l1^2`, `M_1k = m_k l1 l_k cos(phi1 - phi_k)`, `M_kk = m_k l_k^2`, `M_23 = 0`;
//! - `f_1 = -S g l1 sin(phi1) - sum_k m_k l1 l_k sin(phi1 - phi_k) phi_k'^2`,
//!   `f_k = -m_k g l_k sin(phi_k) - m_k l_k l1 sin(phi_k - phi1) phi1'^2`;
//! - `T1 = S (l1 phi1'^2 + g cos(phi1)) + sum_k m_k l_k (phi_k'' sin(phi_k - phi1) + phi_k'^2 cos(phi_k - phi1))`,
//!   `T_k = m_k (l_k phi_k'^2 + g cos(phi_k)) + m_k l1 (phi1'' sin(phi1 - phi_k) + phi1'^2 cos(phi1 - phi_k))`;
//!
//! evaluated at random states (the accelerations too: the tensions are identities in them).

use motus::expr::{Expr, Symbol};
use motus::mechanics::derive_mass_matrix;
use motus::model::parse_model;

const MODEL: &str = r#"
name = "Y pendulum"
source = "(6.4)"

[parameters]
g = { value = 9.81, unit = "m/s^2" }
m1 = { value = 1.0, unit = "kg" }
m2 = { value = 1.3, unit = "kg" }
m3 = { value = 0.7, unit = "kg" }
l1 = { value = 1.0, unit = "m" }
l2 = { value = 0.8, unit = "m" }
l3 = { value = 1.2, unit = "m" }

[unknowns]
T1 = "tension of rod 1"
T2 = "tension of rod 2"
T3 = "tension of rod 3"

[particles.P1]
mass = "m1"
coordinates = { system = "cylindrical", names = ["r1", "phi1", "z1"], fixed = { r1 = "l1", z1 = "0" } }
forces = { weight = "m1*g*i", rod1 = "-T1*e_r", rod2 = "T2*e_r_P2", rod3 = "T3*e_r_P3" }

[particles.P2]
mass = "m2"
coordinates = { system = "cylindrical", origin = "P1", names = ["r2", "phi2", "z2"], fixed = { r2 = "l2", z2 = "0" } }
forces = { weight = "m2*g*i", rod2 = "-T2*e_r" }

[particles.P3]
mass = "m3"
coordinates = { system = "cylindrical", origin = "P1", names = ["r3", "phi3", "z3"], fixed = { r3 = "l3", z3 = "0" } }
forces = { weight = "m3*g*i", rod3 = "-T3*e_r" }

[initial]
phi1 = 0.4
"phi1'" = 0.0
phi2 = -0.3
"phi2'" = 0.0
phi3 = 0.9
"phi3'" = 0.0
"#;

/// A small deterministic generator of numbers in [0, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn close(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "{what}: {got} against {want}");
}

#[test]
fn the_y_pendulum_has_the_hand_m_f_and_tensions() {
    let model = parse_model("y.toml", MODEL).expect("the model reads");
    let form = derive_mass_matrix(&model.problem).expect("derives");
    let names: Vec<String> = form.free_coordinates.iter().map(|q| q.to_string()).collect();
    assert_eq!(names, ["phi1", "phi2", "phi3"]);
    // the two branches do not couple: no mass is below both
    assert!(
        form.mass_matrix[1][2].is_zero() && form.mass_matrix[2][1].is_zero(),
        "M_23 = {}",
        form.mass_matrix[1][2]
    );
    let (m, l, g) = ([1.0, 1.3, 0.7], [1.0, 0.8, 1.2], 9.81);
    let s = m[0] + m[1] + m[2];
    let mut random = Random(20_261_221);
    let mut compared = 0;
    for _ in 0..20 {
        let phi: Vec<f64> = (0..3).map(|_| 6.0 * random.next() - 3.0).collect();
        let rate: Vec<f64> = (0..3).map(|_| 4.0 * random.next() - 2.0).collect();
        let acc: Vec<f64> = (0..3).map(|_| 4.0 * random.next() - 2.0).collect();
        let mut values = model.parameter_values();
        for (i, q) in form.free_coordinates.iter().enumerate() {
            values.push((*q, phi[i]));
            values.push((q.derivative(), rate[i]));
            values.push((q.derivative().derivative(), acc[i]));
        }
        let eval = |e: &Expr| {
            e.eval(&|x: Symbol| values.iter().find(|(v, _)| *v == x).map(|(_, y)| *y))
                .unwrap_or_else(|err| panic!("{e}: {err:?}"))
        };
        // hand M
        let mut hand_m = [[0.0; 3]; 3];
        hand_m[0][0] = s * l[0] * l[0];
        for k in 1..3 {
            hand_m[0][k] = m[k] * l[0] * l[k] * (phi[0] - phi[k]).cos();
            hand_m[k][0] = hand_m[0][k];
            hand_m[k][k] = m[k] * l[k] * l[k];
        }
        for (j, (row, hand_row)) in form.mass_matrix.iter().zip(&hand_m).enumerate() {
            for (k, (entry, hand)) in row.iter().zip(hand_row).enumerate() {
                close(eval(entry), *hand, &format!("M_{}{}", j + 1, k + 1));
            }
        }
        // hand f
        let mut hand_f = [0.0; 3];
        hand_f[0] = -s * g * l[0] * phi[0].sin();
        for k in 1..3 {
            hand_f[0] -= m[k] * l[0] * l[k] * (phi[0] - phi[k]).sin() * rate[k] * rate[k];
            hand_f[k] = -m[k] * g * l[k] * phi[k].sin()
                - m[k] * l[k] * l[0] * (phi[k] - phi[0]).sin() * rate[0] * rate[0];
        }
        for (j, (f, hand)) in form.forcing.iter().zip(&hand_f).enumerate() {
            close(eval(f), *hand, &format!("f_{}", j + 1));
        }
        // hand tensions
        let along = |k: usize, j: usize| {
            l[k] * (acc[k] * (phi[k] - phi[j]).sin() + rate[k] * rate[k] * (phi[k] - phi[j]).cos())
        };
        let mut hand_t = [0.0; 3];
        hand_t[0] =
            s * (l[0] * rate[0] * rate[0] + g * phi[0].cos()) + m[1] * along(1, 0) + m[2] * along(2, 0);
        for k in 1..3 {
            hand_t[k] = m[k] * (l[k] * rate[k] * rate[k] + g * phi[k].cos()) + m[k] * along(0, k);
        }
        for (j, r) in form.reactions.iter().enumerate() {
            assert_eq!(r.name.to_string(), format!("T{}", j + 1));
            close(eval(&r.expr), hand_t[j], &r.name.to_string());
        }
        compared += 1;
    }
    assert_eq!(compared, 20);
}
