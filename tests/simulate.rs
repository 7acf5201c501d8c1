//! `motus simulate` against the closed forms of the chapter (`reference/particle-dynamics-chapter6.md` of the brief).
//!
//! Every accuracy test solves a bundled model at `rtol = 1e-10` (DOP853, the default) and
//! compares every output row with the closed form, evaluated in f64 in a form without
//! cancellation (`expm1`, `u - sin(u)` by its series, ...). The error of a row is
//!
//! ```text
//! |numerical - closed form| / max(|closed form|, scale)
//! ```
//!
//! and must be at most 1e-8 everywhere. With `scale = 0` that is the relative error. A
//! quantity whose closed form crosses zero (an oscillation, a reaction that changes sign, the
//! height of a projectile at impact) has no relative error near the crossing, so it gets the
//! size of its oscillation or of its initial value as `scale`: the error is then the absolute
//! error relative to the solution's scale. Quantities that start at exactly zero (the state at
//! `t = 0` of a fall from rest) are compared relatively from the first row after it; at
//! `t = 0` the solver's row is the initial value itself, so there the error is 0.
//!
//! `atol` is the default 1e-12 where every quantity compared relatively is large against
//! `1e-12/rtol` = 0.01 of its unit for most of the run, or where the scale above covers it. It
//! is smaller where the assertion is relative on values far below that: the free oscillator
//! (the critically damped `z` decays to 4e-9 by t = 10) runs at 1e-22, free fall relative to the
//! Earth (deflections of 1e-15 m in the first rows, 3e-6 m at the end) at 1e-30, that is, pure
//! relative control.
//!
//! Misprints of the chapter are noted where the closed form is written.
//!
//! The cases and helpers are in tests/simulate_cases/; the command line's tests in
//! tests/simulate_cli.rs.

mod common;
mod simulate_cases;

use common::solver_counts;
use motus::cli::simulate::{Settings, Trajectory, csv};
use motus::model::Model;
use simulate_cases::*;

// ----------------------------------------------------------------------------------------
// accuracy

/// (6.34b), (6.34c). The chapter prints the exponent of (6.34b) as `e^{-vt}`: the symbol
/// `v` there is a misprint of `nu` (as (6.34c) and the text around it have).
#[test]
fn falling_body_stokes_6_34b_c() {
    let case = falling_stokes();
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let nu = get(m, "c") / get(m, "m");
    let v_inf = get(m, "g") / nu;
    // 1 - e^{-nu t} = -expm1(-nu t)
    check(&tr, "(6.34b)", "x'", 0.0, |t| v_inf * -(-nu * t).exp_m1());
    check(&tr, "(6.34c)", "x", 0.0, |t| v_inf / nu * (nu * t + (-nu * t).exp_m1()));
}

