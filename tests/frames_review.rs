//! An independent review of the composition of frames (issue 18): the derived equations of a
//! particle measured in the innermost of two or three nested frames, checked against a numeric
//! oracle that does not use motus' kinematics.
//!
//! The oracle follows the transport theorem (5.102) written out,
//! `d/dt|_parent u = d/dt|_frame u + ω × u`, only through its consequence for the axes: the
//! columns `R_k(t)` of frame `k`'s axes on its parent's satisfy `R_k' = R_k [ω_k]×` (ω_k on the
//! frame's own axes), integrated here numerically by RK4 from `R_k(0) = R0_k`. A point at `x`
//! on the innermost axes is at `P_(k+1) = O_k(t) + R_k(t) P_k` in frame `k`'s parent, up to the
//! inertial `P_n` (the root's origin adds its acceleration `R_root a_O`, given on the root's own
//! axes). Along the path `x(s) = x + v (s - t) + a (s - t)^2/2`, with `a` the derived relative
//! acceleration at `(x, v, t)`, the inertial acceleration is `P_n''(t)` by a fourth-order
//! central difference, and Newton's law with each frame's dropped terms is
//!
//! `P_n'' = F/m + Σ_k Q_k (dropped terms of frame k)`, frame k's terms being
//! `[a_Ok] + [2 ω_k × v_k] + [ω_k × (ω_k × x_k)] + [ω_k' × x_k]` on its own axes, `x_k = P_k`,
//! `v_k = P_k'` (the rate of its components on k's axes: the velocity relative to k), `a_Ok`
//! the origin's acceleration (`O_k''` turned to k's axes for a frame within another), and
//! `Q_k = R_root ... R_k` its axes on the inertial ones.
//!
//! A wrong cross term (`Ω × ω` rate, `2Ω × (ω × x)`), a term on the wrong axes or a frame's
//! choice applied to another frame's terms makes the two sides differ at a random point.

use motus::expr::{Assumptions, Expr, Symbol};
use motus_model::{derive_model, parse_model};

mod common;
use common::{assert_equiv, p};

type V3 = [f64; 3];
/// `m[row][column]`; for an orientation the columns are the frame's axes on its parent's.
type M3 = [[f64; 3]; 3];

fn mv(m: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| (0..3).map(|j| m[i][j] * v[j]).sum())
}

fn mm(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn transpose(m: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

fn cross(a: &V3, b: &V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn add(a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| a[i] + b[i])
}

fn scale(c: f64, a: &V3) -> V3 {
    a.map(|x| c * x)
}

const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The rotation by `angle` about the unit vector `n` (Rodrigues), for the constant orientations.
fn rotation(n: V3, angle: f64) -> M3 {
    let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let n = scale(1.0 / norm, &n);
    let (c, s) = (angle.cos(), angle.sin());
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let delta = if i == j { 1.0 } else { 0.0 };
            let skew = [[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]];
            c * delta + s * skew[i][j] + (1.0 - c) * n[i] * n[j]
        })
    })
}

type Of = Box<dyn Fn(f64) -> V3>;

/// One frame of the oracle, written from the model's text by hand.
struct Level {
    /// `ω(t)` on the frame's own axes, relative to its parent.
    omega: Of,
    /// The axes at `t = 0` on the parent's.
    r0: M3,
    /// A frame within another: its origin's position on the parent's axes. The root: its
    /// origin's acceleration on its own axes.
    origin: Of,
    /// Kept: translation, Coriolis, centripetal, Euler.
    keep: [bool; 4],
}

/// `R(t)` from `R' = R [ω]×`, `R(0) = R0`, by RK4 in a fixed number of steps (so that the
/// result is a smooth function of `t`, which the finite differences need).
fn orientation(level: &Level, t: f64) -> M3 {
    const STEPS: usize = 800;
    let h = t / STEPS as f64;
    let rate = |r: &M3, s: f64| {
        let w = (level.omega)(s);
        mm(r, &[[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    };
    let combine = |r: &M3, k: &M3, c: f64| -> M3 {
        std::array::from_fn(|i| std::array::from_fn(|j| r[i][j] + c * k[i][j]))
    };
    let mut r = level.r0;
    for step in 0..STEPS {
        let s = step as f64 * h;
        let k1 = rate(&r, s);
        let k2 = rate(&combine(&r, &k1, h / 2.0), s + h / 2.0);
        let k3 = rate(&combine(&r, &k2, h / 2.0), s + h / 2.0);
        let k4 = rate(&combine(&r, &k3, h), s + h);
        r = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                r[i][j] + h / 6.0 * (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j])
            })
        });
    }
    r
}

