//! The chapter's analyses, reproduced: each asserts the printed result (exactly through the
//! normal form, or numerically at random points where roots of products are involved) and
//! checks each closed form against RK4 on the same equations.

mod common;

use common::{agrees_with_rk4, analyze, e, evaluate, example, hand_built, same, sym, system, with_value};
use motus_analysis::{Class, Options, Relation, System, Value, analyze_system, closed_form, linearized};
use motus_expr::{Assumptions, Expr};

fn positive(names: &[&str]) -> Assumptions {
    Assumptions::positive(names.iter().map(|s| motus_expr::Symbol::new(s)))
}

fn family_at(v: &Value) -> Expr {
    match v {
        Value::Family { at, .. } => at.clone(),
        other => panic!("expected a family, got {other:?}"),
    }
}

/// §6.14.1: the pendulum (6.106a) from the cylindrical model: `θ_E = 0` infinitesimally
/// stable (α = 0, β = p² = g/l), `θ_E = π` unstable (β = -p²); the families `2nπ`, `π + 2nπ`.
#[test]
fn pendulum_equilibria_6_14_1() {
    let (model, eom) = example("pendulum-cylindrical");
    let a = analyze(&model, &eom, &Options::default()).unwrap();
    let pos = positive(&["g", "l", "m"]);
    assert_eq!(a.equilibria.len(), 2, "{}", a.to_text());
    let (down, up) = (&a.equilibria[0], &a.equilibria[1]);
    assert!(family_at(&down.values[0].1).is_zero());
    assert!(family_at(&up.values[0].1).equivalent(&Expr::pi(), &pos));
    assert_eq!(down.class, Some(Class::InfinitesimallyStable));
    assert_eq!(up.class, Some(Class::Unstable));
    assert!(down.condition.is_none() && up.condition.is_none(), "both classes are proved");
    assert!(down.alpha.as_ref().unwrap().is_zero());
    assert!(down.beta.as_ref().unwrap().equivalent(&e("g/l"), &pos));
    assert!(up.beta.as_ref().unwrap().equivalent(&e("-g/l"), &pos));
    same(&down.frequencies[0], &e("sqrt(g/l)"), &pos, &[]);
    let json = serde_json::to_value(&a).unwrap();
    assert_eq!(json["equilibria"][0]["class"], "infinitesimally stable");
    assert_eq!(json["equilibria"][1]["class"], "unstable");
    assert_eq!(json["equilibria"][0]["values"]["phi"], "2*pi*n");
}

/// §6.14.2 and (6.77g): the slider's `x_E = a/(1 - η²)`, `α = 0`, `β = p²(1 - η²)`: stable iff
/// `η < 1`, reported as the condition `k_s/m - omega^2 > 0`; unstable for `η > 1`.
#[test]
fn slider_stable_iff_eta_below_one_6_14_2() {
    let sys = system("slider-spring");
    let pos = sys.assumptions.clone();
    let a = analyze_system(&sys, &Options::default()).unwrap();
    let eq = &a.equilibria[0];
    let Value::Exact(x_e) = &eq.values[0].1 else { panic!("exact x_E") };
    // η² = m ω²/k_s, p² = k_s/m
    assert!(x_e.equivalent(&e("a/(1 - m*omega^2/k_s)"), &pos), "{x_e}");
    assert!(eq.alpha.as_ref().unwrap().is_zero());
    assert!(eq.beta.as_ref().unwrap().equivalent(&e("k_s/m*(1 - m*omega^2/k_s)"), &pos));
    assert_eq!(eq.class, Some(Class::InfinitesimallyStable));
    let cond = eq.condition.as_ref().expect("decided at the values");
    assert_eq!(cond.constraints.len(), 1);
    assert_eq!(cond.constraints[0].relation, Relation::Greater);
    assert!(cond.constraints[0].expr.equivalent(&e("k_s/m - omega^2"), &pos));
    // η = 1.5: unstable, under the opposite condition
    let fast = with_value(sys, "omega", 15.0);
    let a = analyze_system(&fast, &Options::default()).unwrap();
    let eq = &a.equilibria[0];
    assert_eq!(eq.class, Some(Class::Unstable));
    let c = &eq.condition.as_ref().unwrap().constraints[0];
    assert_eq!(c.relation, Relation::Less);
    assert!(c.expr.equivalent(&e("k_s/m - omega^2"), &pos));
}