/// (6.37a)-(6.37c), the stop time at the root of (6.37c) = 0 and the last row at it.
/// The chapter prints `nu` as `v` in (6.37b), (6.37c) (a misprint of the symbol: `v` is no
/// quantity of the example; (6.36), (6.37a) have `nu`).
#[test]
fn projectile_stokes_6_37_and_the_stop_at_impact() {
    let case = projectile_stokes();
    let m = &case.0;
    let tr = run(&case);
    let (g, nu) = (get(m, "g"), get(m, "c") / get(m, "m"));
    let (vx0, vy0) = (get(m, "x'"), get(m, "y'"));
    let e = |t: f64| (-nu * t).exp();
    let one_minus_e = |t: f64| -(-nu * t).exp_m1();
    let x = |t: f64| vx0 / nu * one_minus_e(t);
    let y = |t: f64| -g / nu * t + (vy0 + g / nu) / nu * one_minus_e(t);
    let dy = |t: f64| -g / nu + (vy0 + g / nu) * e(t);
    // y and y' cross zero: the scale of y is the height reached in vacuum, that of y' is v0 sin(beta)
    let height = vy0 * vy0 / (2.0 * g);
    check(&tr, "(6.37a)", "x'", 0.0, |t| vx0 * e(t));
    check(&tr, "(6.37a)", "y'", vy0, dy);
    check(&tr, "(6.37b)", "x", 0.0, x);
    check(&tr, "(6.37c)", "y", height, y);

    // the stop: the root of (6.37c) = 0 after t = 0, from the time of flight in vacuum
    let root = newton(y, dy, 2.0 * vy0 / g);
    assert!(y(root).abs() < 1e-12 * height && root > 1.0, "root {root}");
    let (t_stop, condition) = tr.stop.clone().expect("the projectile lands");
    assert_eq!(condition, "y < 0");
    let miss = (t_stop - root).abs() / root;
    eprintln!("(6.37c) = 0: root {root:?}, stop {t_stop:?}, relative difference {miss:.2e}");
    assert!(miss <= 1e-10, "stop at {t_stop:?}, root of (6.37c) at {root:?}");
    assert!(t_stop < tr.settings.t_end);

    // the last CSV row is the state at the stop time (and reads back to the same numbers)
    let text = csv(&tr);
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(&last, tr.rows.last().unwrap());
    assert_eq!(last[0], t_stop);
    assert!((last[1] - x(t_stop)).abs() <= TOL * x(t_stop), "x at impact {}", last[1]);
    assert!((last[2] - vx0 * e(t_stop)).abs() <= TOL * vx0 * e(t_stop), "x' at impact {}", last[2]);
    assert!(last[3].abs() <= TOL * height, "y at impact {}", last[3]);
    assert!((last[4] - dy(t_stop)).abs() <= TOL * dy(t_stop).abs(), "y' at impact {}", last[4]);
    // every row before it is above the ground, on the grid
    let before = &tr.rows[..tr.rows.len() - 1];
    assert!(before.iter().all(|r| r[3] >= 0.0));
    assert_eq!(before.last().unwrap()[0], 0.05 * (before.len() - 1) as f64);
}

/// (6.75i): x = a + (v/omega) cos(omega t), y = (v/omega) sin(omega t), z = A t^2, with
/// omega = c B = q B/m, a = R - v/omega, 2A = c E - g, from x(0) = R i, x'(0) = v j.
#[test]
fn charged_particle_6_75i() {
    let case = charged_particle();
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let c = get(m, "q") / get(m, "m");
    let omega = c * get(m, "B");
    let (r, v) = (get(m, "R"), get(m, "v"));
    let rho = v / omega;
    let a = r - rho;
    let big_a = (c * get(m, "E") - get(m, "g")) / 2.0;
    assert!(a != 0.0 && big_a > 0.0);
    // x, y and their rates oscillate through zero: scaled by the circle (|a| + rho) and v
    check(&tr, "(6.75i)", "x", a.abs() + rho, |t| a + rho * (omega * t).cos());
    check(&tr, "(6.75i)", "y", rho, |t| rho * (omega * t).sin());
    check(&tr, "(6.75i)", "z", 0.0, |t| big_a * t * t);
    check(&tr, "(6.75i)'", "x'", v, |t| -v * (omega * t).sin());
    check(&tr, "(6.75i)'", "y'", v, |t| v * (omega * t).cos());
    check(&tr, "(6.75i)'", "z'", 0.0, |t| 2.0 * big_a * t);
}

/// (6.76e) and the slot's reaction (6.76g), R = W of (6.76c).
/// The chapter's (6.76g), N = -m omega^2 (1 - 2 sinh(omega t)) j, drops the factor `a`
/// (N = m (a omega^2 - 2 omega x') with x' = a omega sinh(omega t) from (6.76e) gives
/// m a omega^2 (1 - 2 sinh(omega t))): the test uses the corrected form.
#[test]
fn slider_in_rotating_slot_6_76e_g() {
    let case = slider_rotating();
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let (a, w, mass) = (get(m, "a"), get(m, "omega"), get(m, "m"));
    check(&tr, "(6.76e)", "x", 0.0, |t| a * (w * t).cosh());
    check(&tr, "(6.76e)", "x'", 0.0, |t| a * w * (w * t).sinh());
    // N changes sign at omega t* = asinh(1/2): scaled by its initial value m a omega^2
    check(&tr, "(6.76g) corrected", "N", mass * a * w * w, |t| {
        mass * a * w * w * (1.0 - 2.0 * (w * t).sinh())
    });
    check(&tr, "(6.76c)", "R", 0.0, |_| get(m, "W"));
}

