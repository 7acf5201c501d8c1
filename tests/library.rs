//! The library API (`motus::Model`, `Settings`, `Trajectory`, `Error`) against closed forms
//! and against the command line's engine it shares (the same rows, bit for bit).

use motus::{Error, Method, Model, Settings};

const PROJECTILE: &str = r#"
name = "projectile"
[parameters]
m = 1.0
g = 9.81
[coordinates]
system = "cartesian"
fixed = { x = "0", z = "0" }
[forces]
weight = "-m*g*j"
[initial]
y = 0.0
"y'" = 20.0
"#;

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn data(name: &str) -> String {
    format!("{}/tests/data/library/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// y'' = -g from y = 0, y' = v0: y = v0 t - g t^2/2 at every row, the landing at 2 v0/g.
#[test]
fn a_projectile_follows_its_closed_form_and_stops_when_it_lands() {
    let model = Model::from_toml(PROJECTILE).unwrap();
    let run = model.simulate(&Settings::default().t_end(10.0).dt(0.125).stop_when("y < 0")).unwrap();
    assert_eq!(run.names(), ["t", "y", "y'"]);
    let (v0, g) = (20.0, 9.81);
    let (t, y, v) = (run.t(), run.column("y").unwrap(), run.column("y'").unwrap());
    assert_eq!(run.len(), t.len());
    for i in 0..run.len() {
        assert!((y[i] - (v0 * t[i] - g * t[i] * t[i] / 2.0)).abs() < 1e-9, "y at t = {}", t[i]);
        assert!((v[i] - (v0 - g * t[i])).abs() < 1e-9, "y' at t = {}", t[i]);
    }
    let stop = run.stop.as_ref().expect("it lands");
    assert_eq!((stop.condition.as_str(), stop.index), ("y < 0", 0));
    assert!((stop.t - 2.0 * v0 / g).abs() < 1e-9, "{} vs {}", stop.t, 2.0 * v0 / g);
    assert_eq!(*t.last().unwrap(), stop.t, "the last row is at the stop");
    // the grid before the stop: 0.125 apart
    assert_eq!(t[1], 0.125);
    assert_eq!(run.len(), (stop.t / 0.125).ceil() as usize + 1);
    assert!(run.stats.accepted > 0 && run.stats.rhs_evaluations > run.stats.accepted);
}

/// Overrides: a parameter (g) and an initial rate move the landing time to 2 v0/g.
#[test]
fn parameters_and_initial_values_are_set_per_run() {
    let compiled = Model::from_toml(PROJECTILE).unwrap().compile().unwrap();
    for (g, v0) in [(9.81, 20.0), (1.62, 20.0), (9.81, 5.0), (24.8, 33.0)] {
        let settings = Settings::default().t_end(50.0).stop_when("y < 0").set("g", g).set("y'", v0);
        let stop = compiled.simulate(&settings).unwrap().stop.unwrap();
        assert!((stop.t - 2.0 * v0 / g).abs() < 1e-9 * (2.0 * v0 / g), "g = {g}, v0 = {v0}: {}", stop.t);
    }
    // an unknown name is refused with a suggestion
    let e = compiled.simulate(&Settings::default().set("gg", 1.0)).unwrap_err();
    assert!(matches!(e, Error::Settings { .. }), "{e:?}");
    assert!(
        e.to_string().contains("`gg` is neither a parameter") && e.to_string().contains("did you mean `g`?"),
        "{e}"
    );
}

/// The library and `cli::simulate` run the same engine: the same rows bit for bit, with the
/// model's own `[simulate]` (t_end = 10, stop_when = "y < 0") in both.
#[test]
fn the_library_and_the_command_line_give_the_same_rows() {
    let path = example("projectile-drag.toml");
    let run = Model::load(&path).unwrap().simulate(&Settings::default().dt(0.05).native(false)).unwrap();
    let model = motus::model::load(&path).unwrap();
    let settings = motus::cli::simulate::Settings {
        t0: 0.0,
        t_end: 10.0,
        dt: Some(0.05),
        method: Method::Dop853,
        rtol: 1e-10,
        atol: 1e-12,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    };
    let cli = motus::cli::simulate::simulate(&model, &settings).unwrap();
    assert_eq!(run.names(), cli.columns.as_slice());
    assert_eq!(run.len(), cli.rows.len());
    for (i, row) in cli.rows.iter().enumerate() {
        assert_eq!(&run.row(i).unwrap(), row, "row {i}");
    }
    let (t, condition) = cli.stop.unwrap();
    let stop = run.stop.unwrap();
    assert_eq!((stop.t, stop.condition), (t, condition));
    assert_eq!(run.stats, cli.solution.stats);
}

/// A prescribed motion (dimension 0, solved by motus-ode's own dimension-0 path): x = A
/// sin(w t) held by F = -m A w^2 sin(w t), which reaches -1 at sin(w t) = 1/(m A w^2).
#[test]
fn a_prescribed_motion_has_its_reactions_and_its_stop() {
    let src = "[parameters]\nm = 2.0\nA = 0.5\nw = 3.0\n[coordinates]\nsystem = \"cartesian\"\nfixed = { x = \"A*sin(w*t)\", y = \"0\", z = \"0\" }\n[unknowns]\nF = \"holding force\"\nFy = \"side\"\nFz = \"vertical\"\n[forces]\nhold = \"F*i + Fy*j + Fz*k\"\n";
    let model = Model::from_toml(src).unwrap();
    let run = model.simulate(&Settings::default().t_end(2.0).dt(0.01)).unwrap();
    assert_eq!(run.names(), ["t", "F", "Fy", "Fz"]);
    assert_eq!(run.len(), 201);
    for (t, f) in run.t().iter().zip(run.column("F").unwrap()) {
        assert!((f - (-2.0 * 0.5 * 9.0 * (3.0 * t).sin())).abs() < 1e-12, "F at t = {t}");
    }
    assert_eq!(run.stats, motus::Stats::default(), "nothing integrated");
    let run = model.simulate(&Settings::default().t_end(2.0).dt(0.1).stop_when("F < -1")).unwrap();
    let stop = run.stop.clone().unwrap();
    let exact = (1.0f64 / 9.0).asin() / 3.0;
    assert!((stop.t - exact).abs() <= 4.0 * f64::EPSILON * exact, "{} vs {exact}", stop.t);
    assert!(*run.column("F").unwrap().last().unwrap() < -1.0);
}

/// `?` on a model error keeps the place: `Display` names file:line:column, and
/// `location()` gives it as data (the `gg` of `weight = "-m*gg*j"`).
#[test]
fn errors_keep_the_file_line_and_column() {
    let path = data("typo.toml");
    let e = Model::load(&path).and_then(|m| m.derive().map(|_| ())).expect_err("`gg` is not a parameter");
    let at = e.location().expect("a located error");
    let text = std::fs::read_to_string(&path).unwrap();
    let line = text.lines().nth(at.line - 1).unwrap();
    assert_eq!(&line[at.column - 1..at.column + 1], "gg", "{at}: {line}");
    assert_eq!(at.file, path);
    let shown = e.to_string();
    assert!(shown.contains(&format!("{path}:{}:{}", at.line, at.column)), "{shown}");
    assert!(shown.contains("gg"), "{shown}");

    // a [simulate] value out of range: the message, and the place of the value
    let e = Model::load(data("bad-rtol.toml")).unwrap().simulate(&Settings::default()).unwrap_err();
    let at = e.location().expect("the value's place");
    assert_eq!((at.line, at.column), (18, 8), "rtol = 5.0 is on line 18");
    assert_eq!(
        e.to_string(),
        format!(
            "{}:18:8: [simulate] rtol = 5: a relative tolerance must be between 2.2e-15 (10 machine epsilons) and 1, e.g. 1e-8",
            data("bad-rtol.toml")
        )
    );
    // an override out of range names the setting
    let e = Model::from_toml(PROJECTILE).unwrap().simulate(&Settings::default().atol(-1.0)).unwrap_err();
    assert_eq!(e.location(), None);
    assert!(e.to_string().starts_with("atol = -1: an absolute tolerance must be positive"), "{e}");
    // a stop condition that does not read names the setting, not a flag
    let e = Model::from_toml(PROJECTILE).unwrap().simulate(&Settings::default().stop_when("y")).unwrap_err();
    assert!(e.to_string().starts_with("stop_when \"y\": expected a comparison"), "{e}");
}

/// The method and the engine are the caller's: Dopri5 on the interpreter and natively give
/// the same numbers, the closed form to the tolerance.
#[test]
fn method_and_engine_overrides() {
    let model = Model::from_toml(PROJECTILE).unwrap();
    let base = Settings::default().t_end(2.0).dt(0.5).method(Method::Dopri5).rtol(1e-12);
    let interpreted = model.simulate(&base.clone().native(false)).unwrap();
    if motus::cli::simulate::NATIVE_BY_DEFAULT {
        assert_eq!(interpreted, model.simulate(&base.clone().native(true)).unwrap());
    }
    let y = interpreted.column("y").unwrap();
    assert!((y[4] - (20.0 * 2.0 - 9.81 * 2.0)).abs() < 1e-9, "{}", y[4]);
    // max_steps is honoured
    let e = model.simulate(&base.max_steps(1).dt(0.0)).unwrap_err();
    assert!(matches!(e, Error::Solve(_)), "{e:?}");
}