/// §6.14.2: the damped oscillator (6.83) is asymptotically stable (α = 2ν = c/m > 0,
/// β = p² = k_s/m > 0), proved from the positive parameters. Driven, its equations depend on
/// `t` (no relative equilibrium), and the free motion's class is in the forced response.
#[test]
fn damped_oscillator_asymptotically_stable_6_14_2() {
    let (model, eom) = example("damped-oscillator");
    let pos = model.problem.assumptions.clone();
    let driven = analyze(&model, &eom, &Options::default()).unwrap();
    assert!(driven.equilibria.is_empty());
    assert!(driven.notes.iter().any(|n| n.contains("no relative equilibria")));
    let r = driven.response.as_ref().unwrap();
    assert_eq!(r.class, Some(Class::AsymptoticallyStable));
    assert!(r.class_condition.is_none());
    let free = Options { set: vec![(sym("F0"), Expr::zero())], ..Options::default() };
    let a = analyze(&model, &eom, &free).unwrap();
    let eq = &a.equilibria[0];
    assert!(matches!(&eq.values[0].1, Value::Exact(x) if x.is_zero()));
    assert_eq!(eq.class, Some(Class::AsymptoticallyStable));
    assert!(eq.condition.is_none());
    assert!(eq.alpha.as_ref().unwrap().equivalent(&e("c/m"), &pos));
    assert!(eq.beta.as_ref().unwrap().equivalent(&e("k_s/m"), &pos));
    // the damped circular frequency (6.86e), ω = p sqrt(1 - ζ²)
    same(&eq.frequencies[0], &e("sqrt(k_s/m)*sqrt(1 - c^2/(4*k_s*m))"), &pos, &[]);
}

/// The slider released from rest at its natural length, `x(0) = a` (6.77e).
fn slider(omega: f64) -> System {
    let mut sys = with_value(system("slider-spring"), "omega", omega);
    sys.initial = vec![(sym("x"), e("a")), (sym("x'"), Expr::zero())];
    sys
}

/// (6.77j), case (i) `η < 1`: `x = a/(1 - η²) (1 - η² cos Ωt)`, `Ω = p sqrt(1 - η²)`.
#[test]
fn slider_case_i_6_77j() {
    let sys = slider(5.0);
    let cf = closed_form(&sys).unwrap();
    let want = e("a/(1 - m*omega^2/k_s)*(1 - m*omega^2/k_s*cos(sqrt(k_s/m*(1 - m*omega^2/k_s))*t))");
    same(&cf.solutions[0].1, &want, &sys.assumptions, &[]);
    assert!(cf.substitutions.is_empty());
    assert_eq!(cf.condition.as_ref().unwrap().constraints[0].relation, Relation::Less); // ω² - p² < 0
    agrees_with_rk4(&sys, &cf, &[], 2.0, 4000);
}

/// (6.77k), case (ii) `η = 1`: `x = a p² t²/2 + a`; the values sit on `ω = p`, so `omega` is
/// eliminated as `sqrt(k_s/m)` and the boundary's closed form is given.
#[test]
fn slider_case_ii_6_77k() {
    let sys = slider(10.0); // p = sqrt(100/1) = 10
    let cf = closed_form(&sys).unwrap();
    assert_eq!(cf.substitutions.len(), 1, "{:?}", cf.substitutions);
    assert_eq!(cf.substitutions[0].0, sym("omega"));
    assert!(cf.substitutions[0].1.equivalent(&e("sqrt(k_s/m)"), &sys.assumptions));
    let want = e("a*(k_s/m)*t^2/2 + a");
    assert!(cf.solutions[0].1.equivalent(&want, &sys.assumptions), "{}", cf.solutions[0].1);
    assert_eq!(cf.condition.as_ref().unwrap().constraints[0].relation, Relation::Equal);
    agrees_with_rk4(&sys, &cf, &[], 1.0, 4000);
}