fn slider_spring_case(omega: f64) {
    let case = slider_spring(omega);
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let (a, mass, w) = (get(m, "a"), get(m, "m"), get(m, "omega"));
    let p = (get(m, "k_s") / mass).sqrt();
    let eta2 = (w / p).powi(2);
    type F = Box<dyn Fn(f64) -> f64>;
    let (label, x, dx, x_scale): (&str, F, F, f64) = if eta2 < 1.0 {
        // case (i): z = x - x_E oscillates with Omega = p sqrt(1 - eta^2)
        let big_omega = p * (1.0 - eta2).sqrt();
        let amp = a * eta2 / (1.0 - eta2);
        (
            "(6.77j) eta < 1",
            Box::new(move |t| a / (1.0 - eta2) * (1.0 - eta2 * (big_omega * t).cos())),
            Box::new(move |t| amp * big_omega * (big_omega * t).sin()),
            amp * big_omega,
        )
    } else if eta2 == 1.0 {
        (
            "(6.77k) eta = 1",
            Box::new(move |t| 0.5 * a * p * p * t * t + a),
            Box::new(move |t| a * p * p * t),
            0.0,
        )
    } else {
        // case (iii): q = p sqrt(eta^2 - 1)
        let q = p * (eta2 - 1.0).sqrt();
        (
            "(6.77m) eta > 1",
            Box::new(move |t| a / (eta2 - 1.0) * (eta2 * (q * t).cosh() - 1.0)),
            Box::new(move |t| a * eta2 / (eta2 - 1.0) * q * (q * t).sinh()),
            0.0,
        )
    };
    // x > 0 throughout: relative; x' oscillates through zero when eta < 1 (scale: its amplitude)
    check(&tr, label, "x", 0.0, &x);
    check(&tr, label, "x'", x_scale, &dx);
    // (6.77c), N = m (a omega^2 - 2 omega x'): changes sign, scaled by m a omega^2
    let n0 = mass * a * w * w;
    check(&tr, &format!("{label} (6.77c)"), "N", n0, |t| mass * (a * w * w - 2.0 * w * dx(t)));
    check(&tr, &format!("{label} R = W"), "R", 0.0, |_| get(m, "W"));
}

/// (6.77j): the controlled slider for eta = omega/p = 0.5.
#[test]
fn slider_with_spring_6_77j_eta_below_1() {
    slider_spring_case(5.0);
}

/// (6.77k): eta = 1, the critical rate of the table.
#[test]
fn slider_with_spring_6_77k_eta_1() {
    slider_spring_case(10.0);
}

/// (6.77m): eta = 2.
#[test]
fn slider_with_spring_6_77m_eta_above_1() {
    slider_spring_case(20.0);
}

