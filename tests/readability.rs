//! Textbook-form results (issue 12, "It must show"): derived results of the bundled examples,
//! of the issue's cases (models in `tests/data/readability/`) and of more of the chapter, each
//! with the form the chapter prints (or the form derived by hand from the chapter's equation
//! cited), written out below in the model's symbols. For each case the test asserts that
//! motus's result is the textbook form (by the normal form AND by values at random points),
//! and that its operation count (`Expr::operation_count`: every `+ - * / ^` of the printed
//! form, unary minus and function call) is no larger than the textbook's, except for the cases
//! listed in [`AWAITING_SHORTER`], which are exactly those that do not meet the count yet.
//!
//! The table of all cases, motus's form against the textbook's with both counts, is
//! `docs/readability.md`; the test checks it is current. After a change of the results,
//! rewrite it with
//!
//! ```text
//! MOTUS_WRITE_COUNTS=1 cargo test --test readability
//! ```

use std::collections::BTreeSet;

use motus::expr::{Expr, parse};
use motus_model::{derive_model, load};

mod common;
use common::numeric_agreement;

/// A derived result and its textbook form.
struct Case {
    /// A unique name for the case (used in [`AWAITING_SHORTER`]).
    name: &'static str,
    /// The chapter's equation, by number and written out in the chapter's symbols.
    chapter: &'static str,
    /// The model file, relative to the package root.
    model: &'static str,
    /// `q''` for an equation of motion, the reaction's name for a reaction.
    result: &'static str,
    /// The textbook form in the model's symbols.
    textbook: &'static str,
}

/// The cases whose result is still longer than the textbook form by the operation count (none
/// today). The test fails when a case on this list meets its count: then remove it from the
/// list.
const AWAITING_SHORTER: &[&str] = &[];

const fn case(
    name: &'static str,
    chapter: &'static str,
    model: &'static str,
    result: &'static str,
    textbook: &'static str,
) -> Case {
    Case { name, chapter, model, result, textbook }
}