/// (6.77m), case (iii) `η > 1`: `x = a/(η² - 1) (η² cosh qt - 1)`, `q = p sqrt(η² - 1)`.
#[test]
fn slider_case_iii_6_77m() {
    let sys = slider(20.0);
    let cf = closed_form(&sys).unwrap();
    let want = e("a/(m*omega^2/k_s - 1)*(m*omega^2/k_s*cosh(sqrt(k_s/m*(m*omega^2/k_s - 1))*t) - 1)");
    same(&cf.solutions[0].1, &want, &sys.assumptions, &[]);
    assert!(cf.solutions[0].1.to_string().contains("cosh"), "hyperbolic form (6.59)");
    agrees_with_rk4(&sys, &cf, &[], 0.3, 4000);
}

/// The free damped oscillator (6.83) with `z(0) = z0`, `z'(0) = v0`.
fn free_oscillator(c: f64) -> System {
    let mut sys = with_value(system("damped-oscillator"), "c", c)
        .with_substitutions(&[(sym("F0"), Expr::zero())])
        .unwrap();
    sys.initial = vec![(sym("x"), e("z0")), (sym("x'"), e("v0"))];
    sys
}

const Z0: [(&str, f64); 2] = [("z0", 0.3), ("v0", -0.7)];

/// (6.86f), lightly damped `ζ < 1`: `z = e^(-νt)(A cos ωt + B sin ωt)`, `A = z0`,
/// `B = (v0 + ν z0)/ω`, `ν = c/2m`, `ω = sqrt(p² - ν²)`.
#[test]
fn lightly_damped_6_86f() {
    let sys = free_oscillator(0.4); // ζ = 0.1
    let cf = closed_form(&sys).unwrap();
    let want = e(
        "exp(-c/(2*m)*t)*(z0*cos(sqrt(k_s/m - c^2/(4*m^2))*t) + (v0 + c/(2*m)*z0)/sqrt(k_s/m - c^2/(4*m^2))*sin(sqrt(k_s/m - c^2/(4*m^2))*t))",
    );
    same(&cf.solutions[0].1, &want, &sys.assumptions, &[("c", 0.4), ("k_s", 4.0), ("m", 1.0)]);
    agrees_with_rk4(&sys, &cf, &Z0, 5.0, 5000);
}

/// (6.86l), heavily damped `ζ > 1`: `z = e^(-νt)(A e^(qt) + B e^(-qt))`, `q = sqrt(ν² - p²)`,
/// `A + B = z0`, `(q - ν) A - (q + ν) B = v0`.
#[test]
fn heavily_damped_6_86l() {
    let sys = free_oscillator(10.0); // ζ = 2.5
    let cf = closed_form(&sys).unwrap();
    let (nu, q) = ("(c/(2*m))", "sqrt(c^2/(4*m^2) - k_s/m)");
    let a = format!("(v0 + ({q} + {nu})*z0)/(2*{q})");
    let want = e(&format!("exp(-{nu}*t)*({a}*exp({q}*t) + (z0 - {a})*exp(-{q}*t))"));
    same(&cf.solutions[0].1, &want, &sys.assumptions, &[("c", 10.0), ("k_s", 4.0), ("m", 1.0)]);
    agrees_with_rk4(&sys, &cf, &Z0, 3.0, 5000);
}

/// (6.86n), critically damped `ζ = 1` (`c = c* = 2 sqrt(m k)`, (6.86o)): `z = (A + Bt) e^(-νt)`,
/// `A = z0`, `B = v0 + ν z0`, `ν = p`; `c` is eliminated as `2*sqrt(k_s*m)`.
#[test]
fn critically_damped_6_86n() {
    let sys = free_oscillator(4.0); // c* = 2 sqrt(1*4)
    let cf = closed_form(&sys).unwrap();
    assert_eq!(cf.substitutions[0].0, sym("c"));
    same(&cf.substitutions[0].1, &e("2*sqrt(k_s*m)"), &sys.assumptions, &[]);
    let want = e("(z0 + (v0 + sqrt(k_s/m)*z0)*t)*exp(-sqrt(k_s/m)*t)");
    same(&cf.solutions[0].1, &want, &sys.assumptions, &[]);
    agrees_with_rk4(&sys, &cf, &Z0, 3.0, 5000);
}

/// (6.91) with `x(0) = x0`, `x'(0) = v0`.
fn undamped_forced(omega: f64) -> System {
    hand_built(
        &[("x", "-p^2*x + Q*sin(Omega*t)")],
        &[("p", 2.0), ("Q", 1.0), ("Omega", omega)],
        &["p", "Q", "Omega"],
        &[("x", "x0"), ("x'", "v0")],
    )
}

