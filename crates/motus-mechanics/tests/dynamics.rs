//! Newton–Euler derivations against the chapter.

use motus_expr::{Assumptions, Expr, Symbol, parse, parse_ast};
use motus_mechanics::{DeriveError, Force, Frame, Particle, Placement, Problem, SystemKind, derive};

fn p(s: &str) -> Expr {
    parse(s).unwrap()
}

fn force(name: &str, expr: &str) -> Force {
    Force { name: name.into(), expr: parse_ast(expr).unwrap() }
}

fn problem(
    placement: Placement,
    mass: &str,
    forces: &[(&str, &str)],
    unknowns: &[&str],
    positive: &[&str],
) -> Problem {
    Problem {
        particles: vec![Particle {
            name: "P".into(),
            placement,
            mass: p(mass),
            forces: forces.iter().map(|(n, e)| force(n, e)).collect(),
        }],
        frame: Frame::default(),
        unknowns: unknowns.iter().map(|u| Symbol::new(u)).collect(),
        time: Symbol::new("t"),
        assumptions: Assumptions::positive(positive.iter().map(|s| Symbol::new(s))),
        constraints: Vec::new(),
    }
}

fn assert_equiv(got: &Expr, want: &str, a: &Assumptions) {
    assert!(got.equivalent(&p(want), a), "got {got}, want {want}");
}

/// (6.67b) and the tension, by cylindrical coordinates with r = l fixed.
#[test]
fn simple_pendulum_6_67b_cylindrical() {
    let placement = Placement::free(SystemKind::Cylindrical).fix("r", p("l")).fix("z", Expr::zero());
    let pr = problem(placement, "m", &[("weight", "m*g*i"), ("tension", "-T*e_r")], &["T"], &["m", "g", "l"]);
    let eom = derive(&pr).unwrap();
    assert_eq!(eom.free_coordinates, vec![Symbol::new("phi")]);
    assert_equiv(&eom.equations[0].rhs, "-g*sin(phi)/l", &pr.assumptions);
    assert_eq!(eom.equations[0].rhs.to_string(), "-g*sin(phi)/l");
    assert_equiv(&eom.reactions[0].expr, "m*g*cos(phi) + m*l*phi'^2", &pr.assumptions);
}

/// (6.67b) by intrinsic coordinates with kappa = 1/l: s = l*phi, so s'' = -g sin(s/l).
#[test]
fn simple_pendulum_intrinsic_curvature() {
    let mut placement = Placement::free(SystemKind::Intrinsic);
    placement.curvature = Some(p("1/l"));
    // the weight on the intrinsic basis, phi = s/l measured from the downward vertical; e_n
    // points to the centre of curvature, the pivot, so the tension is +T e_n and the weight's
    // normal component is -m g cos(phi)
    let pr = problem(
        placement,
        "m",
        &[("weight", "-m*g*(sin(s/l)*e_t + cos(s/l)*e_n)"), ("tension", "T*e_n")],
        &["T"],
        &["m", "g", "l"],
    );
    let eom = derive(&pr).unwrap();
    assert_equiv(&eom.equations[0].rhs, "-g*sin(s/l)", &pr.assumptions);
    // (6.67a): T = m g cos(phi) + m l phi'^2, with s' = l phi'
    assert_equiv(&eom.reactions[0].expr, "m*g*cos(s/l) + m*s'^2/l", &pr.assumptions);
}

/// The Earth-frame equations (6.109)–(6.111) keep Coriolis only.
#[test]
fn motion_relative_to_the_earth_6_109() {
    let mut pr = problem(
        Placement::free(SystemKind::Cartesian),
        "m",
        &[("other", "Q*i + R*j + S*k"), ("weight", "-m*g*k")],
        &[],
        &["m", "g", "Omega"],
    );
    pr.frame.angular_velocity =
        motus_mechanics::Vector::new(p("-Omega*cos(lambda)"), Expr::zero(), p("Omega*sin(lambda)"));
    pr.frame.keep =
        motus_mechanics::Fictitious { coriolis: true, centripetal: false, euler: false, translation: false };
    let eom = derive(&pr).unwrap();
    let a = &pr.assumptions;
    assert_equiv(&eom.equations[0].rhs, "Q/m + 2*Omega*y'*sin(lambda)", a);
    assert_equiv(&eom.equations[1].rhs, "R/m - 2*Omega*(x'*sin(lambda) + z'*cos(lambda))", a);
    assert_equiv(&eom.equations[2].rhs, "S/m - g + 2*Omega*y'*cos(lambda)", a);
}