/// The positions `P_0 ... P_n` of the point at `x` on the innermost axes at time `s`, and the
/// orientations `R_0 ... R_(n-1)` (the root's origin is left out of `P_n`).
fn positions(levels: &[Level], x: &V3, s: f64) -> (Vec<V3>, Vec<M3>) {
    let (mut p, mut rs) = (vec![*x], Vec::new());
    for (k, level) in levels.iter().enumerate() {
        let r = orientation(level, s);
        let mut next = mv(&r, p.last().expect("one"));
        if k + 1 < levels.len() {
            next = add(&next, &(level.origin)(s));
        }
        p.push(next);
        rs.push(r);
    }
    (p, rs)
}

const H: f64 = 1e-3;

/// `f'(t)` and `f''(t)` from `f` at `t - 2h, …, t + 2h` (fourth-order central differences).
fn differences(f: &[V3; 5]) -> (V3, V3) {
    let first = std::array::from_fn(|i| (f[0][i] - 8.0 * f[1][i] + 8.0 * f[3][i] - f[4][i]) / (12.0 * H));
    let second = std::array::from_fn(|i| {
        (-f[0][i] + 16.0 * f[1][i] - 30.0 * f[2][i] + 16.0 * f[3][i] - f[4][i]) / (12.0 * H * H)
    });
    (first, second)
}

fn sample(f: &dyn Fn(f64) -> V3, t: f64) -> [V3; 5] {
    std::array::from_fn(|i| f(t + (i as f64 - 2.0) * H))
}

/// A small deterministic generator of numbers in [-1, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The model: a particle of mass 2 measured in `inner`, pushed by `0.5*i_ROOT`, in `frames`.
fn model(frames: &str, inner: &str, root: &str) -> String {
    format!(
        "name = \"frames review\"\n[parameters]\nm = 2.0\n\n[coordinates]\nsystem = \"cartesian\"\n\
         frame = \"{inner}\"\n\n{frames}\n[forces]\npush = \"0.5*i_{root}\"\n"
    )
}