const CASES: &[Case] = &[
    // --- the bundled examples -----------------------------------------------------------
    case(
        "amusement-ride N",
        "(6.19b): N = m*r*omega^2, r = R",
        "examples/amusement-ride.toml",
        "N",
        "m*R*omega^2",
    ),
    case("amusement-ride f_z", "(6.19b): W = f_z", "examples/amusement-ride.toml", "f_z", "W"),
    case("amusement-ride f_phi", "(6.19b): f_phi = 0", "examples/amusement-ride.toml", "f_phi", "0"),
    case(
        "bead-on-wire r''",
        "(6.4) with z = c*r^2/2, phi' = omega: r'' = r*(omega^2 - g*c - c^2*r'^2)/(1 + c^2*r^2)",
        "examples/bead-on-wire.toml",
        "r''",
        "r*(omega^2 - g*c - c^2*r'^2)/(1 + c^2*r^2)",
    ),
    case(
        "bead-on-wire N",
        "(6.4) with z = c*r^2/2: N = m*(g + c*r'^2 + c*omega^2*r^2)/sqrt(1 + c^2*r^2)",
        "examples/bead-on-wire.toml",
        "N",
        "m*(g + c*r'^2 + c*omega^2*r^2)/sqrt(1 + c^2*r^2)",
    ),
    case(
        "bead-on-wire B",
        "(6.4), e_phi: B = 2*m*omega*r'",
        "examples/bead-on-wire.toml",
        "B",
        "2*m*omega*r'",
    ),
    case(
        "charged-particle x''",
        "(6.75a): x'' - c*x' x B = c*E + g, c = q/m, B = -B*k: x'' = -c*B*y'",
        "examples/charged-particle.toml",
        "x''",
        "-q*B*y'/m",
    ),
    case(
        "charged-particle y''",
        "(6.75a): y'' = c*B*x', c = q/m",
        "examples/charged-particle.toml",
        "y''",
        "q*B*x'/m",
    ),
    case(
        "charged-particle z''",
        "(6.75f): z'' = c*E - g, c = q/m",
        "examples/charged-particle.toml",
        "z''",
        "q*E/m - g",
    ),
    case(
        "crate-no-slip f",
        "(6.7e): f = W*(sin(theta) - a_C/g), W = m*g, a_C = a_T",
        "examples/crate-no-slip.toml",
        "f",
        "m*(g*sin(theta) - a_T)",
    ),
    case(
        "crate-no-slip N",
        "(6.7e): N = W*cos(theta), W = m*g",
        "examples/crate-no-slip.toml",
        "N",
        "m*g*cos(theta)",
    ),
    case(
        "crate-sliding x''",
        "(6.8b): a_CT = g*(sin(theta) - nu*cos(theta)) - a_T, friction against the sliding x'",
        "examples/crate-sliding.toml",
        "x''",
        "g*(sin(theta) - nu*cos(theta)*sign(x')) - a_T",
    ),
    case(
        "crate-sliding N",
        "(6.7d): N = W*cos(theta), W = m*g",
        "examples/crate-sliding.toml",
        "N",
        "m*g*cos(theta)",
    ),
    case(
        "damped-oscillator x''",
        "(6.82): m*x'' + c*x' + k*x = F*(t), F*(t) = F0*cos(w*t), k = k_s",
        "examples/damped-oscillator.toml",
        "x''",
        "(F0*cos(w*t) - c*x' - k_s*x)/m",
    ),
    case("damped-oscillator N", "Fig. 6.20: N = W = m*g", "examples/damped-oscillator.toml", "N", "m*g"),
    case(
        "earth-relative x''",
        "(6.109): m*x'' = Q + 2*m*Omega*y'*sin(lambda)",
        "examples/earth-relative.toml",
        "x''",
        "Q/m + 2*Omega*y'*sin(lambda)",
    ),
    case(
        "earth-relative y''",
        "(6.110): m*y'' = R - 2*m*Omega*(x'*sin(lambda) + z'*cos(lambda))",
        "examples/earth-relative.toml",
        "y''",
        "R/m - 2*Omega*(x'*sin(lambda) + z'*cos(lambda))",
    ),
    case(
        "earth-relative z''",
        "(6.111): m*z'' = S - m*g + 2*m*Omega*y'*cos(lambda)",
        "examples/earth-relative.toml",
        "z''",
        "S/m - g + 2*Omega*y'*cos(lambda)",
    ),
    case(
        "falling-stokes x''",
        "(6.34a): v' = g - nu*v, nu = c/m",
        "examples/falling-stokes.toml",
        "x''",
        "g - c*x'/m",
    ),
    case(
        "forced-oscillator x''",
        "(6.88): x'' + 2*nu*x' + p^2*x = Q*sin(Omega*t), 2*nu = c/m, p^2 = k/m, Q = F0/m",
        "examples/forced-oscillator.toml",
        "x''",
        "(F0*sin(Omega*t) - c*x' - k_s*x)/m",
    ),
    case(
        "foucault-small x''",
        "(6.113e), (6.113f): x'' - 2*omega*y' + p^2*x = 0, omega = Omega*sin(lambda), p^2 = g/l",
        "examples/foucault-small.toml",
        "x''",
        "2*Omega*sin(lambda)*y' - g*x/l",
    ),
    case(
        "foucault-small y''",
        "(6.113e), (6.113f): y'' + 2*omega*x' + p^2*y = 0",
        "examples/foucault-small.toml",
        "y''",
        "-2*Omega*sin(lambda)*x' - g*y/l",
    ),
    case(
        "foucault-small T",
        "(6.113d): T = m*(g - 2*Omega*y'*cos(lambda))",
        "examples/foucault-small.toml",
        "T",
        "m*(g - 2*Omega*y'*cos(lambda))",
    ),
    case(
        "pendulum-cartesian x''",
        "(6.67b) in x = l*sin(theta): x'' = -x*(x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l^2)",
        "examples/pendulum-cartesian.toml",
        "x''",
        "-x*(x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l^2)",
    ),
    case(
        "pendulum-cartesian T",
        "(6.67c) in x = l*sin(theta): T = m*(l*x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l)",
        "examples/pendulum-cartesian.toml",
        "T",
        "m*(l*x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l)",
    ),
    case(
        "pendulum-cylindrical phi''",
        "(6.67b): theta'' + p^2*sin(theta) = 0, p^2 = g/l",
        "examples/pendulum-cylindrical.toml",
        "phi''",
        "-g*sin(phi)/l",
    ),
    case(
        "pendulum-cylindrical T",
        "(6.67c): T = m*l*(theta'^2 + p^2*cos(theta)), p^2 = g/l",
        "examples/pendulum-cylindrical.toml",
        "T",
        "m*(l*phi'^2 + g*cos(phi))",
    ),
    case(
        "pendulum-intrinsic s''",
        "(6.67a): s'' = -g*sin(theta), theta = s/l",
        "examples/pendulum-intrinsic.toml",
        "s''",
        "-g*sin(s/l)",
    ),
    case(
        "pendulum-intrinsic T",
        "(6.67a): T = m*s'^2/l + m*g*cos(theta), theta = s/l",
        "examples/pendulum-intrinsic.toml",
        "T",
        "m*(s'^2/l + g*cos(s/l))",
    ),
    case(
        "pendulum-moving-support phi''",
        "(6.81e): phi'' + p^2*sin(phi) = (x0*Omega^2/l)*cos(phi)*sin(Omega*t), p^2 = g/l",
        "examples/pendulum-moving-support.toml",
        "phi''",
        "(x0*Omega^2*cos(phi)*sin(Omega*t) - g*sin(phi))/l",
    ),
    case(
        "pendulum-moving-support T",
        "(6.4) with a_O = -x0*Omega^2*sin(Omega*t)*j: T = m*(l*phi'^2 + g*cos(phi) + x0*Omega^2*sin(Omega*t)*sin(phi))",
        "examples/pendulum-moving-support.toml",
        "T",
        "m*(l*phi'^2 + g*cos(phi) + x0*Omega^2*sin(Omega*t)*sin(phi))",
    ),
    case(
        "projectile-drag x''",
        "(6.35): x'' = -R(v)/(m*v)*x', R(v) = c*v^2, v = sqrt(x'^2 + y'^2)",
        "examples/projectile-drag.toml",
        "x''",
        "-c*sqrt(x'^2 + y'^2)*x'/m",
    ),
    case(
        "projectile-drag y''",
        "(6.35): y'' = -g - R(v)/(m*v)*y'",
        "examples/projectile-drag.toml",
        "y''",
        "-g - c*sqrt(x'^2 + y'^2)*y'/m",
    ),
    case(
        "projectile-stokes x''",
        "(6.36): x'' = -nu*x', nu = c/m",
        "examples/projectile-stokes.toml",
        "x''",
        "-c*x'/m",
    ),
    case(
        "projectile-stokes y''",
        "(6.36): y'' = -g - nu*y'",
        "examples/projectile-stokes.toml",
        "y''",
        "-g - c*y'/m",
    ),
    case(
        "relativistic-constant-force x''",
        "(6.25a) from m0*v/sqrt(1 - v^2/c^2) = F0*t, differentiated: v' = (F0/m0)*(1 - v^2/c^2)^(3/2)",
        "examples/relativistic-constant-force.toml",
        "x''",
        "F0*(1 - x'^2/c^2)^(3/2)/m0",
    ),
    case("relativistic-tube s''", "(6.12): s'' = 0", "examples/relativistic-tube.toml", "s''", "0"),
    case(
        "relativistic-tube N",
        "(6.12), (6.9): N = m*kappa*s'^2, m = m0/sqrt(1 - s'^2/c^2)",
        "examples/relativistic-tube.toml",
        "N",
        "m0*kappa*s'^2/sqrt(1 - s'^2/c^2)",
    ),
    case(
        "relativistic-tube B",
        "(6.11): F = m*(s''/(1 - beta^2)*e_t + kappa*s'^2*e_n), no e_b part: B = 0",
        "examples/relativistic-tube.toml",
        "B",
        "0",
    ),
    case(
        "rocket-sled F_x",
        "(6.6b): F_m = m*a_DF - W, a_DF = a_DV + a_VF, a_VF = n_g*g*i",
        "examples/rocket-sled.toml",
        "F_x",
        "m*(a_x + n_g*g)",
    ),
    case(
        "rocket-sled F_y",
        "(6.6b): F_m = m*a_DF - W, W = -m*g*j",
        "examples/rocket-sled.toml",
        "F_y",
        "m*(a_y + g)",
    ),
    case(
        "rocket-sled F_z",
        "(6.6c): F_m = 11*i + 7*j lb, no k part: F_z = 0",
        "examples/rocket-sled.toml",
        "F_z",
        "0",
    ),
    case(
        "slider-rotating x''",
        "(6.76c): x'' - omega^2*x = 0",
        "examples/slider-rotating.toml",
        "x''",
        "omega^2*x",
    ),
    case(
        "slider-rotating N",
        "(6.76c): N = m*(a*omega^2 - 2*omega*x')",
        "examples/slider-rotating.toml",
        "N",
        "m*(a*omega^2 - 2*omega*x')",
    ),
    case("slider-rotating R", "(6.76c): R = W", "examples/slider-rotating.toml", "R", "W"),
    case(
        "slider-spring x''",
        "(6.77b): x'' + p^2*(1 - eta^2)*x = a*p^2, p^2 = k/m, eta = omega/p",
        "examples/slider-spring.toml",
        "x''",
        "k_s*a/m - (k_s/m - omega^2)*x",
    ),
    case(
        "slider-spring N",
        "(6.77c): N = m*(a*omega^2 - 2*omega*x')",
        "examples/slider-spring.toml",
        "N",
        "m*(a*omega^2 - 2*omega*x')",
    ),
    case("slider-spring R", "(6.77c): R = W", "examples/slider-spring.toml", "R", "W"),
    case(
        "spherical-pendulum theta''",
        "(6.5) with r = l: theta'' = phi'^2*sin(theta)*cos(theta) - (g/l)*sin(theta)",
        "examples/spherical-pendulum.toml",
        "theta''",
        "phi'^2*sin(theta)*cos(theta) - g*sin(theta)/l",
    ),
    case(
        "spherical-pendulum phi''",
        "(6.5) with r = l: d(sin(theta)^2*phi')/dt = 0, phi'' = -2*theta'*phi'*cos(theta)/sin(theta)",
        "examples/spherical-pendulum.toml",
        "phi''",
        "-2*theta'*phi'*cos(theta)/sin(theta)",
    ),
    case(
        "spherical-pendulum T",
        "(6.5) with r = l: T = m*(l*theta'^2 + l*sin(theta)^2*phi'^2 + g*cos(theta))",
        "examples/spherical-pendulum.toml",
        "T",
        "m*(l*theta'^2 + l*sin(theta)^2*phi'^2 + g*cos(theta))",
    ),
    case("time-force x''", "(6.20): a = F/m, F = k*t*e", "examples/time-force.toml", "x''", "k_t*t*e_1/m"),
    case("time-force y''", "(6.20): a = F/m, F = k*t*e", "examples/time-force.toml", "y''", "k_t*t*e_2/m"),
    case("time-force z''", "(6.20): a = F/m, F = k*t*e", "examples/time-force.toml", "z''", "k_t*t*e_3/m"),
    case(
        "two-charges x1''",
        "(6.13): F_12 = k*q1*q2*e/r^2, r = |X_1 - X_2|: x1'' = kq*q1*q2*(x1 - x2)/(m1*r^3)",
        "examples/two-charges.toml",
        "x1''",
        "kq*q1*q2*(x1 - x2)/(m1*((x1 - x2)^2 + (y1 - y2)^2)^(3/2))",
    ),
    case(
        "two-charges y1''",
        "(6.13): y1'' = kq*q1*q2*(y1 - y2)/(m1*r^3)",
        "examples/two-charges.toml",
        "y1''",
        "kq*q1*q2*(y1 - y2)/(m1*((x1 - x2)^2 + (y1 - y2)^2)^(3/2))",
    ),
    case(
        "two-charges x2''",
        "(6.13): F_21 = -F_12: x2'' = kq*q1*q2*(x2 - x1)/(m2*r^3)",
        "examples/two-charges.toml",
        "x2''",
        "kq*q1*q2*(x2 - x1)/(m2*((x1 - x2)^2 + (y1 - y2)^2)^(3/2))",
    ),
    case(
        "two-charges y2''",
        "(6.13): y2'' = kq*q1*q2*(y2 - y1)/(m2*r^3)",
        "examples/two-charges.toml",
        "y2''",
        "kq*q1*q2*(y2 - y1)/(m2*((x1 - x2)^2 + (y1 - y2)^2)^(3/2))",
    ),
    // --- the cases of issue 12 and more of the chapter (tests/data/readability/) ---------
    case(
        "belt friction x''",
        "(6.7d), (6.8a): m*x'' = -W*sin(theta) - f, f = nu*N*sign(x' + V), N = W*cos(theta)",
        "tests/data/readability/belt-friction.toml",
        "x''",
        "-g*sin(theta) - nu*g*cos(theta)*sign(x' + V)",
    ),
    case(
        "belt friction N",
        "(6.7d): N = W*cos(theta)",
        "tests/data/readability/belt-friction.toml",
        "N",
        "m*g*cos(theta)",
    ),
    case(
        "turntable disk x''",
        "(6.76c) at the rate omega + Omega: x'' = (omega + Omega)^2*x",
        "tests/data/readability/turntable-disk.toml",
        "x''",
        "(omega + Omega)^2*x",
    ),
    case(
        "turntable disk N",
        "(6.76c) at the rate omega + Omega, a = 0: N = 2*m*(omega + Omega)*x'",
        "tests/data/readability/turntable-disk.toml",
        "N",
        "2*m*(omega + Omega)*x'",
    ),
    case(
        "pendulum on a turning table T",
        "(6.4) with r = l, absolute rate phi' + omega: T = m*l*(phi' + omega)^2",
        "tests/data/readability/pendulum-turning-table.toml",
        "T",
        "m*l*(phi' + omega)^2",
    ),
    case(
        "pendulum on a turning table phi''",
        "(6.4), e_phi: l*phi'' = 0",
        "tests/data/readability/pendulum-turning-table.toml",
        "phi''",
        "0",
    ),
    case(
        "inclined turning rod r''",
        "(6.5) with theta = pi/2 - alpha, phi' = omega: r'' = omega^2*r*cos(alpha)^2 - g*sin(alpha)",
        "tests/data/readability/inclined-rod.toml",
        "r''",
        "omega^2*r*cos(alpha)^2 - g*sin(alpha)",
    ),
    case(
        "inclined turning rod N_theta",
        "(6.5), e_theta: N_theta = -m*cos(alpha)*(g + omega^2*r*sin(alpha))",
        "tests/data/readability/inclined-rod.toml",
        "N_theta",
        "-m*cos(alpha)*(g + omega^2*r*sin(alpha))",
    ),
    case(
        "inclined turning rod N_phi",
        "(6.5), e_phi: N_phi = 2*m*omega*r'*cos(alpha)",
        "tests/data/readability/inclined-rod.toml",
        "N_phi",
        "2*m*omega*r'*cos(alpha)",
    ),
    case(
        "charge between plates x''",
        "(6.15), (6.28a): x'' = c*E*(1 - sign(x - l))/2 - g, c = q/m",
        "tests/data/readability/charge-between-plates.toml",
        "x''",
        "q*E*(1 - sign(x - l))/(2*m) - g",
    ),
    case(
        "bead in tube theta''",
        "(6.5) with r = a, phi' = Omega: theta'' = (Omega^2*cos(theta) - g/a)*sin(theta)",
        "tests/data/readability/bead-in-tube.toml",
        "theta''",
        "(Omega^2*cos(theta) - g/a)*sin(theta)",
    ),
    case(
        "bead in tube N",
        "(6.5), e_r: N = -m*(a*theta'^2 + a*Omega^2*sin(theta)^2 + g*cos(theta))",
        "tests/data/readability/bead-in-tube.toml",
        "N",
        "-m*(a*(theta'^2 + Omega^2*sin(theta)^2) + g*cos(theta))",
    ),
    case(
        "bead in tube B",
        "(6.5), e_phi: B = 2*m*a*Omega*theta'*cos(theta)",
        "tests/data/readability/bead-in-tube.toml",
        "B",
        "2*m*a*Omega*theta'*cos(theta)",
    ),
    case(
        "two blocks on a rod r1''",
        "(6.4) with phi' = omega, spring k*(|r1 + r2| - L): r1'' = omega^2*r1 - k*(r1 + r2 - L*sign(r1 + r2))/m",
        "tests/data/readability/two-blocks-rod.toml",
        "r1''",
        "omega^2*r1 - k_s*(r1 + r2 - L*sign(r1 + r2))/m",
    ),
    case(
        "two blocks on a rod r2''",
        "(6.4): r2'' = omega^2*r2 - k*(r1 + r2 - L*sign(r1 + r2))/m",
        "tests/data/readability/two-blocks-rod.toml",
        "r2''",
        "omega^2*r2 - k_s*(r1 + r2 - L*sign(r1 + r2))/m",
    ),
    case(
        "two blocks on a rod N_A",
        "(6.4), e_phi: N_A = 2*m*omega*r1'",
        "tests/data/readability/two-blocks-rod.toml",
        "N_A",
        "2*m*omega*r1'",
    ),
    case(
        "ink jet y''",
        "(6.28a): v = v0*i + (c*E - g)*t*j, c = q/m: y'' = c*E - g",
        "tests/data/readability/ink-jet.toml",
        "y''",
        "q*E/m - g",
    ),
    case("ink jet x''", "(6.28a): v . i = v0: x'' = 0", "tests/data/readability/ink-jet.toml", "x''", "0"),
    case(
        "truck on a grade x''",
        "(6.26e): N*j + M*g*(sin(alpha)*i - cos(alpha)*j) = M*a_T: a_T = g*sin(alpha)",
        "tests/data/readability/truck-incline.toml",
        "x''",
        "g*sin(alpha)",
    ),
    case(
        "truck on a grade N",
        "(6.26e): N = M*g*cos(alpha)",
        "tests/data/readability/truck-incline.toml",
        "N",
        "M*g*cos(alpha)",
    ),
    // --- linked particles (issue 13): the double pendulum, d = phi1 - phi2 ----------------
    // (6.4) for each bob, B's acceleration A's plus its own about A; the textbook solves
    // (m1 + m2)*l1*phi1'' + m2*l2*(phi2''*cos(d) + phi2'^2*sin(d)) + (m1 + m2)*g*sin(phi1) = 0 and
    // l2*phi2'' + l1*(phi1''*cos(d) - phi1'^2*sin(d)) + g*sin(phi2) = 0 with the determinant
    // l1*l2*(m1 + m2*sin(d)^2), then the tensions from the bobs' e_r components.
    case(
        "double pendulum phi1''",
        "(6.4) twice: phi1'' = (m2*g*sin(phi2)*cos(d) - m2*sin(d)*(l1*phi1'^2*cos(d) + l2*phi2'^2) - (m1 + m2)*g*sin(phi1))/(l1*(m1 + m2*sin(d)^2))",
        "examples/double-pendulum.toml",
        "phi1''",
        "(m2*g*sin(phi2)*cos(phi1 - phi2) - m2*sin(phi1 - phi2)*(l1*phi1'^2*cos(phi1 - phi2) + l2*phi2'^2) - (m1 + m2)*g*sin(phi1))/(l1*(m1 + m2*sin(phi1 - phi2)^2))",
    ),
    case(
        "double pendulum phi2''",
        "(6.4) twice: phi2'' = sin(d)*((m1 + m2)*(l1*phi1'^2 + g*cos(phi1)) + m2*l2*phi2'^2*cos(d))/(l2*(m1 + m2*sin(d)^2))",
        "examples/double-pendulum.toml",
        "phi2''",
        "sin(phi1 - phi2)*((m1 + m2)*(l1*phi1'^2 + g*cos(phi1)) + m2*l2*phi2'^2*cos(phi1 - phi2))/(l2*(m1 + m2*sin(phi1 - phi2)^2))",
    ),
    case(
        "double pendulum T2",
        "(6.4), B's e_r component: T2 = m2*(l2*phi2'^2 + l1*phi1'^2*cos(d) + g*cos(phi2) + l1*phi1''*sin(d)), phi1'' above",
        "examples/double-pendulum.toml",
        "T2",
        "m1*m2*(l2*phi2'^2 + (l1*phi1'^2 + g*cos(phi1))*cos(phi1 - phi2))/(m1 + m2*sin(phi1 - phi2)^2)",
    ),
    case(
        "double pendulum T1",
        "(6.4), A's e_r component: T1 = m1*(l1*phi1'^2 + g*cos(phi1)) + T2*cos(d), T2 above",
        "examples/double-pendulum.toml",
        "T1",
        "m1*(l1*phi1'^2 + g*cos(phi1)) + m1*m2*(l2*phi2'^2 + (l1*phi1'^2 + g*cos(phi1))*cos(phi1 - phi2))*cos(phi1 - phi2)/(m1 + m2*sin(phi1 - phi2)^2)",
    ),
];