/// A particle held on z = 0 with only its weight: `0 = -m*g` along k.
#[test]
fn inconsistent_without_a_normal_reaction() {
    let placement = Placement::free(SystemKind::Cartesian).fix("z", Expr::zero());
    let pr = problem(placement, "m", &[("weight", "-m*g*k")], &[], &["m", "g"]);
    let err = derive(&pr).unwrap_err();
    assert!(matches!(&err, DeriveError::Inconsistent { at, .. } if at.basis == "k"), "{err}");
    assert_eq!(err.to_string(), "the `k` component of particle `P` reads `0 = -g*m`: nothing balances it");
}

/// An unknown acting along a free direction cannot be determined.
#[test]
fn underdetermined_reaction() {
    let pr = problem(Placement::free(SystemKind::Cartesian), "m", &[("push", "N*i")], &["N"], &["m"]);
    let err = derive(&pr).unwrap_err();
    assert!(matches!(err, DeriveError::Underdetermined { .. }), "{err}");
}

/// `j` has no meaning for intrinsic coordinates without a path.
#[test]
fn basis_vector_not_in_system() {
    let mut placement = Placement::free(SystemKind::Intrinsic);
    placement.curvature = Some(p("kappa"));
    let pr = problem(placement, "m", &[("weight", "-m*g*j")], &[], &["m"]);
    let err = derive(&pr).unwrap_err();
    let DeriveError::Force { error, .. } = &err else { panic!("{err}") };
    assert_eq!((error.span.start, error.span.end), (5, 6), "span of `j` in `-m*g*j`");
}

/// (6.11): a mass that depends on the speed uses F = dp/dt.
#[test]
fn relativistic_mass_uses_momentum_6_11() {
    let mut placement = Placement::free(SystemKind::Intrinsic);
    placement.curvature = Some(p("kappa"));
    let pr = problem(
        placement,
        "m0/sqrt(1 - speed^2/c^2)",
        &[("push", "F*e_t"), ("tube", "N*e_n")],
        &["N"],
        &["m0", "c", "kappa"],
    );
    let eom = derive(&pr).unwrap();
    assert_equiv(&eom.equations[0].rhs, "F*(1 - s'^2/c^2)^(3/2)/m0", &pr.assumptions);
    assert_equiv(&eom.reactions[0].expr, "m0*kappa*s'^2/sqrt(1 - s'^2/c^2)", &pr.assumptions);
}

/// (6.79) for the simple pendulum (§6.10.1): d/dt(x × m v) = x × F about the pivot gives
/// m l^2 phi'' = -m g l sin(phi), the tension passing through the pivot; the same as the
/// Newton–Euler derivation.
#[test]
fn pendulum_by_moment_of_momentum_equals_newton_euler() {
    let placement = Placement::free(SystemKind::Cylindrical).fix("r", p("l")).fix("z", Expr::zero());
    let pr = problem(placement, "m", &[("weight", "m*g*i"), ("tension", "-T*e_r")], &["T"], &["m", "g", "l"]);
    let by_moment = motus_mechanics::moment_of_momentum(&pr).unwrap();
    let by_newton = derive(&pr).unwrap();
    assert_eq!(by_moment.len(), 1);
    assert_equiv(&by_moment[0].rhs, "-g*sin(phi)/l", &pr.assumptions);
    assert!(by_moment[0].rhs.equivalent(&by_newton.equations[0].rhs, &pr.assumptions));
    // a spherical pendulum too: two equations, both equal to Newton–Euler's
    let placement = Placement::free(SystemKind::Spherical).fix("r", p("l"));
    let pr = problem(placement, "m", &[("weight", "m*g*k"), ("tension", "-T*e_r")], &["T"], &["m", "g", "l"]);
    let by_moment = motus_mechanics::moment_of_momentum(&pr).unwrap();
    let by_newton = derive(&pr).unwrap();
    for (a, b) in by_moment.iter().zip(&by_newton.equations) {
        assert_eq!(a.coordinate, b.coordinate);
        assert!(a.rhs.equivalent(&b.rhs, &pr.assumptions), "{} vs {}", a.rhs, b.rhs);
    }
}

