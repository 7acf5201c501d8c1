//! A `Compiled` model compiles its equations once for many runs, in every form: the explicit
//! one, the mass-matrix form and a model with `[constraints]` (counted by
//! `Compiled::compilations`, not timed), and each reused run gives the bits of a fresh
//! `Model::simulate` at the same values. Also `Compiled::rhs` takes its system from the same
//! pool, and `Rhs::eval` names the slice of the wrong length.

use motus::{Compiled, Form, Model, Settings};

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Every column of `a` and `b`, bit for bit.
fn same_bits(a: &motus::Trajectory, b: &motus::Trajectory, what: &str) {
    assert_eq!(a.names(), b.names(), "{what}");
    assert!(a.len() > 1, "{what}: a run of one row compares nothing");
    for name in a.names() {
        let (x, y) = (a.column(name).unwrap(), b.column(name).unwrap());
        assert_eq!(x.len(), y.len(), "{what}: {name}");
        for (i, (u, v)) in x.iter().zip(y).enumerate() {
            assert_eq!(u.to_bits(), v.to_bits(), "{what}: {name} at row {i}: {u} against {v}");
        }
    }
}

/// Runs `settings` on `compiled` one after the other: the first compiles, the others rebind;
/// each equals a fresh derive + compile + solve of the same settings.
fn reused_runs_equal_fresh_ones(model: &Model, compiled: &Compiled, form: Form, settings: &[Settings]) {
    for (i, s) in settings.iter().enumerate() {
        let reused = compiled.simulate(s).unwrap();
        assert_eq!(compiled.compilations(), 1, "run {i} of {}: compiled again", model.name());
        let fresh = model.simulate(&s.clone().form(form)).unwrap();
        same_bits(&reused, &fresh, &format!("{} run {i}", model.name()));
    }
}

#[test]
fn the_explicit_form_compiles_once_for_runs_at_other_values() {
    let model = Model::load(example("pendulum-cylindrical.toml")).unwrap();
    let compiled = model.compile_form(Form::Explicit).unwrap();
    assert!(!compiled.is_mass_matrix());
    assert_eq!(compiled.compilations(), 0, "compile() derives; the first run compiles");
    let base = Settings::default().t_end(2.0).dt(0.05);
    let runs = [base.clone(), base.clone().set("phi", 2.5), base.clone().set("l", 3.0).set("phi'", 0.3)];
    reused_runs_equal_fresh_ones(&model, &compiled, Form::Explicit, &runs);
}

#[test]
fn the_mass_matrix_form_compiles_once_for_runs_at_other_values() {
    let model = Model::load(example("double-pendulum.toml")).unwrap();
    let compiled = model.compile_form(Form::MassMatrix).unwrap();
    assert!(compiled.is_mass_matrix());
    let base = Settings::default().t_end(1.0).dt(0.05);
    let runs = [
        base.clone(),
        base.clone().set("l1", 1.5).set("m2", 2.0),
        base.clone().set("g", 1.62),
        // back to the first values: the prelude of every tape runs again
        base.clone(),
    ];
    reused_runs_equal_fresh_ones(&model, &compiled, Form::MassMatrix, &runs);
    // on the interpreter too (another engine: one more compilation, then reuse)
    let interpreted: Vec<Settings> = runs.iter().map(|s| s.clone().native(false)).collect();
    for (i, s) in interpreted.iter().enumerate() {
        let reused = compiled.simulate(s).unwrap();
        let fresh = model.simulate(&s.clone().form(Form::MassMatrix)).unwrap();
        same_bits(&reused, &fresh, &format!("interpreted run {i}"));
    }
    // (native code is the default where the build has the JIT on a host Cranelift supports)
    let native = cfg!(all(feature = "jit", any(target_arch = "x86_64", target_arch = "aarch64")));
    let engines = if native { 2 } else { 1 };
    assert_eq!(compiled.compilations(), engines);
}