/// (6.86f), (6.86l), (6.86n): z(t) for the free (F0 = 0, so x_E = 0 and z = x) damped
/// oscillator, p = 2/s, with A, B from z(0) = z0, z'(0) = v0 (the chapter leaves them to
/// the initial data). The chapter prints `nu` as `v` in (6.86k), (6.86l) (`e^{-vt}`,
/// `sqrt(v^2 - p^2)`): a misprint of the symbol.
#[test]
fn damped_free_vibrations_6_86f_l_n() {
    for (c, max_step, label) in [
        (0.4, None, "(6.86f) zeta = 0.1"),
        (4.0, None, "(6.86n) zeta = 1"),
        (5.0, None, "(6.86l) zeta = 1.25"),
        (10.0, Some(0.25), "(6.86l) zeta = 2.5, max_step 0.25"),
    ] {
        let case = damped_free(c, max_step);
        let m = &case.0;
        let tr = run(&case);
        assert_grid(&tr, 200);
        let mass = get(m, "m");
        let (p, nu) = ((get(m, "k_s") / mass).sqrt(), get(m, "c") / (2.0 * mass));
        let (z0, v0) = (get(m, "x"), get(m, "x'"));
        type F = Box<dyn Fn(f64) -> f64>;
        let (z, dz, z_scale, v_scale): (F, F, f64, f64) = if nu < p {
            // lightly damped: oscillates through zero, scaled by z0 and p z0
            let w = (p * p - nu * nu).sqrt(); // (6.86e)
            let (a, b) = (z0, (v0 + nu * z0) / w);
            (
                Box::new(move |t| (-nu * t).exp() * (a * (w * t).cos() + b * (w * t).sin())),
                Box::new(move |t| {
                    (-nu * t).exp() * ((b * w - nu * a) * (w * t).cos() - (a * w + nu * b) * (w * t).sin())
                }),
                z0.abs(),
                p * z0.abs(),
            )
        } else if nu == p {
            let (a, b) = (z0, v0 + nu * z0);
            (
                Box::new(move |t| (a + b * t) * (-nu * t).exp()),
                Box::new(move |t| (b - nu * (a + b * t)) * (-nu * t).exp()),
                0.0,
                0.0,
            )
        } else {
            let q = (nu * nu - p * p).sqrt(); // (6.86k)
            let a = (v0 + (q + nu) * z0) / (2.0 * q);
            let b = z0 - a;
            (
                Box::new(move |t| a * ((q - nu) * t).exp() + b * (-(q + nu) * t).exp()),
                // the rate in the hyperbolic form the chapter mentions, exactly v0 at t = 0
                Box::new(move |t| {
                    (-nu * t).exp() * (v0 * (q * t).cosh() - (p * p * z0 + nu * v0) / q * (q * t).sinh())
                }),
                0.0,
                0.0,
            )
        };
        check(&tr, label, "x", z_scale, &z);
        check(&tr, label, "x'", v_scale, &dz);
        check(&tr, &format!("{label} N = m g"), "N", 0.0, |_| mass * get(m, "g"));
    }
}

/// (6.86m): the heavily damped load pushed through its equilibrium crosses it once, at
/// t_o = log(-B/A)/(2q); `stop_when = "x < 0"` stops there.
#[test]
fn heavily_damped_crossing_time_6_86m() {
    let case = damped_crossing();
    let m = &case.0;
    let tr = run(&case);
    let mass = get(m, "m");
    let (p, nu) = ((get(m, "k_s") / mass).sqrt(), get(m, "c") / (2.0 * mass));
    let (z0, v0) = (get(m, "x"), get(m, "x'"));
    let q = (nu * nu - p * p).sqrt();
    let a = (v0 + (q + nu) * z0) / (2.0 * q);
    let b = z0 - a;
    assert!(a < 0.0 && b > 0.0, "a crossing needs -B/A > 1: A = {a}, B = {b}");
    let t_o = (-b / a).ln() / (2.0 * q);
    let (t_stop, condition) = tr.stop.clone().expect("crosses");
    assert_eq!(condition, "x < 0");
    let miss = (t_stop - t_o).abs() / t_o;
    eprintln!("(6.86m): t_o {t_o:?}, stop {t_stop:?}, relative difference {miss:.2e}");
    assert!(miss <= 1e-10, "stop {t_stop:?}, (6.86m) {t_o:?}");
    check(&tr, "(6.86l) to the crossing", "x", z0, |t| {
        (-nu * t).exp() * (a * (q * t).exp() + b * (-q * t).exp())
    });
}

