//! `motus analyze`: the command line over motus-analysis (whose own tests reproduce the
//! chapter's §6.9.2, §6.11, §6.12, §6.14, §6.16, §6.17 results in detail).

mod common;
use common::{bundled_models, example, motus};

/// §6.14.1: the pendulum rests at phi = 2*n*pi (infinitesimally stable) and pi + 2*n*pi
/// (unstable); the JSON has the keys.
#[test]
fn pendulum_equilibria_json() {
    let (code, out, err) = motus(&["analyze", &example("pendulum-cylindrical.toml"), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_by_key(|k| out.find(&format!("\"{k}\"")));
    assert_eq!(keys, ["equilibria", "closed_form", "response"], "the keys, in this order");
    let eq = v["equilibria"].as_array().unwrap();
    let classes: Vec<(&str, &str)> =
        eq.iter().map(|e| (e["values"]["phi"].as_str().unwrap(), e["class"].as_str().unwrap())).collect();
    assert_eq!(classes, [("2*pi*n", "infinitesimally stable"), ("pi + 2*pi*n", "unstable")]);
    assert_eq!(eq[0]["beta"].as_str(), Some("g/l"));
    assert!(v["closed_form"].is_null());
}

/// §6.14.2: the spring-held slider is stable iff omega < p, p^2 = k/m; the text output says so.
#[test]
fn slider_stability_condition_text() {
    let (code, out, err) = motus(&["analyze", &example("slider-spring.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("class: infinitesimally stable"), "{out}");
    assert!(out.contains("when: k_s/m - omega^2 > 0"), "{out}");
    // with the table turning faster than p the same equilibrium is unstable
    let (code, out, _) = motus(&["analyze", &example("slider-spring.toml"), "--set", "omega=2*sqrt(k_s/m)"]);
    assert_eq!(code, 0);
    assert!(out.contains("class: unstable"), "{out}");
}

#[test]
fn bad_arguments_are_reported() {
    let model = example("pendulum-cylindrical.toml");
    for (args, message) in [
        (vec!["--range", "phi=3:1"], "the range must be finite with A < B"),
        (vec!["--range", "psi=0:1"], "`psi` is not a free coordinate (they are phi)"),
        (vec!["--range", "phi"], "expected Q=A:B"),
        (vec!["--set", "gg=1"], "`gg` is not a parameter of the model"),
    ] {
        let mut argv = vec!["analyze", model.as_str()];
        argv.extend(args);
        let (code, _, err) = motus(&argv);
        assert_eq!(code, 1, "{argv:?}");
        assert!(err.contains(message), "{argv:?}: {err}");
    }
}

/// Every bundled model is analysed without a panic: prescribed motion (no free coordinate),
/// time-dependent, nonlinear and four-coordinate models included.
#[test]
fn every_model_is_analysed() {
    for path in bundled_models() {
        let path = path.display().to_string();
        let (code, out, err) = motus(&["analyze", &path]);
        assert_eq!((code, err.as_str()), (0, ""), "{path}");
        assert!(out.starts_with("equilibria:"), "{path}: {out}");
    }
    let (_, out, _) = motus(&["analyze", &example("rocket-sled.toml")]);
    assert!(out.contains("no free coordinate: the motion is prescribed"), "{out}");
}