/// (6.92c): `x = x0 cos pt + v0/p sin pt + H (sin Ωt - ξ sin pt)`, `H = Q/(p²(1 - ξ²))`,
/// `ξ = Ω/p`; the condition `Ω ≠ p` of (6.92b) is recorded.
#[test]
fn undamped_forced_6_92c() {
    let sys = undamped_forced(3.0);
    let cf = closed_form(&sys).unwrap();
    let want = e("x0*cos(p*t) + v0/p*sin(p*t) + Q/(p^2*(1 - (Omega/p)^2))*(sin(Omega*t) - Omega/p*sin(p*t))");
    assert!(cf.solutions[0].1.equivalent(&want, &sys.assumptions), "{}", cf.solutions[0].1);
    let cond = cf.condition.as_ref().unwrap();
    assert!(cond.constraints.iter().any(|c| c.relation == Relation::NotEqual));
    agrees_with_rk4(&sys, &cf, &Z0.map(|(n, v)| (if n == "z0" { "x0" } else { n }, v)), 4.0, 8000);
}

/// §6.12.1.1, resonance `Ω = p`: `x* = (x0 - K t) cos pt + (v0 + K)/p sin pt`, `K = Q/(2p)`
/// (the chapter's `K = p X_s/2 = F0/(2 m p)`): the secular term.
#[test]
fn resonance_6_12_1_1() {
    let sys = undamped_forced(2.0);
    let cf = closed_form(&sys).unwrap();
    assert_eq!(cf.substitutions[0].0, sym("Omega"));
    assert!(cf.substitutions[0].1.equivalent(&e("p"), &sys.assumptions));
    let want = e("(x0 - Q/(2*p)*t)*cos(p*t) + (v0 + Q/(2*p))/p*sin(p*t)");
    assert!(cf.solutions[0].1.equivalent(&want, &sys.assumptions), "{}", cf.solutions[0].1);
    agrees_with_rk4(&sys, &cf, &[("x0", 0.3), ("v0", -0.7)], 6.0, 8000);
}

/// (6.93e): the pendulum on the oscillating support (6.81e), linearised about `φ = 0`
/// ((6.93a): `φ'' + p² φ = (x0 Ω²/l) sin Ωt`), released from rest at `φ0`:
/// `φ = φ0 cos pt + x0 ξ²/(l (1 - ξ²)) (sin Ωt - ξ sin pt)`.
#[test]
fn pendulum_on_moving_support_6_93e() {
    let mut sys = linearized(&system("pendulum-moving-support"), &[(sym("phi"), Expr::zero())]).unwrap();
    assert!(sys.rhs[0].equivalent(&e("(x0*Omega^2*sin(Omega*t) - g*phi)/l"), &sys.assumptions), "(6.93a)");
    sys.initial = vec![(sym("phi"), e("phi0")), (sym("phi'"), Expr::zero())];
    let cf = closed_form(&sys).unwrap();
    let (p, xi) = ("sqrt(g/l)", "(Omega/sqrt(g/l))");
    let want = e(&format!("phi0*cos({p}*t) + x0*{xi}^2/(l*(1 - {xi}^2))*(sin(Omega*t) - {xi}*sin({p}*t))"));
    same(&cf.solutions[0].1, &want, &sys.assumptions, &[]);
    agrees_with_rk4(&sys, &cf, &[("phi0", 0.05)], 5.0, 8000);
}

