//! Particles placed relative to another (`Placement::origin`, issue 13): the acceleration of
//! a particle about a moving one is the origin's plus its own, with a frame's fictitious
//! terms on the whole ((5.102): `a = a_rel + 2ω×v_rel + ω×(ω×x) + ω̇×x + a_O`), and the
//! library refuses an origin that is not a particle and a cycle.

use motus_expr::{Assumptions, Expr, Normalizer, Symbol, parse};
use motus_mechanics::{Frame, MechanicsError, Placement, SystemKind, Vector, kinematics_of_particles};

fn p(s: &str) -> Expr {
    parse(s).unwrap()
}

/// `got` equals `want` by the normal form and, independently, at random values of every
/// symbol.
#[track_caller]
fn same(got: &Expr, want: &str, what: &str) {
    let want = p(want);
    assert!(got.equivalent(&want, &Assumptions::real()), "{what}: got {got}, want {want}");
    for seed in 1..=5u64 {
        let env = |s: Symbol| {
            let h = s.name().bytes().fold(seed * 1_000_003 + u64::from(s.order()), |h, b| {
                h.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(u64::from(b))
            });
            Some((h >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0)
        };
        let (g, w) = (got.eval(&env).expect("a value"), want.eval(&env).expect("a value"));
        assert!((g - w).abs() <= 1e-12 * (1.0 + w.abs()), "{what} at seed {seed}: {g} against {w}");
    }
}

fn cartesian(names: [&str; 3]) -> Placement {
    let mut placement = Placement::free(SystemKind::Cartesian);
    for ((s, _), n) in placement.coordinates.iter_mut().zip(names) {
        *s = Symbol::new(n);
    }
    placement
}

fn accelerations(particles: &[(&str, &Placement)], frame: &Frame) -> Result<Vec<[Expr; 3]>, MechanicsError> {
    let real = Assumptions::real();
    let mut n = Normalizer::new(&real);
    let k = kinematics_of_particles(particles, frame, Symbol::new("t"), &mut n)?;
    Ok(k.into_iter().map(|k| k.acceleration).collect())
}

#[test]
fn a_particle_about_a_moving_one_in_a_turning_frame() {
    let a = cartesian(["xa", "ya", "za"]);
    let b = cartesian(["xb", "yb", "zb"]).relative_to("A");
    // the frame turns at the constant rate w about k
    let frame =
        Frame { angular_velocity: Vector::new(Expr::zero(), Expr::zero(), p("w")), ..Frame::default() };
    // B listed before its origin: the order of the list does not matter
    let got = accelerations(&[("B", &b), ("A", &a)], &frame).expect("placed");
    let want_b = [
        "xa'' + xb'' - 2*w*(ya' + yb') - w^2*(xa + xb)",
        "ya'' + yb'' + 2*w*(xa' + xb') - w^2*(ya + yb)",
        "za'' + zb''",
    ];
    let want_a = ["xa'' - 2*w*ya' - w^2*xa", "ya'' + 2*w*xa' - w^2*ya", "za''"];
    for (g, w) in got[0].iter().zip(want_b) {
        same(g, w, "B");
    }
    for (g, w) in got[1].iter().zip(want_a) {
        same(g, w, "A");
    }
}

#[test]
fn a_bob_about_a_bob_is_the_double_pendulum_kinematics() {
    // B cylindrical about A: on B's e_r, a_B = -l1 phi1'' sin(phi1 - phi2) - l1 phi1'^2 cos(phi1 - phi2) - l2 phi2'^2
    let bob = |r: &str, phi: &str, z: &str| {
        let mut placement = Placement::free(SystemKind::Cylindrical);
        for ((s, _), n) in placement.coordinates.iter_mut().zip([r, phi, z]) {
            *s = Symbol::new(n);
        }
        placement
    };
    let a = bob("r1", "phi1", "z1").fix("r1", p("l1")).fix("z1", Expr::zero());
    let b = bob("r2", "phi2", "z2").fix("r2", p("l2")).fix("z2", Expr::zero()).relative_to("A");
    let got = accelerations(&[("A", &a), ("B", &b)], &Frame::default()).expect("placed");
    let want = [
        "-l1*phi1''*sin(phi1 - phi2) - l1*phi1'^2*cos(phi1 - phi2) - l2*phi2'^2",
        "l1*phi1''*cos(phi1 - phi2) - l1*phi1'^2*sin(phi1 - phi2) + l2*phi2''",
        "0",
    ];
    for (g, w) in got[1].iter().zip(want) {
        same(g, w, "B");
    }
}

#[test]
fn unknown_origins_and_cycles_are_refused() {
    let a = cartesian(["xa", "ya", "za"]).relative_to("C");
    let b = cartesian(["xb", "yb", "zb"]).relative_to("A");
    let err = accelerations(&[("A", &a), ("B", &b)], &Frame::default()).expect_err("no C");
    assert_eq!(err.to_string(), "the origin `C` of particle `A` is not a particle");
    let a = cartesian(["xa", "ya", "za"]).relative_to("B");
    let c = cartesian(["xc", "yc", "zc"]);
    let err = accelerations(&[("C", &c), ("A", &a), ("B", &b)], &Frame::default()).expect_err("a cycle");
    assert_eq!(err.to_string(), "the origins make a cycle: A -> B -> A");
}
