//! Kinematics against the component forms (6.2)–(6.5) and the Earth frame (6.108).

use motus_expr::{Assumptions, Expr, Normalizer, Symbol, parse};
use motus_mechanics::{Fictitious, Frame, Placement, SystemKind, Vector, kinematics};

fn p(s: &str) -> Expr {
    parse(s).unwrap()
}

fn accel(placement: &Placement, frame: &Frame) -> [Expr; 3] {
    let real = Assumptions::real();
    let mut n = Normalizer::new(&real);
    kinematics(placement, frame, Symbol::new("t"), &mut n).unwrap().acceleration
}

fn check(got: &[Expr; 3], want: [&str; 3]) {
    let real = Assumptions::real();
    for (g, w) in got.iter().zip(want) {
        assert!(g.equivalent(&p(w), &real), "got {g}, want {w}");
    }
}

#[test]
fn cartesian_6_2() {
    check(&accel(&Placement::free(SystemKind::Cartesian), &Frame::default()), ["x''", "y''", "z''"]);
}

#[test]
fn cylindrical_6_4() {
    let a = accel(&Placement::free(SystemKind::Cylindrical), &Frame::default());
    check(&a, ["r'' - r*phi'^2", "(2*r*r'*phi' + r^2*phi'')/r", "z''"]);
}

#[test]
fn spherical_6_5() {
    let a = accel(&Placement::free(SystemKind::Spherical), &Frame::default());
    check(
        &a,
        [
            "r'' - r*theta'^2 - r*phi'^2*sin(theta)^2",
            "(2*r*r'*theta' + r^2*theta'')/r - r*phi'^2*sin(theta)*cos(theta)",
            "(2*r*r'*phi'*sin(theta) + r^2*phi''*sin(theta) + r^2*phi'*theta'*cos(theta))/r + r*phi'*theta'*cos(theta)",
        ],
    );
}

#[test]
fn intrinsic_6_3_with_curvature() {
    let mut placement = Placement::free(SystemKind::Intrinsic);
    placement.curvature = Some(p("kappa"));
    let a = accel(&placement, &Frame::default());
    check(&a, ["s''", "kappa*s'^2", "0"]);
}

#[test]
fn intrinsic_circle_path_is_the_pendulum() {
    // a circle of radius l, s the arc length: kappa = 1/l, a_n = s'^2/l
    let mut placement = Placement::free(SystemKind::Intrinsic);
    placement.path = Some(Vector::new(p("l*sin(s/l)"), p("-l*cos(s/l)"), Expr::zero()));
    let a = accel(&placement, &Frame::default());
    let positive = Assumptions::positive([Symbol::new("l")]);
    assert!(a[0].equivalent(&p("s''"), &positive), "{}", a[0]);
    assert!(a[1].equivalent(&p("s'^2/l"), &positive), "{}", a[1]);
}

#[test]
fn pendulum_fixed_radius_cylindrical() {
    // (6.67b) by cylindrical coordinates: r = l fixed, a = (-l phi'^2, l phi'', 0)
    let placement = Placement::free(SystemKind::Cylindrical).fix("r", p("l")).fix("z", Expr::zero());
    check(&accel(&placement, &Frame::default()), ["-l*phi'^2", "l*phi''", "0"]);
}

#[test]
fn bead_on_a_wire_is_a_fixed_coordinate() {
    // z = c r^2/2: z'' = c (r'^2 + r r'')
    let placement = Placement::free(SystemKind::Cylindrical).fix("z", p("c*r^2/2"));
    let a = accel(&placement, &Frame::default());
    assert!(a[2].equivalent(&p("c*(r'^2 + r*r'')"), &Assumptions::real()), "{}", a[2]);
}

#[test]
fn earth_frame_keeps_coriolis_6_108() {
    let frame = Frame {
        angular_velocity: Vector::new(p("-Omega*cos(lambda)"), Expr::zero(), p("Omega*sin(lambda)")),
        origin_acceleration: Vector::zero(),
        keep: Fictitious { coriolis: true, centripetal: false, euler: false, translation: false },
        ..Frame::default()
    };
    // a_rel + 2 Omega x v, (6.108)
    let a = accel(&Placement::free(SystemKind::Cartesian), &frame);
    check(
        &a,
        [
            "x'' - 2*Omega*y'*sin(lambda)",
            "y'' + 2*Omega*(x'*sin(lambda) + z'*cos(lambda))",
            "z'' - 2*Omega*y'*cos(lambda)",
        ],
    );
}

#[test]
fn rotating_frame_keeps_every_term_by_default() {
    // a slider in a tube turning at omega(t) about k: a_x = x'' - omega^2 x - 2 omega y' - omega' y
    let frame =
        Frame { angular_velocity: Vector::new(Expr::zero(), Expr::zero(), p("w")), ..Frame::default() };
    let a = accel(&Placement::free(SystemKind::Cartesian), &frame);
    check(&a, ["x'' - w^2*x - 2*w*y'", "y'' - w^2*y + 2*w*x'", "z''"]);
}