#[test]
fn a_model_with_constraints_compiles_once_and_projects_each_initial_state() {
    let model = Model::load(example("bead-hoop-implicit.toml")).unwrap();
    let compiled = model.compile().unwrap();
    let base = Settings::default().t_end(1.0).dt(0.05);
    // the initial r and z follow a (written as a*sin(0.5), a*cos(0.5)); a z off the hoop is
    // projected back onto it at the start of its run, as a fresh run does
    let runs = [base.clone(), base.clone().set("a", 0.8), base.clone().set("Omega", 3.0).set("z", 0.5)];
    reused_runs_equal_fresh_ones(&model, &compiled, Form::Auto, &runs);
    let on_hoop = compiled.simulate(&runs[1]).unwrap();
    let (r, z) = (on_hoop.column("r").unwrap(), on_hoop.column("z").unwrap());
    for (r, z) in r.iter().zip(z) {
        assert!((r * r + z * z - 0.64).abs() < 1e-9, "(r, z) = ({r}, {z}) is off the hoop of a = 0.8");
    }
}

#[test]
fn other_stop_conditions_compile_again_and_are_then_reused() {
    let model = Model::load(example("pendulum-cylindrical.toml")).unwrap();
    let compiled = model.compile().unwrap();
    let stopping = Settings::default().t_end(10.0).set("phi", 1.0).stop_when("phi < 0");
    let first = compiled.simulate(&stopping).unwrap();
    let again = compiled.simulate(&stopping.clone().set("phi", 0.5)).unwrap();
    assert_eq!(compiled.compilations(), 1);
    let (a, b) = (first.stop.as_ref().unwrap(), again.stop.as_ref().unwrap());
    assert_eq!((a.index, a.condition.as_str()), (0, "phi < 0"));
    assert_eq!((b.index, b.condition.as_str()), (0, "phi < 0"));
    // a quarter period of phi'' = -(g/l) sin(phi) (6.67b): longer at the larger amplitude
    assert!(a.t > b.t && b.t > 0.0);
    compiled.simulate(&Settings::default().t_end(1.0)).unwrap();
    assert_eq!(compiled.compilations(), 2, "the model's own (no) stop conditions are another system");
}

#[test]
fn rhs_takes_a_compiled_system_from_the_pool_and_gives_it_back() {
    let model = Model::load(example("double-pendulum.toml")).unwrap();
    let compiled = model.compile_form(Form::MassMatrix).unwrap();
    let y = {
        let rhs = compiled.rhs(&Settings::default()).unwrap();
        rhs.y0().to_vec()
    };
    let mut dy = vec![0.0; y.len()];
    for l1 in [1.0, 2.0, 3.0] {
        let rhs = compiled.rhs(&Settings::default().set("l1", l1)).unwrap();
        rhs.eval(0.0, &y, &mut dy).unwrap();
        // the same numbers as an Rhs of a fresh model at l1
        let fresh = model.rhs(&Settings::default().set("l1", l1).form(Form::MassMatrix)).unwrap();
        let mut expected = vec![0.0; y.len()];
        fresh.eval(0.0, &y, &mut expected).unwrap();
        assert_eq!(dy, expected, "l1 = {l1}");
    }
    assert_eq!(compiled.compilations(), 1);
}

#[test]
fn rhs_names_the_slice_whose_length_is_wrong() {
    let compiled = Model::load(example("pendulum-cylindrical.toml")).unwrap().compile().unwrap();
    let rhs = compiled.rhs(&Settings::default()).unwrap();
    let (y, mut dy, mut short) = (vec![0.1, 0.0], vec![0.0; 2], vec![0.0; 1]);
    let e = rhs.eval(0.0, &y, &mut short).unwrap_err().to_string();
    assert!(e.contains("dy has 1 entries, not the 2 of the state"), "{e}");
    let e = rhs.eval(0.0, &y[..1], &mut dy).unwrap_err().to_string();
    assert!(e.contains("y has 1 entries, not the 2 of the state"), "{e}");
    rhs.eval(0.0, &y, &mut dy).unwrap();
    // (6.67b): phi'' = -(g/l) sin(phi), g = 9.81, l = 2
    assert_eq!(dy[0], 0.0);
    assert!((dy[1] + 9.81 / 2.0 * 0.1f64.sin()).abs() < 1e-12, "phi'' = {}", dy[1]);
}