/// (6.92c): the undamped load driven by F0 sin(Omega t) ((6.87), (6.91)), xi = 0.75, from
/// x(0) = x0, x'(0) = v0; with the damping c = 0.4, (6.90c) with (6.90a) and the transient of
/// (6.86f) (A, B from the initial data); and at resonance, Omega = p, the chapter's x*(t)
/// of §6.12.1.1 (unnumbered).
#[test]
fn forced_vibrations_6_92c_6_90c_and_resonance() {
    // undamped
    let case = forced(0.0, 1.5);
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let mass = get(m, "m");
    let (p, big_omega, f0) = ((get(m, "k_s") / mass).sqrt(), get(m, "Omega"), get(m, "F0"));
    let (x0, v0) = (get(m, "x"), get(m, "x'"));
    let x_s = f0 / get(m, "k_s"); // (6.90b)
    let xi = big_omega / p;
    let h = x_s / (1.0 - xi * xi); // (6.92b)
    let scale = x0.abs() + v0.abs() / p + h.abs() * (1.0 + xi);
    check(&tr, "(6.92c)", "x", scale, |t| {
        x0 * (p * t).cos() + v0 / p * (p * t).sin() + h * ((big_omega * t).sin() - xi * (p * t).sin())
    });
    check(&tr, "(6.92c)'", "x'", scale * p.max(big_omega), |t| {
        -x0 * p * (p * t).sin() + v0 * (p * t).cos() + h * big_omega * ((big_omega * t).cos() - (p * t).cos())
    });

    // damped, zeta = 0.1: (6.90c)
    let case = forced(0.4, 1.5);
    let m = &case.0;
    let tr = run(&case);
    let nu = get(m, "c") / (2.0 * mass);
    let zeta = nu / p;
    let d = (1.0 - xi * xi).powi(2) + (2.0 * xi * zeta).powi(2);
    let (c1, c2) = (x_s * (1.0 - xi * xi) / d, -2.0 * x_s * xi * zeta / d); // (6.90a)
    let w = p * (1.0 - zeta * zeta).sqrt(); // (6.86e)
    let a = x0 - c2;
    let b = (v0 + nu * a - c1 * big_omega) / w;
    let scale = a.abs() + b.abs() + c1.abs() + c2.abs();
    check(&tr, "(6.90c) zeta = 0.1", "x", scale, |t| {
        (-nu * t).exp() * (a * (w * t).cos() + b * (w * t).sin())
            + c1 * (big_omega * t).sin()
            + c2 * (big_omega * t).cos()
    });
    check(&tr, "(6.90c)' zeta = 0.1", "x'", scale * p.max(big_omega), |t| {
        (-nu * t).exp() * ((b * w - nu * a) * (w * t).cos() - (a * w + nu * b) * (w * t).sin())
            + big_omega * (c1 * (big_omega * t).cos() - c2 * (big_omega * t).sin())
    });

    // resonance: x* = (x0 - K t) cos(p t) + (v0 + K) sin(p t)/p, K = F0/(2 m p)
    let case = forced(0.0, p);
    let tr = run(&case);
    let k = f0 / (2.0 * mass * p);
    let scale = x0.abs() + k * tr.settings.t_end + (v0.abs() + k) / p;
    check(&tr, "x* at resonance", "x", scale, |t| {
        (x0 - k * t) * (p * t).cos() + (v0 + k) / p * (p * t).sin()
    });
    check(&tr, "x*' at resonance", "x'", scale * p, |t| {
        -k * (p * t).cos() - p * (x0 - k * t) * (p * t).sin() + (v0 + k) * (p * t).cos()
    });
}

fn earth_fall_case(omega: f64, t_end: f64) {
    let case = earth_fall(omega, t_end);
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let (g, l, o) = (get(m, "g"), get(m, "lambda"), get(m, "Omega"));
    assert_eq!(o, omega);
    // 2 O^2 t^2 - 1 + cos(2 O t) = 2 (u - sin u)(u + sin u), u = O t: no cancellation
    let bracket = |t: f64| {
        let u = o * t;
        2.0 * u_minus_sin(u) * (u + u.sin())
    };
    let y = |t: f64| g * l.cos() / (4.0 * o * o) * u_minus_sin(2.0 * o * t);
    let label = format!("(6.112g-i) Omega = {omega}");
    // all start at 0 and keep their sign: relative (atol = 1e-30)
    check(&tr, &label, "x", 0.0, |t| g * (2.0 * l).sin() / (8.0 * o * o) * bracket(t));
    check(&tr, &label, "y", 0.0, y);
    check(&tr, &label, "z", 0.0, |t| -g * t * t / 2.0 + g * l.cos().powi(2) / (4.0 * o * o) * bracket(t));
    // the rates (6.112a)-(6.112c), with y of (6.112f)
    check(&tr, &label, "x'", 0.0, |t| 2.0 * o * y(t) * l.sin());
    check(&tr, &label, "y'", 0.0, |t| g * l.cos() / o * (o * t).sin().powi(2));
    check(&tr, &label, "z'", 0.0, |t| -g * t + 2.0 * o * y(t) * l.cos());
}