/// The same pendulum in three coordinate systems gives equivalent motion: cylindrical
/// (r = l fixed), intrinsic (kappa = 1/l, s = l*phi) and Cartesian with the constraint
/// x^2 + y^2 = l^2 written as the fixed y = sqrt(l^2 - x^2) (y downward, the bob below the
/// pivot). Compared at random points through x = l*sin(phi), x' = l*cos(phi)*phi'.
#[test]
fn pendulum_in_three_systems_agrees() {
    let cyl = Placement::free(SystemKind::Cylindrical).fix("r", p("l")).fix("z", Expr::zero());
    let cyl =
        derive(&problem(cyl, "m", &[("weight", "m*g*i"), ("tension", "-T*e_r")], &["T"], &["m", "g", "l"]))
            .unwrap();
    let mut intr = Placement::free(SystemKind::Intrinsic);
    intr.curvature = Some(p("1/l"));
    let intr = derive(&problem(
        intr,
        "m",
        &[("weight", "-m*g*(sin(s/l)*e_t + cos(s/l)*e_n)"), ("tension", "T*e_n")],
        &["T"],
        &["m", "g", "l"],
    ))
    .unwrap();
    let cart = Placement::free(SystemKind::Cartesian).fix("y", p("sqrt(l^2 - x^2)")).fix("z", Expr::zero());
    let cart = derive(&problem(
        cart,
        "m",
        &[("weight", "m*g*j"), ("tension", "-T*pos/l")],
        &["T"],
        &["m", "g", "l"],
    ))
    .unwrap();
    let (phi, phi1, s, s1, x, x1) = (
        Symbol::new("phi"),
        Symbol::with_order("phi", 1),
        Symbol::new("s"),
        Symbol::with_order("s", 1),
        Symbol::new("x"),
        Symbol::with_order("x", 1),
    );
    let (m, g, l) = (0.7, 9.81, 1.3);
    for i in 0..20 {
        let ph = -1.2 + 0.12 * f64::from(i);
        let w = 0.8 - 0.07 * f64::from(i);
        let env = |sym: Symbol| match sym.to_string().as_str() {
            "m" => Some(m),
            "g" => Some(g),
            "l" => Some(l),
            _ if sym == phi => Some(ph),
            _ if sym == phi1 => Some(w),
            _ if sym == s => Some(l * ph),
            _ if sym == s1 => Some(l * w),
            _ if sym == x => Some(l * ph.sin()),
            _ if sym == x1 => Some(l * ph.cos() * w),
            _ => None,
        };
        let phi2 = cyl.equations[0].rhs.eval(&env).unwrap();
        // intrinsic: s'' = l*phi''
        assert!((intr.equations[0].rhs.eval(&env).unwrap() - l * phi2).abs() < 1e-9);
        // Cartesian: x'' = l*(cos(phi)*phi'' - sin(phi)*phi'^2)
        // the tension is the same in all three
        let t = cyl.reactions[0].expr.eval(&env).unwrap();
        assert!((intr.reactions[0].expr.eval(&env).unwrap() - t).abs() < 1e-9 * t.abs());
    }
    // Cartesian, exactly: at points where sqrt(l^2 - x^2) is rational (Pythagorean triples),
    // x'' must be l*(cos(phi)*phi'' - sin(phi)*phi'^2) with phi'' = -g*sin(phi)/l, and T the
    // cylindrical tension m*(g*cos(phi) + l*phi'^2). (The Cartesian form is long, for want of a
    // polynomial gcd that would cancel the powers of l^2 - x^2, and so too ill-conditioned in
    // f64 for a tight numeric comparison.)
    let positive = Assumptions::positive([Symbol::new("m"), Symbol::new("g"), Symbol::new("l")]);
    let q = |n: i64, d: i64| Expr::rational(n, d);
    for (a, b, c, w) in [(3, 4, 5, q(1, 2)), (-5, 12, 13, q(-2, 3)), (8, 15, 17, q(3, 1)), (0, 1, 1, q(1, 5))]
    {
        // l = c/4, x = a/4 = l*sin(phi), sin(phi) = a/c, cos(phi) = b/c, x' = l*cos(phi)*phi'
        let (sin, cos, l) = (q(a, c), q(b, c), q(c, 4));
        let at = |e: &Expr| e.subs(Symbol::new("l"), &l).subs(x, &q(a, 4)).subs(x1, &(&l * &cos * w.clone()));
        let g = p("g");
        let phi2 = -(&g * &sin) / l.clone();
        let want = &l * &(&cos * &phi2 - &sin * &(w.clone() * w.clone()));
        assert!(at(&cart.equations[0].rhs).equivalent(&want, &positive), "x'' at x = {a}/4");
        let t = p("m") * (&g * &cos + &l * &(w.clone() * w.clone()));
        assert!(at(&cart.reactions[0].expr).equivalent(&t, &positive), "T at x = {a}/4");
    }
}

/// `cost_lower_bound`, which lets the derivation keep a written form without building a long
/// normal form, is a lower bound of the cost: every expression costs at least twice its
/// symbol occurrences.
mod cost_bound {
    use motus_expr::strategy::arb_expr;
    use motus_expr::{Assumptions, Normalizer};
    use motus_mechanics::dynamics::cost_lower_bound;
    use motus_simplify::cost;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        #[test]
        fn cost_is_at_least_twice_the_symbol_occurrences(e in arb_expr()) {
            prop_assert!(cost(&e) >= 2 * e.atom_occurrences(), "{e}");
            let real = Assumptions::real();
            let n = Normalizer::new(&real).normalize(&e);
            let x = n.to_expr();
            prop_assert!(cost(&x) >= cost_lower_bound(&n), "{x}");
            prop_assert!(cost(&(-x.clone())) >= 2 * x.atom_occurrences(), "-({x})");
        }
    }
}
