//! Simulation on the mass-matrix form `M(q) q'' = f(q, q')` (issue 14 item 2): the triple
//! pendulum of examples/triple-pendulum.toml integrated in both forms gives the same trajectory, and the
//! mass-matrix run conserves the energy
//! `E = sum_k m_k/2 (x_k'^2 + y_k'^2) - sum_k m_k g x_k` (`i` points down: the weight `m g i`
//! has the potential `-m g x`), each bob at `(x_k, y_k) = sum_{j<=k} l_j (cos phi_j, sin phi_j)`
//! (the chain of (6.4)'s relative positions).

use motus::{Form, Model, Settings};

fn triple() -> Model {
    Model::load(format!("{}/examples/triple-pendulum.toml", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The energy at row `i`, from the columns by name and the model's parameter values.
fn energy(run: &motus::Trajectory, model: &Model, i: usize) -> f64 {
    let p = |name: &str| model.parameters().into_iter().find(|(n, _)| n == name).unwrap().1;
    let g = p("g");
    let (mut x, mut y, mut vx, mut vy, mut e) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 1..=3 {
        let (m, l) = (p(&format!("m{k}")), p(&format!("l{k}")));
        let phi = run.column(&format!("phi{k}")).unwrap()[i];
        let rate = run.column(&format!("phi{k}'")).unwrap()[i];
        x += l * phi.cos();
        y += l * phi.sin();
        vx -= l * phi.sin() * rate;
        vy += l * phi.cos() * rate;
        e += m / 2.0 * (vx * vx + vy * vy) - m * g * x;
    }
    let _ = y;
    e
}

#[test]
fn both_forms_give_the_same_triple_pendulum_and_the_mass_matrix_run_keeps_its_energy() {
    let model = triple();
    assert!(model.compile().unwrap().is_mass_matrix(), "auto picks M q'' = f for the triple pendulum");
    let settings = Settings::default().t_end(10.0).dt(0.05).rtol(1e-12).atol(1e-12);
    let mass = model.simulate(&settings.clone().form(Form::MassMatrix)).unwrap();
    let explicit = model.simulate(&settings.clone().form(Form::Explicit)).unwrap();
    assert_eq!(mass.names(), explicit.names());
    assert_eq!(mass.names(), ["t", "phi1", "phi1'", "phi2", "phi2'", "phi3", "phi3'", "T1", "T2", "T3"]);
    assert_eq!(mass.len(), 201);
    // The motion is chaotic: the two forms round differently (1e-15), and the difference grows
    // from 1e-13 at t = 1 to 4e-10 at t = 7, then e-fold every ~0.3 s (2e-7 at t = 9), as any
    // perturbation of that size does. Compared up to t = 7, where the forms are the same to 1e-9.
    let compared = mass.t().iter().filter(|&&t| t <= 7.0).count();
    assert_eq!(compared, 141);
    let mut worst = (0.0f64, String::new());
    for name in mass.names() {
        let (a, b) = (mass.column(name).unwrap(), explicit.column(name).unwrap());
        for (i, (u, v)) in a.iter().zip(b).enumerate().take(compared) {
            // the tensions are tens of newtons: compared relative to their size
            let error = (u - v).abs() / v.abs().max(1.0);
            if error > worst.0 {
                worst = (error, format!("{name} at t = {}", mass.t()[i]));
            }
        }
    }
    assert!(worst.0 < 1e-9, "the forms differ by {:e} ({})", worst.0, worst.1);
    // the energy over 10 s, relative to its scale (|E| at the start)
    let e0 = energy(&mass, &model, 0);
    let drift = (0..mass.len()).map(|i| (energy(&mass, &model, i) - e0).abs()).fold(0.0, f64::max) / e0.abs();
    assert!(e0.abs() > 1.0, "E0 = {e0}");
    assert!(drift < 1e-9, "energy drift {drift:e} relative");
}

/// `motus simulate --form mass-matrix` writes the library's rows (the same engine), and the
/// form is a flag like derive's.
#[test]
fn the_command_line_takes_the_form() {
    let path = format!("{}/examples/triple-pendulum.toml", env!("CARGO_MANIFEST_DIR"));
    let args = [
        "motus",
        "simulate",
        &path,
        "--form",
        "mass-matrix",
        "--t-end",
        "1",
        "--dt",
        "0.25",
        "--interpreter",
    ];
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(args.iter().map(Into::into).collect(), &mut out, &mut err);
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
    let csv = String::from_utf8(out).unwrap();
    let run = triple()
        .simulate(&Settings::default().t_end(1.0).dt(0.25).native(false).form(Form::MassMatrix))
        .unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), run.names().join(","));
    for (i, line) in lines.enumerate() {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(row, run.row(i).unwrap(), "row {i}");
    }
    let bad = ["motus", "simulate", &path, "--form", "lagrange"];
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(bad.iter().map(Into::into).collect(), &mut out, &mut err);
    assert_eq!(code, 2);
    assert!(String::from_utf8_lossy(&err).contains("`lagrange` is not a form"));
}

/// A stop condition on a reaction in the mass-matrix form: the reactions need `q''`, solved
/// from `M q'' = f` inside the event too. The first tension's minimum in the explicit run is
/// where the mass-matrix run stops on `T1 < Tmin + margin`.
#[test]
fn a_stop_condition_on_a_reaction_in_the_mass_matrix_form() {
    let model = triple();
    let base = Settings::default().t_end(3.0).dt(0.01).rtol(1e-12).atol(1e-12);
    let explicit = model.simulate(&base.clone().form(Form::Explicit)).unwrap();
    let t1 = explicit.column("T1").unwrap();
    // a level the tension first crosses downwards somewhere in the run
    let level = (t1[0] + t1.iter().copied().fold(f64::INFINITY, f64::min)) / 2.0;
    let first = t1.iter().position(|&v| v < level).unwrap();
    let run =
        model.simulate(&base.clone().form(Form::MassMatrix).stop_when(format!("T1 < {level}"))).unwrap();
    let stop = run.stop.clone().expect("the tension falls below the level");
    let t = explicit.t();
    assert!(stop.t > t[first - 1] && stop.t <= t[first], "{} in ({}, {}]", stop.t, t[first - 1], t[first]);
    assert!(*run.column("T1").unwrap().last().unwrap() < level);
}