/// §6.12.2–6.12.3 from the driven damped oscillator: `H` (6.90d), `tan λ` (6.95b), the
/// magnification (6.95c), `ξ* = sqrt(1 - 2ζ²)` (6.95e), `α* = 1/(2ζ sqrt(1 - ζ²))` (6.95f),
/// `T_R` (6.96c), with `T_R = 1` at `ξ = sqrt(2)` for every `ζ`.
#[test]
fn forced_response_6_90d_6_95_6_96c() {
    let sys = system("damped-oscillator");
    let pos = sys.assumptions.clone();
    let a = analyze_system(&sys, &Options::default()).unwrap();
    let r = a.response.as_ref().unwrap();
    let zeta = "(c/(2*sqrt(k_s*m)))";
    let xi = "(w/sqrt(k_s/m))";
    let den = format!("sqrt((1 - {xi}^2)^2 + (2*{xi}*{zeta})^2)");
    same(&r.damping_ratio, &e(zeta), &pos, &[]);
    same(&r.frequency_ratio, &e(xi), &pos, &[]);
    same(&r.amplitude, &e(&format!("F0/k_s/{den}")), &pos, &[]);
    same(&r.magnification, &e(&format!("1/{den}")), &pos, &[]);
    same(
        &Expr::call1(motus_expr::Func::Tan, r.phase.clone()),
        &e(&format!("2*{xi}*{zeta}/(1 - {xi}^2)")),
        &pos,
        &[],
    );
    same(
        r.damped_resonance.as_ref().unwrap(),
        &e(&format!("sqrt(1 - 2*{zeta}^2)")),
        &pos,
        &[("c", 0.4), ("k_s", 4.0), ("m", 1.0)],
    );
    same(
        r.peak_magnification.as_ref().unwrap(),
        &e(&format!("1/(2*{zeta}*sqrt(1 - {zeta}^2))")),
        &pos,
        &[("c", 0.4), ("k_s", 4.0), ("m", 1.0)],
    );
    let tr = e(&format!("sqrt((1 + (2*{xi}*{zeta})^2)/((1 - {xi}^2)^2 + (2*{xi}*{zeta})^2))"));
    same(&r.transmissibility, &tr, &pos, &[]);
    // T_R = 1 at ξ = sqrt(2) whatever the damping: at random c, k_s, m (the normal form leaves
    // `sqrt(k_s)*sqrt(m)/(sqrt(k_s)*sqrt(m))` uncancelled, so this one is numeric)
    let at = r.transmissibility.subs(sym("w"), &e("sqrt(2*k_s/m)"));
    same(&at, &Expr::one(), &pos, &[]);
    // the steady state of RK4 (transients e^(-νt) gone by t = 80) has the amplitude H
    let steady = analyze_system(&sys, &Options::default()).unwrap().closed_form.unwrap();
    let h = r.amplitude.eval(&|s| sys.parameters.iter().find(|(p, _)| *p == s).map(|(_, v)| *v)).unwrap();
    let mut peak: f64 = 0.0;
    let mut t = 80.0;
    while t < 80.0 + 2.0 * std::f64::consts::PI / 1.5 {
        peak = peak.max(evaluate(&sys, &steady, &[], t)[0].abs());
        t += 0.01;
    }
    assert!((peak - h).abs() < 1e-3 * h, "peak {peak} vs H {h}");
    agrees_with_rk4(&sys, &steady, &[], 10.0, 10000);
}

/// Foucault's pendulum, small amplitudes (6.113e) from rest at `x0`: the characteristic
/// exponents `±(ω* ± ω)` of (6.113j), the motion (6.113o), the period `τ = 2π/ω*` (6.113q):
/// at rest after one swing out and back, at `x0 (cos ωτ, -sin ωτ)` (6.113t).
#[test]
fn foucault_period_6_113q() {
    let sys = hand_built(
        &[("x", "2*omega*y' - p^2*x"), ("y", "-2*omega*x' - p^2*y")],
        &[("p", 1.0), ("omega", 0.05)],
        &["p", "omega"],
        &[("x", "x0")],
    );
    let pos = sys.assumptions.clone();
    let cf = closed_form(&sys).unwrap();
    let star = "sqrt(omega^2 + p^2)";
    for want in [format!("{star} - omega"), format!("{star} + omega")] {
        assert!(
            cf.roots.iter().any(|r| r.re.is_zero() && r.im.equivalent(&e(&want), &pos)),
            "root i*({want})"
        );
    }
    let x = e(&format!("x0*(cos({star}*t)*cos(omega*t) + omega/{star}*sin({star}*t)*sin(omega*t))"));
    let y = e(&format!("x0*(-cos({star}*t)*sin(omega*t) + omega/{star}*sin({star}*t)*cos(omega*t))"));
    same(&cf.solutions[0].1, &x, &pos, &[]);
    same(&cf.solutions[1].1, &y, &pos, &[]);
    let (w, p, x0) = (0.05f64, 1.0f64, 0.4);
    let tau = 2.0 * std::f64::consts::PI / (w * w + p * p).sqrt();
    let s = evaluate(&sys, &cf, &[("x0", x0)], tau);
    assert!(s[2].abs() < 1e-12 && s[3].abs() < 1e-12, "at rest at τ: {s:?}");
    assert!((s[0] - x0 * (w * tau).cos()).abs() < 1e-12 && (s[1] + x0 * (w * tau).sin()).abs() < 1e-12);
    let pendulum = 2.0 * std::f64::consts::PI / p;
    assert!(tau < pendulum, "the Earth's rotation shortens the period");
    agrees_with_rk4(&sys, &cf, &[("x0", x0)], tau, 8000);
    // the rest state x = y = 0 is infinitesimally stable, with the two frequencies
    let a = analyze_system(&sys, &Options::default()).unwrap();
    assert_eq!(a.equilibria[0].class, Some(Class::InfinitesimallyStable));
    assert_eq!(a.equilibria[0].frequencies.len(), 2);
}

