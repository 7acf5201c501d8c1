//! `motus linearize MODEL --about POINT --model OUT.toml` (issue 15 item 3): the model file of
//! the linear equations reads back (derive) to the equations printed, by the normal form and at
//! random points; its runs agree with the full model's to second order in the amplitude; the
//! parameters, units, descriptions, signs, `[initial]` and `[simulate]` are carried over with
//! their strings escaped; the input is never overwritten and a failed run writes nothing.

mod common;

use common::temp_dir::TempDir;
use common::{assert_equiv, example, motus, p};
use motus::expr::{Assumptions, Expr, Symbol};

/// The right side printed for each `q''` by `motus linearize`.
fn printed(out: &str) -> Vec<(String, Expr)> {
    out.lines()
        .filter_map(|l| l.strip_prefix("  ")?.split_once("'' = "))
        .map(|(q, rhs)| (q.to_owned(), p(rhs)))
        .collect()
}

/// `motus derive FILE --format json`: the equations by coordinate.
fn derived(file: &str) -> (serde_json::Value, Vec<(String, Expr)>) {
    let (code, out, err) = motus(&["derive", file, "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""), "{file}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let eqs = v["equations"]
        .as_array()
        .expect("equations")
        .iter()
        .map(|e| (e["coordinate"].as_str().unwrap().to_owned(), p(e["rhs"].as_str().unwrap())))
        .collect();
    (v, eqs)
}

/// Integers as floats (`y = 0` and `y = 0.0` are one value), in every table below.
fn floats(v: &toml::Value) -> toml::Value {
    match v {
        toml::Value::Integer(i) => toml::Value::Float(*i as f64),
        toml::Value::Table(t) => toml::Value::Table(t.iter().map(|(k, v)| (k.clone(), floats(v))).collect()),
        toml::Value::Array(a) => toml::Value::Array(a.iter().map(floats).collect()),
        other => other.clone(),
    }
}

fn table(path: &str) -> toml::Table {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.parse().unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The parameters declared positive (all but `positive = false`) in a model file's table.
fn positive(model: &toml::Table) -> Assumptions {
    let params = model["parameters"].as_table().expect("[parameters]");
    Assumptions::positive(
        params
            .iter()
            .filter(|(_, v)| v.get("positive").and_then(|b| b.as_bool()) != Some(false))
            .map(|(k, _)| Symbol::new(k)),
    )
}

/// Linearise `model` about `about` into `dir/name`; the printed equations and the file's path.
fn linearize(dir: &TempDir, model: &str, about: &str, name: &str) -> (Vec<(String, Expr)>, String) {
    let out_path = dir.path(name);
    let (code, out, err) = motus(&["linearize", model, "--about", about, "--model", &out_path]);
    assert_eq!((code, err.as_str()), (0, ""), "{model} {about}: {out}");
    assert!(out.ends_with(&format!("model file: {out_path}\n")), "{out}");
    (printed(&out), out_path)
}

/// Each written model derives to exactly the equations printed (normal form, and values at
/// random points), coordinate by coordinate in the same order; the parameters (value, unit,
/// about, positive), `[initial]` and `[simulate]` of the input are in it unchanged.
#[test]
fn written_models_read_back_to_the_printed_equations() {
    let dir = TempDir::new("linearize-model", "read-back");
    let cases = [
        (example("pendulum-cylindrical.toml"), "phi=0"),
        (example("pendulum-cylindrical.toml"), "equilibrium:2"),
        (example("double-pendulum.toml"), "phi1=0,phi2=pi"),
        (example("pendulum-intrinsic.toml"), "equilibrium:1"),
        (example("slider-spring.toml"), "equilibrium:1"),
        ("tests/data/linearize/foucault-xy.toml".to_owned(), "x=0,y=0"),
        ("tests/data/linearize/strings.toml".to_owned(), "x=0"),
    ];
    for (n, (model, about)) in cases.iter().enumerate() {
        let (want, file) = linearize(&dir, model, about, &format!("lin{n}.toml"));
        assert!(!want.is_empty(), "{model}");
        let (_, got) = derived(&file);
        let written = table(&file);
        let input = table(model);
        let names = |e: &[(String, Expr)]| e.iter().map(|(q, _)| q.clone()).collect::<Vec<_>>();
        assert_eq!(names(&got), names(&want), "{model} {about}");
        for ((q, g), (_, w)) in got.iter().zip(&want) {
            assert_equiv(g, w, &positive(&input), &format!("{model} about {about}: {q}''"));
        }
        let (inp, out) = (input["parameters"].as_table().unwrap(), written["parameters"].as_table().unwrap());
        for (name, decl) in inp {
            let mut decl = floats(decl);
            if let Some(v) = decl.as_float() {
                // `m = 1.0` is written as the table `m = { value = 1.0 }`
                decl =
                    toml::Value::Table(toml::Table::from_iter([("value".to_owned(), toml::Value::Float(v))]));
            }
            assert_eq!(out.get(name).map(floats), Some(decl), "{model}: parameter {name}");
        }
        assert_eq!(
            written.get("initial").map(floats),
            input.get("initial").map(floats),
            "{model}: [initial]"
        );
        let numeric = |t: &toml::Table| {
            t.get("simulate").and_then(|s| s.as_table()).map(|s| {
                s.iter()
                    .filter(|(k, _)| *k != "stop_when")
                    .map(|(k, v)| (k.clone(), floats(v)))
                    .collect::<Vec<_>>()
            })
        };
        assert_eq!(numeric(&written), numeric(&input), "{model}: [simulate]");
    }
}

/// The strings of the model (name, source, descriptions, units) need escapes in TOML
/// (quotes, backslashes, a tab, non-ASCII): they read back as the input has them.
#[test]
fn strings_are_escaped_and_read_back() {
    let dir = TempDir::new("linearize-model", "strings");
    let model = "tests/data/linearize/strings.toml";
    let (_, file) = linearize(&dir, model, "x=0", "strings-lin.toml");
    let (v, _) = derived(&file);
    let input = table(model);
    let name = input["name"].as_str().unwrap();
    assert_eq!(v["model"].as_str(), Some(format!("{name} (linearised about x = 0)").as_str()));
    assert_eq!(v["source"].as_str(), input["source"].as_str());
    assert!(name.contains('"') && name.contains('\\') && name.contains('\t') && name.contains('✓'));
    let about = table(&file)["parameters"]["m"]["about"].as_str().map(str::to_owned);
    assert_eq!(about.as_deref(), Some("mass \"m\""));
}

/// `coordinate` over the run, from `motus simulate`'s CSV.
fn column(file: &str, sets: &[String], t_end: &str, coordinate: &str) -> Vec<f64> {
    let mut args = vec!["simulate", file, "--t-end", t_end, "--dt", "0.05"];
    for s in sets {
        args.extend(["--set", s.as_str()]);
    }
    let (code, out, err) = motus(&args);
    assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let at =
        header.iter().position(|h| *h == coordinate).unwrap_or_else(|| panic!("{coordinate} in {header:?}"));
    lines.map(|l| l.split(',').nth(at).unwrap().parse::<f64>().unwrap()).collect()
}

/// The largest difference of the full and the linear model's runs from the state `sets(eps)`.
fn gap(full: &str, linear: &str, sets: &dyn Fn(f64) -> Vec<String>, eps: f64, q: &str) -> f64 {
    let a = column(full, &sets(eps), "5", q);
    let b = column(linear, &sets(eps), "5", q);
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 90, "{} rows", a.len());
    a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// For small amplitude `eps` the runs of the full and the linear model differ by
/// O(eps^3) (relative O(eps^2): the first neglected terms are cubic): the gap over 5 s at
/// eps = 0.02 is at most 50*eps^3 (5.5e-6, 1.6e-4 and 8.8e-7 here) and halving eps divides it
/// by 8 (between 6 and 10; an error of lower order would divide it by 2 or 4).
#[test]
fn small_amplitude_runs_agree_to_second_order() {
    let dir = TempDir::new("linearize-model", "runs");
    type Sets = Box<dyn Fn(f64) -> Vec<String>>;
    let cases: [(String, &str, Sets, &str); 3] = [
        (example("pendulum-cylindrical.toml"), "phi=0", Box::new(|e| vec![format!("phi={e}")]), "phi"),
        (
            example("double-pendulum.toml"),
            "phi1=0,phi2=0",
            Box::new(|e| vec![format!("phi1={e}"), format!("phi2={}", -e / 2.0)]),
            "phi2",
        ),
        (
            "tests/data/linearize/strings.toml".to_owned(),
            "x=0",
            Box::new(|e| vec![format!("x={e}"), format!("x'={e}")]),
            "x",
        ),
    ];
    for (n, (model, about, sets, q)) in cases.iter().enumerate() {
        let (_, linear) = linearize(&dir, model, about, &format!("run{n}.toml"));
        let eps = 0.02;
        let (big, small) = (gap(model, &linear, sets, eps, q), gap(model, &linear, sets, eps / 2.0, q));
        assert!(big <= 50.0 * eps.powi(3), "{model}: gap {big:e} at amplitude {eps}");
        let ratio = big / small;
        assert!((6.0..10.0).contains(&ratio), "{model}: gap {big:e} -> {small:e} (ratio {ratio})");
    }
}

/// The input is never overwritten (however the path is spelled), a failed linearisation
/// leaves an existing output as it was, and no temporary file is left behind.
#[test]
fn the_input_is_never_overwritten() {
    let dir = TempDir::new("linearize-model", "inputs");
    let input =
        dir.write("pendulum.toml", &std::fs::read_to_string(example("pendulum-cylindrical.toml")).unwrap());
    let before = std::fs::read(&input).unwrap();
    let spelled =
        format!("{}/../{}/pendulum.toml", dir.0.display(), dir.0.file_name().unwrap().to_string_lossy());
    for target in [input.clone(), spelled] {
        let (code, out, err) = motus(&["linearize", &input, "--about", "phi=0", "--model", &target]);
        assert_eq!(code, 1, "{out}");
        assert!(err.contains("writing there would destroy it"), "{err}");
        assert!(out.is_empty(), "{out}");
    }
    assert_eq!(std::fs::read(&input).unwrap(), before);
    let old = dir.write("old.toml", "kept\n");
    let (code, _, err) = motus(&["linearize", &input, "--about", "phi=1", "--model", &old]);
    assert_eq!(code, 1);
    assert!(err.contains("not an equilibrium"), "{err}");
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "kept\n");
    let (code, _, err) = motus(&["linearize", &input, "--about", "phi=0", "--model", &old]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(std::fs::read_to_string(&old).unwrap().contains("[particles.lin_phi]"));
    assert_eq!(dir.names(), ["old.toml", "pendulum.toml"]);
}