/// One case, derived and measured.
struct Row {
    name: &'static str,
    chapter: &'static str,
    motus: Expr,
    textbook: Expr,
    /// The textbook form as written in [`CASES`].
    written: &'static str,
}

fn rows() -> Vec<Row> {
    CASES
        .iter()
        .map(|c| {
            let model = load(c.model).unwrap_or_else(|e| panic!("{}: {e:?}", c.model));
            let eom = derive_model(&model).unwrap_or_else(|e| panic!("{}: {e:?}", c.model));
            let equation =
                eom.equations.iter().find(|e| e.coordinate.derivative().derivative().to_string() == c.result);
            let motus = match equation {
                Some(e) => e.rhs.clone(),
                None => eom
                    .reactions
                    .iter()
                    .find(|r| r.name.to_string() == c.result)
                    .unwrap_or_else(|| panic!("{}: no result {}", c.name, c.result))
                    .expr
                    .clone(),
            };
            let textbook = parse(c.textbook).unwrap_or_else(|e| panic!("{}: {e:?}", c.name));
            let positive = &model.problem.assumptions;
            assert!(motus.equivalent(&textbook, positive), "{}: motus {motus} is not {textbook}", c.name);
            numeric_agreement(&motus, &textbook, positive)
                .unwrap_or_else(|e| panic!("{}: the normal form says {motus} = {textbook}; {e}", c.name));
            Row { name: c.name, chapter: c.chapter, motus, textbook, written: c.textbook }
        })
        .collect()
}