/// §6.16: free fall relative to the Earth from rest at the origin, (6.112g)–(6.112i) exactly,
/// and Reich's eastward deflection (6.112m): 27.5 mm for a fall of 158.5 m at 51° N with
/// `Ω = 7.29e-5`, `g = 9.82` (the exact solution gives the same to 0.1 mm).
#[test]
fn free_fall_and_reich_deflection_6_112() {
    let mut sys = system("earth-relative")
        .with_substitutions(&[(sym("Q"), Expr::zero()), (sym("R"), Expr::zero()), (sym("S"), Expr::zero())])
        .unwrap();
    sys.initial = Vec::new();
    let lambda = 51f64.to_radians();
    let sys = with_value(with_value(with_value(sys, "g", 9.82), "Omega", 7.29e-5), "lambda", lambda);
    let cf = closed_form(&sys).unwrap();
    let pos = sys.assumptions.clone();
    let gx = e("g*sin(2*lambda)/(8*Omega^2)*(2*Omega^2*t^2 - 1 + cos(2*Omega*t))");
    let gy = e("g*cos(lambda)/(4*Omega^2)*(2*Omega*t - sin(2*Omega*t))");
    let gz = e("-g*t^2/2 + g*cos(lambda)^2/(4*Omega^2)*(2*Omega^2*t^2 - 1 + cos(2*Omega*t))");
    assert!(cf.solutions[0].1.equivalent(&gx, &pos), "(6.112g): {}", cf.solutions[0].1);
    assert!(cf.solutions[1].1.equivalent(&gy, &pos), "(6.112h): {}", cf.solutions[1].1);
    assert!(cf.solutions[2].1.equivalent(&gz, &pos), "(6.112i): {}", cf.solutions[2].1);
    // the time of fall through h, then the deflection y
    let h = 158.5;
    let (mut lo, mut hi) = (0.0, 10.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if evaluate(&sys, &cf, &[], mid)[2] > -h { lo = mid } else { hi = mid }
    }
    let d = evaluate(&sys, &cf, &[], lo)[1];
    let approx = 2.0 / 3.0 * h * 7.29e-5 * lambda.cos() * (2.0 * h / 9.82f64).sqrt();
    assert!((d * 1000.0 - 27.5).abs() < 0.05, "deflection {} mm", d * 1000.0);
    assert!((d - approx).abs() < 1e-4 * approx);
    agrees_with_rk4(&sys, &cf, &[], lo, 2000);
}

/// (6.75i): the charged particle from `R i` with velocity `v j`: `x = a + (v/ω) cos ωt`,
/// `y = (v/ω) sin ωt`, `z = A t²`, `ω = q B/m`, `a = R - v/ω`, `2A = q E/m - g`.
#[test]
fn charged_particle_6_75i() {
    let mut sys = system("charged-particle");
    sys.initial = vec![(sym("x"), e("R")), (sym("y'"), e("v"))];
    let cf = closed_form(&sys).unwrap();
    let pos = sys.assumptions.clone();
    let w = "(q*B/m)";
    assert!(cf.solutions[0].1.equivalent(&e(&format!("R - v/{w} + v/{w}*cos({w}*t)")), &pos));
    assert!(cf.solutions[1].1.equivalent(&e(&format!("v/{w}*sin({w}*t)")), &pos));
    assert!(cf.solutions[2].1.equivalent(&e("(q*E/m - g)/2*t^2"), &pos));
    agrees_with_rk4(&sys, &cf, &[], 3.0, 6000);
}
