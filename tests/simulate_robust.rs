//! `motus simulate` never panics on bad numbers: every bundled model, with each parameter in
//! turn set to zero, a negative, a huge and a tiny value (and the stiff methods too), either
//! solves or returns an error that names the file — a division by zero in the equations is a
//! reported non-finite right-hand side, not a crash or a silent NaN trajectory.

use motus::cli::simulate::{Settings, simulate};
use motus::model::load;
use motus_ode::Method;

mod common;
use common::{bundled_models, example, motus};

/// Short, bounded runs: 0.05 s on a grid of 0.01.
fn short(method: Method) -> Settings {
    Settings {
        t0: 0.0,
        t_end: 0.05,
        dt: Some(0.01),
        method,
        rtol: 1e-8,
        atol: 1e-10,
        max_steps: 2000,
        max_step: None,
        jit: false,
    }
}

#[test]
fn bad_parameter_values_are_errors_not_panics() {
    let mut solved = 0;
    let mut failed = 0;
    for path in bundled_models() {
        let model = load(&path).expect("a bundled model reads");
        let n = model.parameters.len();
        for (k, method) in [(0, Method::Dop853), (1, Method::Radau5), (2, Method::Bdf)] {
            for i in 0..n {
                for value in [0.0, -1.5, 1e300, 1e-300] {
                    // a third of the combinations per method keeps the test short
                    if (i + k) % 3 != 0 && method != Method::Dop853 {
                        continue;
                    }
                    let mut m = model.clone();
                    m.parameters[i].value = value;
                    let settings = short(method);
                    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| simulate(&m, &settings))) {
                        Ok(Ok(tr)) => {
                            // a trajectory that is returned is finite
                            for row in &tr.rows {
                                assert!(
                                    row.iter().all(|v| v.is_finite()),
                                    "{}: {} = {value}: non-finite row {row:?}",
                                    path.display(),
                                    m.parameters[i].symbol
                                );
                            }
                            solved += 1;
                        }
                        Ok(Err(e)) => {
                            let text = format!("{e:#}");
                            assert!(text.contains("examples/") || text.contains(".toml"), "{text}");
                            failed += 1;
                        }
                        Err(_) => panic!(
                            "{}: {} = {value} with {method:?} panicked",
                            path.display(),
                            m.parameters[i].symbol
                        ),
                    }
                }
            }
        }
    }
    assert!(solved > 100 && failed > 10, "solved {solved}, failed {failed}");
}

/// A reaction that overflows along the trajectory is reported with its name and the time.
#[test]
fn a_non_finite_reaction_is_an_error() {
    let mut m = load("examples/relativistic-tube.toml").unwrap();
    m.parameters.iter_mut().find(|p| p.symbol.name() == "m0").unwrap().value = 1e300;
    let settings = short(Method::Dop853);
    let e = format!("{:#}", simulate(&m, &settings).unwrap_err());
    assert!(
        e.starts_with("examples/relativistic-tube.toml: the reaction `N` is not finite at t = 0 (inf)"),
        "{e}"
    );
}

/// Radau5's order-3 interpolant is not silently passed off as rtol-accurate.
#[test]
fn radau5_grid_output_carries_a_note() {
    let (code, _, err) = motus(&["simulate", &example("projectile-stokes.toml"), "--method", "radau5"]);
    assert_eq!(code, 0);
    assert!(err.contains("note: radau5 interpolates between its steps with order 3"), "{err}");
    let (code, _, err) = motus(&["simulate", &example("projectile-stokes.toml"), "--method", "bdf"]);
    assert_eq!(code, 0);
    assert!(common::stop_note(&err, "y < 0").is_some(), "{err}");
}

/// A prescribed motion (every coordinate fixed) has nothing to integrate: the reactions are
/// tabulated in `t`, and a stop condition on them is located by bisection.
#[test]
fn prescribed_motion_tabulates_the_reactions() {
    let (code, out, err) = motus(&["simulate", &example("rocket-sled.toml"), "--t-end", "1", "--dt", "0.5"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(
        out, "t,F_x,F_y,F_z\n0.0,11.0,7.0,0.0\n0.5,11.0,7.0,0.0\n1.0,11.0,7.0,0.0\n",
        "(6.6c) at every t"
    );
    // x = A*sin(w*t) held by the force F*i: F = -m*A*w^2*sin(w*t) reaches -1 at sin(w*t) = 1/(m*A*w^2)
    let src = "[parameters]\nm = 2.0\nA = 0.5\nw = 3.0\n[coordinates]\nsystem = \"cartesian\"\nfixed = { x = \"A*sin(w*t)\", y = \"0\", z = \"0\" }\n[unknowns]\nF = \"holding force\"\nFy = \"side\"\nFz = \"vertical\"\n[forces]\nhold = \"F*i + Fy*j + Fz*k\"\n[simulate]\nt_end = 2.0\ndt = 0.1\nstop_when = \"F < -1\"\n";
    let model = motus::model::parse_model("held.toml", src).unwrap();
    let settings = Settings { t_end: 2.0, dt: Some(0.1), rtol: 1e-10, atol: 1e-12, ..short(Method::Dop853) };
    let tr = simulate(&model, &settings).unwrap();
    let (t, condition) = tr.stop.clone().expect("the condition fires");
    assert_eq!(condition, "F < -1");
    let exact = (1.0f64 / (2.0 * 0.5 * 9.0)).asin() / 3.0;
    assert!((t - exact).abs() <= 4.0 * f64::EPSILON * exact, "{t} vs {exact}");
    let last = tr.rows.last().unwrap();
    assert!(last[1] < -1.0 && last[1] > -1.0 - 1e-12, "the last row is at the event: {last:?}");
}
