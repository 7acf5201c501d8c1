//! Frames within frames in simulation (issue 18).
//!
//! The centrifuge alone (examples/centrifuge-on-earth.toml with `Omega = 0`): a ball at
//! rest in the centrifuge at the wall radius `a`, tossed upward, moves by
//! `x'' = omega^2*x + 2*omega*y'`, `y'' = omega^2*y - 2*omega*x'`, `z'' = -g`; the Coriolis
//! term does no work, so `x'^2 + y'^2 - omega^2*(x^2 + y^2)` keeps its starting value
//! `-omega^2*a^2`: `x'^2 + y'^2 = omega^2*(r^2 - a^2)` along the run.
//!
//! The gun on the ship (examples/ship-gun.toml): fired southward at elevation `alpha` with
//! muzzle speed `V` from a ship steaming east, the lateral deflection relative to the ship at
//! impact (the run stops at `z < 0`) is (6.117)
//! `y* = -(4*Omega*V^3/g^2)*sin(alpha)^2*(cos(lambda)*sin(alpha)/3 + sin(lambda)*cos(alpha))`
//! to first order in `Omega`: the simulation (exact in `Omega`) differs from it by a relative
//! amount of the order of `V*Omega/g`.

mod common;
use common::{example, motus};

/// The rows of `motus simulate` of example `name` with `--set` values `set`, by column.
fn run(name: &str, set: &[(&str, f64)]) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = example(name);
    let sets: Vec<String> = set.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let mut args = vec!["simulate", path.as_str()];
    for s in &sets {
        args.extend(["--set", s.as_str()]);
    }
    let (code, out, err) = motus(&args);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let columns: Vec<String> = lines.next().expect("a header").split(',').map(str::to_owned).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect()).collect();
    (columns, rows)
}

fn column(columns: &[String], name: &str) -> usize {
    columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn the_centrifuge_alone_keeps_x_rate_squared_plus_y_rate_squared_equal_to_omega_squared_r_squared_minus_a_squared()
 {
    let (omega, a) = (1.2, 4.0); // the example's values
    let (columns, rows) = run("centrifuge-on-earth.toml", &[("Omega", 0.0)]);
    let [x, xd, y, yd] = ["x", "x'", "y", "y'"].map(|n| column(&columns, n));
    assert!(rows.len() > 50, "{} rows", rows.len());
    assert_eq!(
        (rows[0][x], rows[0][y], rows[0][xd], rows[0][yd]),
        (a, 0.0, 0.0, 0.0),
        "from rest at the wall"
    );
    let scale = omega * omega * a * a;
    let mut worst: f64 = 0.0;
    for r in &rows {
        let lhs = r[xd] * r[xd] + r[yd] * r[yd];
        let rhs = omega * omega * (r[x] * r[x] + r[y] * r[y] - a * a);
        worst = worst.max((lhs - rhs).abs() / scale);
    }
    // the ball flies outward: the relation is tested where it is far from 0 = 0
    let last = rows.last().expect("rows");
    assert!(last[x].hypot(last[y]) > 1.2 * a, "r = {}", last[x].hypot(last[y]));
    assert!(worst < 1e-6, "worst relative departure {worst}");
}

const G: f64 = 32.174; // ft/s^2, the example's
const OMEGA: f64 = 7.292e-5;

/// (6.117), as the chapter writes it.
fn deflection_6_117(v: f64, alpha: f64, lambda: f64) -> f64 {
    -(4.0 * OMEGA * v.powi(3) / (G * G))
        * alpha.sin().powi(2)
        * (lambda.cos() * alpha.sin() / 3.0 + lambda.sin() * alpha.cos())
}

/// The simulated lateral deflection at impact, and (6.117).
fn deflection(v: f64, alpha_deg: f64, lambda_deg: f64) -> (f64, f64) {
    let (alpha, lambda) = (alpha_deg.to_radians(), lambda_deg.to_radians());
    let (columns, rows) = run("ship-gun.toml", &[("V", v), ("alpha", alpha), ("lambda", lambda)]);
    let (y, z) = (column(&columns, "y"), column(&columns, "z"));
    let last = rows.last().expect("rows");
    // stopped at impact: z back to 0 (within the event's tolerance, feet)
    assert!(last[z].abs() < 1e-6, "z = {} at the last row", last[z]);
    (last[y], deflection_6_117(v, alpha, lambda))
}

#[test]
fn the_shell_from_the_ship_is_deflected_as_6_117_says() {
    for (v, alpha) in [(1800.0, 13.0), (2650.0, 10.0)] {
        let order = v * OMEGA / G;
        for lambda in [50.0, -50.0] {
            let (sim, formula) = deflection(v, alpha, lambda);
            // (about 3e-4 here: a twentieth of V*Omega/g)
            let relative = ((sim - formula) / formula).abs();
            assert!(
                relative < order,
                "V = {v}, alpha = {alpha}, lambda = {lambda}: simulated {sim} ft, (6.117) {formula} ft, relative {relative} (V*Omega/g = {order})"
            );
            // west (negative y) in the north, east in the south
            assert_eq!(sim < 0.0, lambda > 0.0, "{sim}");
        }
    }
}

#[test]
fn the_chapter_figures_for_the_12_inch_gun() {
    // V = 1800 ft/s, 13 deg: (6.117) as written gives about 22 yd west at 50 N and 19 yd
    // east at 50 S (the chapter's prose names the two figures the other way round), 41 yd
    // between them
    let (north, _) = deflection(1800.0, 13.0, 50.0);
    let (south, _) = deflection(1800.0, 13.0, -50.0);
    let yards = |ft: f64| (ft / 3.0).round();
    assert_eq!((yards(north), yards(south)), (-22.0, 19.0), "{north} ft, {south} ft");
    assert_eq!(yards(south - north), 41.0, "{} ft between", south - north);
}