#[test]
fn the_cases_are_many_and_distinct() {
    assert!(CASES.len() >= 40, "{} cases", CASES.len());
    let names: BTreeSet<&str> = CASES.iter().map(|c| c.name).collect();
    assert_eq!(names.len(), CASES.len(), "case names repeat");
    for awaiting in AWAITING_SHORTER {
        assert!(names.contains(awaiting), "AWAITING_SHORTER names {awaiting:?}, which is not a case");
    }
    // every chapter reference names an equation by its number and writes it out
    for c in CASES {
        assert!(c.chapter.starts_with('(') || c.chapter.starts_with("Fig."), "{}: {}", c.name, c.chapter);
        assert!(c.chapter.contains(':') && c.chapter.contains('='), "{}: write the equation out", c.name);
    }
}

/// Every result is its textbook form, and exactly the cases of [`AWAITING_SHORTER`] are longer.
#[test]
fn results_are_the_textbook_forms_and_no_longer() {
    let rows = rows();
    let longer: BTreeSet<&str> = rows
        .iter()
        .filter(|r| r.motus.operation_count() > r.textbook.operation_count())
        .map(|r| r.name)
        .collect();
    let awaiting: BTreeSet<&str> = AWAITING_SHORTER.iter().copied().collect();
    let now_short: Vec<String> =
        awaiting.difference(&longer).map(|n| format!("remove {n:?} from AWAITING_SHORTER")).collect();
    let newly_long: Vec<String> = rows
        .iter()
        .filter(|r| longer.contains(r.name) && !awaiting.contains(r.name))
        .map(|r| {
            format!(
                "{}: motus {} ({}) is longer than the textbook's {} ({})",
                r.name,
                r.motus,
                r.motus.operation_count(),
                r.textbook,
                r.textbook.operation_count()
            )
        })
        .collect();
    assert!(now_short.is_empty() && newly_long.is_empty(), "{}", [now_short, newly_long].concat().join("\n"));
}