/// (6.112g)-(6.112i), from rest at the origin with (Q, R, S) = 0, at the Earth's rate over a
/// fall of 123 m (deflections 3 micrometres south, 2 cm east).
#[test]
fn free_fall_relative_to_the_earth_6_112g_i() {
    earth_fall_case(7.292e-5, 5.0);
}

/// The same at Omega = 0.1 rad/s over 20 s (2 Omega t up to 4 rad), where the trigonometric
/// terms of (6.112g)-(6.112i) are not small.
#[test]
fn free_fall_relative_to_a_fast_earth_6_112g_i() {
    earth_fall_case(0.1, 20.0);
}

fn foucault_case(omega_earth: f64, t_end: f64, dt: f64) -> Trajectory {
    let case = foucault_small(omega_earth, t_end, dt);
    let m = &case.0;
    let tr = run(&case);
    let (g, l, lambda, mass) = (get(m, "g"), get(m, "l"), get(m, "lambda"), get(m, "m"));
    let x0 = get(m, "x");
    assert_eq!((get(m, "y"), get(m, "x'"), get(m, "y'")), (0.0, 0.0, 0.0), "released from rest at (x0, 0)");
    let p = (g / l).sqrt(); // (6.113f)
    let w = omega_earth * lambda.sin();
    let ws = (w * w + p * p).sqrt(); // omega* of (6.113j)
    let label = format!("(6.113o) Omega = {omega_earth}");
    let (sc, cs) = (|t: f64| (ws * t).sin(), |t: f64| (ws * t).cos());
    // x, y and the rates oscillate through zero: scaled by x0 and by x0 p^2/omega*
    check(&tr, &label, "x", x0, |t| x0 * (cs(t) * (w * t).cos() + w / ws * sc(t) * (w * t).sin()));
    check(&tr, &label, "y", x0, |t| x0 * (-cs(t) * (w * t).sin() + w / ws * sc(t) * (w * t).cos()));
    // the rates of (6.113o), simplified with omega*^2 - omega^2 = p^2
    let v = x0 * p * p / ws;
    check(&tr, &label, "x'", v, |t| -v * sc(t) * (w * t).cos());
    check(&tr, &label, "y'", v, |t| v * sc(t) * (w * t).sin());
    // (6.113d) with y' from (6.113o)
    check(&tr, &format!("{label} (6.113d)"), "T", 0.0, |t| {
        mass * (g - 2.0 * omega_earth * v * sc(t) * (w * t).sin() * lambda.cos())
    });
    tr
}

/// (6.113o) on the small-amplitude equations (6.113e), which examples/foucault-small.toml
/// states exactly (z = 0, the horizontal pull -m g (x i + y j)/l, the vertical part of the
/// tension as the unknown T; its derivation is (6.113d), (6.113e) term for term). The full
/// spherical model examples/foucault.toml agrees with them only to O((x0/l)^2) and is not
/// compared here. At Paris (lambda = 0.8527) over 20 minutes (about 73 swings; the plane
/// turns by omega t = 3.8 degrees). The error grows with the number of swings (a phase
/// error): 1.1e-8 after one hour, so the test stops at 20 minutes.
#[test]
fn foucault_small_amplitude_6_113o() {
    let tr = foucault_case(7.292e-5, 1200.0, 5.0);
    assert_eq!(tr.rows.len(), 241);
}

/// The same with a fast rotation (Omega = 0.1 rad/s, omega/p = 0.2): the Coriolis coupling of
/// (6.113e) is strong, 200 s is about 12 swings and the plane turns by 2.4 turns.
#[test]
fn foucault_small_amplitude_fast_rotation_6_113o() {
    let tr = foucault_case(0.1, 200.0, 0.5);
    assert_eq!(tr.rows.len(), 401);
}