/// The derived equations of `text` against the oracle of `levels` (innermost first) at 50
/// random `(x, v, t)`: 150 compared components.
fn agrees_with_the_oracle(what: &str, text: &str, levels: &[Level]) {
    let model = parse_model("review.toml", text).unwrap_or_else(|e| panic!("{what}: {e}"));
    let eom = derive_model(&model).unwrap_or_else(|e| panic!("{what}: {e}"));
    let names = ["x", "y", "z"];
    let rhs: Vec<&Expr> = names
        .iter()
        .map(|q| &eom.equations.iter().find(|e| e.coordinate.name() == *q).expect("an equation").rhs)
        .collect();
    let n = levels.len();
    let mut rng = Random(5102);
    let mut compared = 0;
    for _ in 0..50 {
        let t = 1.0 + 0.9 * rng.next();
        let x: V3 = std::array::from_fn(|_| 2.0 * rng.next());
        let v: V3 = std::array::from_fn(|_| 2.0 * rng.next());
        let env = |s: Symbol| {
            let i = names.iter().position(|q| *q == s.name());
            match (i, s.order()) {
                (Some(i), 0) => Some(x[i]),
                (Some(i), 1) => Some(v[i]),
                (None, 0) if s.name() == "t" => Some(t),
                (None, 0) => model.parameter(s).map(|p| p.value),
                _ => None,
            }
        };
        let a: V3 = std::array::from_fn(|i| rhs[i].eval(&env).unwrap_or_else(|e| panic!("{what}: {e}")));
        let path = |s: f64| {
            let d = s - t;
            std::array::from_fn(|i| x[i] + v[i] * d + a[i] * d * d / 2.0)
        };
        let samples: Vec<(Vec<V3>, Vec<M3>)> = (0..5)
            .map(|i| positions(levels, &path(t + (i as f64 - 2.0) * H), t + (i as f64 - 2.0) * H))
            .collect();
        let at = |k: usize| -> [V3; 5] { std::array::from_fn(|i| samples[i].0[k]) };
        let (_, rs) = &samples[2];
        // Q_k: frame k's axes on the inertial ones
        let mut q = vec![IDENTITY; n + 1];
        for k in (0..n).rev() {
            q[k] = mm(&q[k + 1], &rs[k]);
        }
        let (_, inertial) = differences(&at(n));
        let root_origin = mv(&q[n - 1], &(levels[n - 1].origin)(t));
        let lhs = add(&inertial, &root_origin);
        let mut want = mv(&q[n - 1], &[0.25, 0.0, 0.0]);
        for (k, level) in levels.iter().enumerate() {
            let (x_k, (v_k, _)) = (samples[2].0[k], differences(&at(k)));
            let w = (level.omega)(t);
            let (w_rate, _) = differences(&sample(&*level.omega, t));
            let translation = if k + 1 < n {
                let (_, o2) = differences(&sample(&*level.origin, t));
                mv(&transpose(&rs[k]), &o2)
            } else {
                (level.origin)(t)
            };
            let terms = [
                translation,
                scale(2.0, &cross(&w, &v_k)),
                cross(&w, &cross(&w, &x_k)),
                cross(&w_rate, &x_k),
            ];
            for (term, kept) in terms.iter().zip(level.keep) {
                if !kept {
                    want = add(&want, &mv(&q[k], term));
                }
            }
        }
        for i in 0..3 {
            let scale = 1.0 + want[i].abs() + lhs[i].abs();
            assert!(
                (lhs[i] - want[i]).abs() < 1e-6 * scale,
                "{what}: component {i} at t = {t}, x = {x:?}, v = {v:?}: inertial {} vs forces and dropped terms {}",
                lhs[i],
                want[i]
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 150, "{what}");
}

const ALL: [bool; 4] = [true; 4];

#[test]
fn two_frames_a_root_with_a_turning_axis_and_an_accelerating_origin() {
    // the root turns about an axis that itself moves (ω has a t*j part) and its origin
    // accelerates on its own axes; it keeps only its Coriolis term. The disk within it is
    // tilted by 0.4 about the root's i, turns at 1.1 about its own k, and its origin moves at
    // 0.8*j on the root's axes.
    let frames = "[frames.earth]\nangular_velocity = \"0.3*(-cos(0.7)*i + sin(0.7)*k) + 0.2*t*j\"\n\
                  origin_acceleration = \"0.4*sin(t)*i + 0.3*t*k\"\nfictitious = [\"coriolis\"]\n\n\
                  [frames.disk]\nparent = \"earth\"\nangular_velocity = \"1.1*k\"\n\
                  orientation = { axis = \"i\", angle = \"0.4\" }\norigin_velocity = \"0.8*j\"\n";
    let levels = [
        Level {
            omega: Box::new(|_| [0.0, 0.0, 1.1]),
            r0: rotation([1.0, 0.0, 0.0], 0.4),
            origin: Box::new(|t| [0.0, 0.8 * t, 0.0]),
            keep: ALL,
        },
        Level {
            omega: Box::new(|t| [-0.3 * 0.7f64.cos(), 0.2 * t, 0.3 * 0.7f64.sin()]),
            r0: IDENTITY,
            origin: Box::new(|t| [0.4 * t.sin(), 0.0, 0.3 * t]),
            keep: [false, true, false, false],
        },
    ];
    agrees_with_the_oracle("two frames", &model(frames, "disk", "earth"), &levels);
}

#[test]
fn three_frames_each_with_its_own_choice() {
    // Earth (keeps Coriolis and Euler; none here: constant rate), a ship turning slowly about
    // its vertical while steaming on the Earth's axes (keeps centripetal and translation), a
    // turret on the ship tilted about j + k, turning about j + k off its axes, its origin
    // moving on the ship's axes (keeps all)
    let frames = "[frames.earth]\nangular_velocity = \"0.3*(-cos(0.7)*i + sin(0.7)*k)\"\n\
                  fictitious = [\"coriolis\", \"euler\"]\n\n\
                  [frames.ship]\nparent = \"earth\"\nangular_velocity = \"0.5*k\"\n\
                  origin_velocity = \"0.6*i - 0.2*k\"\nfictitious = [\"centripetal\", \"translation\"]\n\n\
                  [frames.turret]\nparent = \"ship\"\nangular_velocity = \"0.9*(j + k)\"\n\
                  orientation = { axis = \"i + 2*j\", angle = \"0.3\" }\norigin_velocity = \"0.3*j\"\n";
    let levels = [
        Level {
            omega: Box::new(|_| [0.0, 0.9, 0.9]),
            r0: rotation([1.0, 2.0, 0.0], 0.3),
            origin: Box::new(|t| [0.0, 0.3 * t, 0.0]),
            keep: ALL,
        },
        Level {
            omega: Box::new(|_| [0.0, 0.0, 0.5]),
            r0: IDENTITY,
            origin: Box::new(|t| [0.6 * t, 0.0, -0.2 * t]),
            keep: [true, false, true, false],
        },
        Level {
            omega: Box::new(|_| [-0.3 * 0.7f64.cos(), 0.0, 0.3 * 0.7f64.sin()]),
            r0: IDENTITY,
            origin: Box::new(|_| [0.0; 3]),
            keep: [false, true, false, true],
        },
    ];
    agrees_with_the_oracle("three frames", &model(frames, "turret", "earth"), &levels);
}

#[test]
fn a_centrifuge_spun_up_with_an_accelerating_origin_within_the_earth() {
    // the inner frame's rate grows (its Euler term and, through the Earth's Coriolis term on
    // its transport, the cross terms), its origin accelerates on the Earth's axes: velocity
    // (0.1*t^2, 0, 0.4) plus the integral of (0.3, 0.2*t, 0), so the position
    // (0.1*t^3/3 + 0.15*t^2, 0.2*t^3/6, 0.4*t)
    let frames = "[frames.earth]\nangular_velocity = \"0.3*(-cos(0.7)*i + sin(0.7)*k)\"\n\
                  fictitious = [\"coriolis\"]\n\n\
                  [frames.centrifuge]\nparent = \"earth\"\nangular_velocity = \"(0.5 + 0.7*t)*k\"\n\
                  origin_velocity = \"0.1*t^2*i + 0.4*k\"\norigin_acceleration = \"0.3*i + 0.2*t*j\"\n";
    let levels = [
        Level {
            omega: Box::new(|t| [0.0, 0.0, 0.5 + 0.7 * t]),
            r0: IDENTITY,
            origin: Box::new(|t| [0.1 * t.powi(3) / 3.0 + 0.15 * t * t, 0.2 * t.powi(3) / 6.0, 0.4 * t]),
            keep: ALL,
        },
        Level {
            omega: Box::new(|_| [-0.3 * 0.7f64.cos(), 0.0, 0.3 * 0.7f64.sin()]),
            r0: IDENTITY,
            origin: Box::new(|_| [0.0; 3]),
            keep: [false, true, false, false],
        },
    ];
    agrees_with_the_oracle("spun-up centrifuge", &model(frames, "centrifuge", "earth"), &levels);
}

#[test]
fn three_frames_with_varying_rates_off_the_axes() {
    // a root whose axis moves; a middle frame turning at a growing rate about i + 2*j (off its
    // axes), tilted at t = 0, keeping its Euler and Coriolis terms only; an inner frame spun
    // up as t^2 about its k, its origin accelerating on the middle frame's axes
    let frames = "[frames.earth]\nangular_velocity = \"0.3*k + 0.1*t*i\"\n\
                  origin_acceleration = \"0.2*cos(t)*j\"\nfictitious = [\"centripetal\", \"translation\"]\n\n\
                  [frames.arm]\nparent = \"earth\"\nangular_velocity = \"0.4*t*(i + 2*j)\"\n\
                  orientation = { axis = \"k\", angle = \"0.5\" }\norigin_velocity = \"0.2*i\"\n\
                  fictitious = [\"euler\", \"coriolis\"]\n\n\
                  [frames.hand]\nparent = \"arm\"\nangular_velocity = \"(1 + 0.5*t^2)*k\"\n\
                  origin_acceleration = \"0.5*j - 0.3*t*k\"\n";
    let levels = [
        Level {
            omega: Box::new(|t| [0.0, 0.0, 1.0 + 0.5 * t * t]),
            r0: IDENTITY,
            origin: Box::new(|t| [0.0, 0.25 * t * t, -0.05 * t.powi(3)]),
            keep: ALL,
        },
        Level {
            omega: Box::new(|t| [0.4 * t, 0.8 * t, 0.0]),
            r0: rotation([0.0, 0.0, 1.0], 0.5),
            origin: Box::new(|t| [0.2 * t, 0.0, 0.0]),
            keep: [false, true, false, true],
        },
        Level {
            omega: Box::new(|t| [0.1 * t, 0.0, 0.3]),
            r0: IDENTITY,
            origin: Box::new(|t| [0.0, 0.2 * t.cos(), 0.0]),
            keep: [true, false, true, false],
        },
    ];
    agrees_with_the_oracle("three varying frames", &model(frames, "hand", "earth"), &levels);
}

/// The centrifuge on the Earth (examples/centrifuge-on-earth.toml) spun up from `w0` at the
/// constant angular acceleration `alpha`, by hand. Its rate is `w = w0 + alpha*t` and it has
/// turned by `theta = w0*t + alpha*t^2/2` about the Earth's `k`, so the Earth's (6.107)
/// `Omega*(-cos(lambda)*I + sin(lambda)*K)` is on its axes `(A, B, C)` =
/// `(-Omega*cos(lambda)*cos(theta), Omega*cos(lambda)*sin(theta), Omega*sin(lambda))`. The
/// centrifuge keeps all its terms, now with the Euler term `alpha*k x x = (-alpha*y, alpha*x, 0)`;
/// the Earth its Coriolis term on the velocity relative to the Earth,
/// `u = v + w*k x x = (x' - w*y, y' + w*x, z')`:
/// `a_rel + 2*w*k x v + w*k x (w*k x x) + alpha*k x x + 2*(A, B, C) x u = -g*k`.
#[test]
fn a_centrifuge_spun_up_at_a_constant_angular_acceleration_is_the_hand_derivation() {
    let text = "name = \"spun-up centrifuge on the Earth\"\n\
                [parameters]\nm = 0.2\ng = 9.81\nOmega = 7.292e-5\nlambda = { value = 0.7854, positive = false }\n\
                w0 = 0.5\nalpha = 0.3\n\n\
                [coordinates]\nsystem = \"cartesian\"\nframe = \"centrifuge\"\n\n\
                [frames.earth]\nangular_velocity = \"Omega*(-cos(lambda)*i + sin(lambda)*k)\"\nfictitious = [\"coriolis\"]\n\n\
                [frames.centrifuge]\nparent = \"earth\"\nangular_velocity = \"(w0 + alpha*t)*k\"\n\n\
                [forces]\nweight = \"-m*g*k_earth\"\n";
    let model = parse_model("spin-up.toml", text).expect("reads");
    let eom = derive_model(&model).expect("derives");
    let (w, theta) = ("(w0 + alpha*t)", "(w0*t + alpha*t^2/2)");
    let a = format!("(-Omega*cos(lambda)*cos({theta}))");
    let b = format!("(Omega*cos(lambda)*sin({theta}))");
    let c = "(Omega*sin(lambda))";
    let (ux, uy, uz) = (format!("(x' - {w}*y)"), format!("(y' + {w}*x)"), "z'");
    let hand = [
        format!("2*{w}*y' + {w}^2*x + alpha*y - 2*({b}*{uz} - {c}*{uy})"),
        format!("-2*{w}*x' + {w}^2*y - alpha*x - 2*({c}*{ux} - {a}*{uz})"),
        format!("-g - 2*({a}*{uy} - {b}*{ux})"),
    ];
    let positive = Assumptions::positive(["m", "g", "Omega", "w0", "alpha"].map(Symbol::new));
    for (q, want) in ["x", "y", "z"].iter().zip(hand) {
        let got = &eom.equations.iter().find(|e| e.coordinate.name() == *q).expect("an equation").rhs;
        assert_equiv(got, &p(&want), &positive, &format!("{q}''"));
    }
}

#[test]
fn a_rate_whose_common_factor_is_not_written_out() {
    // (0.2 + 0.4*t)*(i + 2*j) written component by component: the axis i + 2*j is found by
    // the ratio of the components
    let frames = "[frames.earth]\nangular_velocity = \"0.3*(-cos(0.7)*i + sin(0.7)*k)\"\n\n\
                  [frames.arm]\nparent = \"earth\"\nangular_velocity = \"(0.2 + 0.4*t)*i + (0.4 + 0.8*t)*j\"\n\
                  fictitious = [\"euler\", \"centripetal\"]\n";
    let levels = [
        Level {
            omega: Box::new(|t| [0.2 + 0.4 * t, 0.4 + 0.8 * t, 0.0]),
            r0: IDENTITY,
            origin: Box::new(|_| [0.0; 3]),
            keep: [true, false, true, true],
        },
        Level {
            omega: Box::new(|_| [-0.3 * 0.7f64.cos(), 0.0, 0.3 * 0.7f64.sin()]),
            r0: IDENTITY,
            origin: Box::new(|_| [0.0; 3]),
            keep: ALL,
        },
    ];
    agrees_with_the_oracle("common factor by the ratio", &model(frames, "arm", "earth"), &levels);
}