const DOC: &str = "docs/readability.md";

fn doc(rows: &[Row]) -> String {
    let mut s = String::from(
        "# Readability: motus against the textbook\n\n\
         Each derived result of `tests/readability.rs` next to the form the chapter prints (or the\n\
         form derived by hand from the chapter's equation cited), with the operation count of\n\
         each (`Expr::operation_count`: every `+ - * / ^` of the printed form, every unary minus\n\
         and every function call; `sqrt` is a call). The test asserts that the two are\n\
         equivalent (normal form and values at random points) and that motus's count is no\n\
         larger, except for the cases it lists as awaiting a shorter form (marked *awaiting*).\n\
         The textbook form is shown as the test writes it; its count is that of motus's printing\n\
         of it (the same operations, in motus's order).\n\n\
         Generated by `MOTUS_WRITE_COUNTS=1 cargo test --test readability`; the test fails when\n\
         this page is not current.\n\n",
    );
    let shorter = rows.iter().filter(|r| r.motus.operation_count() <= r.textbook.operation_count()).count();
    s.push_str(&format!(
        "{shorter} of {} results are no longer than the textbook's; motus's total is {} operations, the \
         textbook's {}.\n\n",
        rows.len(),
        rows.iter().map(|r| r.motus.operation_count()).sum::<usize>(),
        rows.iter().map(|r| r.textbook.operation_count()).sum::<usize>()
    ));
    s.push_str("| case | chapter | motus | ops | textbook | ops |\n|---|---|---|---:|---|---:|\n");
    for r in rows {
        let awaiting = if AWAITING_SHORTER.contains(&r.name) { " *awaiting*" } else { "" };
        s.push_str(&format!(
            "| {}{awaiting} | `{}` | `{}` | {} | `{}` | {} |\n",
            r.name,
            r.chapter.replace('|', "\\|"),
            r.motus,
            r.motus.operation_count(),
            r.written,
            r.textbook.operation_count()
        ));
    }
    s
}

#[test]
fn the_doc_is_current() {
    let text = doc(&rows());
    if std::env::var_os("MOTUS_WRITE_COUNTS").is_some() {
        std::fs::write(DOC, &text).unwrap_or_else(|e| panic!("{DOC}: {e}"));
        return;
    }
    let written = std::fs::read_to_string(DOC).unwrap_or_else(|e| panic!("{DOC}: {e}"));
    assert!(
        written == text,
        "{DOC} is not current: rewrite it with `MOTUS_WRITE_COUNTS=1 cargo test --test readability`"
    );
}