/// (6.25a), (6.25b).
#[test]
fn relativistic_constant_force_6_25a_b() {
    let case = relativistic();
    let m = &case.0;
    let tr = run(&case);
    assert_grid(&tr, 200);
    let c = get(m, "c");
    let k = get(m, "F0") / (get(m, "m0") * c);
    let root = |t: f64| (1.0 + (k * t).powi(2)).sqrt();
    check(&tr, "(6.25a)", "x'", 0.0, |t| c * k * t / root(t));
    // sqrt(1 + u^2) - 1 = u^2/(sqrt(1 + u^2) + 1)
    check(&tr, "(6.25b)", "x", 0.0, |t| c / k * (k * t).powi(2) / (root(t) + 1.0));
    // v < c always
    assert!(tr.rows.iter().all(|r| r[2] < c));
}

// ----------------------------------------------------------------------------------------
// solver statistics

/// The cost of each accuracy run: accepted steps, rejected attempts and right-hand side
/// evaluations of DOP853 at rtol = 1e-10 (deterministic: no clocks, threads or randomness).
/// The snapshot shows the figures; `dop853_count_invariants` (tests/common/solver_counts.rs)
/// checks them against the evaluation-count formula and SciPy's counts.
#[test]
fn solver_statistics() {
    let cases: Vec<(&str, (Model, Settings))> = vec![
        ("falling-stokes (6.34)", falling_stokes()),
        ("projectile-stokes (6.37), to impact", projectile_stokes()),
        ("charged-particle (6.75i)", charged_particle()),
        ("slider-rotating (6.76e)", slider_rotating()),
        ("slider-spring eta = 0.5 (6.77j)", slider_spring(5.0)),
        ("slider-spring eta = 1 (6.77k)", slider_spring(10.0)),
        ("slider-spring eta = 2 (6.77m)", slider_spring(20.0)),
        ("damped zeta = 0.1 (6.86f)", damped_free(0.4, None)),
        ("damped zeta = 1 (6.86n)", damped_free(4.0, None)),
        ("damped zeta = 1.25 (6.86l)", damped_free(5.0, None)),
        ("damped zeta = 2.5 (6.86l), max_step", damped_free(10.0, Some(0.25))),
        ("damped crossing (6.86m)", damped_crossing()),
        ("forced undamped (6.92c)", forced(0.0, 1.5)),
        ("forced zeta = 0.1 (6.90c)", forced(0.4, 1.5)),
        ("forced at resonance", forced(0.0, 2.0)),
        ("earth-relative (6.112g-i)", earth_fall(7.292e-5, 5.0)),
        ("earth-relative Omega = 0.1", earth_fall(0.1, 20.0)),
        ("foucault-small (6.113o), 20 min", foucault_small(7.292e-5, 1200.0, 5.0)),
        ("foucault-small Omega = 0.1", foucault_small(0.1, 200.0, 0.5)),
        ("relativistic (6.25)", relativistic()),
    ];
    let scipy = solver_counts::scipy_counts(RTOL);
    assert_eq!(scipy.len(), cases.len(), "{}: one record per case", solver_counts::SCIPY_COUNTS);
    let mut text = String::new();
    for ((label, case), reference) in cases.iter().zip(&scipy) {
        let tr = run(case);
        let st = &tr.solution.stats;
        let rejected = st.rejected.map_or("-".to_owned(), |r| r.to_string());
        text += &format!(
            "{label:<38} {:<6} steps {:>5}  rejected {:>3}  rhs {:>6}\n",
            tr.settings.method.name(),
            st.accepted,
            rejected,
            st.rhs_evaluations
        );
        assert_eq!(reference.label, *label, "the SciPy record's order is the cases' order");
        let at_steps = run(&(case.0.clone(), Settings { dt: None, ..case.1.clone() }));
        solver_counts::dop853_count_invariants(label, case, &tr, &at_steps, reference);
    }
    insta::assert_snapshot!(text);
}
