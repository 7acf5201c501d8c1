//! Native code by default (issue 16, item 1): a default build runs the right-hand side as
//! Cranelift code on x86-64 and aarch64, `--interpreter` forces the interpreter, and both give
//! the same output bytes on every bundled model (the JIT applies the interpreter's own
//! operations in the tape's order, so the solver sees the same bits).

mod common;

use common::temp_dir::TempDir;
use common::{bundled_models, motus};
use motus::cli::simulate::NATIVE_BY_DEFAULT;

/// The default is native code exactly where the build has the JIT and Cranelift the host.
#[test]
fn native_code_is_the_default_on_supported_hosts() {
    let supported = cfg!(any(target_arch = "x86_64", target_arch = "aarch64"));
    assert_eq!(NATIVE_BY_DEFAULT, cfg!(feature = "jit") && supported);
}

/// Every bundled model: the default run, `--interpreter` and `--jit` give the same exit code,
/// standard output (CSV) and standard error (a model without initial values fails the same way
/// in each), and the same JSON file, which has the solver's counts. Short runs.
#[test]
fn native_and_interpreted_runs_give_the_same_bytes() {
    let dir = TempDir::new("speed_native", "same_bytes");
    let (mut compared, mut refused) = (0, 0);
    for model in bundled_models() {
        let model = model.to_str().expect("utf-8 path").to_owned();
        let run = |engine: &[&str], json: &str| {
            let json = dir.path(json);
            let args = [&["simulate", model.as_str(), "--t-end", "0.5"][..], engine].concat();
            let csv = motus(&args);
            let written = motus(&[&args[..], &["--out", json.as_str()]].concat());
            (csv, written.0, std::fs::read_to_string(&json).unwrap_or_default())
        };
        let default = run(&[], "default.json");
        let interpreted = run(&["--interpreter"], "interpreted.json");
        assert_eq!(default, interpreted, "{model}: default against --interpreter");
        let native = run(&["--jit"], "native.json");
        if cfg!(feature = "jit") || native == interpreted {
            // without the JIT: a model that cannot run fails for its own reason before the
            // engine is chosen, and one with prescribed motion only has no right-hand side
            assert_eq!(native, interpreted, "{model}: --jit against --interpreter");
        } else {
            assert_eq!(native.0.0, 1, "{model}: --jit without the JIT is an error");
            assert!(native.0.2.contains("--features jit"), "{}", native.0.2);
            refused += 1;
        }
        if default.0.0 == 0 {
            assert!(default.2.contains("\"stats\""), "{model}: {}", default.2);
            compared += 1;
        }
        for name in ["default.json", "interpreted.json", "native.json"] {
            let _ = std::fs::remove_file(dir.path(name));
        }
    }
    // most bundled models have initial values and simulate
    assert!(compared >= 15, "only {compared} models simulated");
    if !cfg!(feature = "jit") {
        assert!(refused >= 15, "--jit refused on only {refused} models");
    }
}

/// `--jit` and `--interpreter` together are a usage error, not a choice made silently.
#[test]
fn jit_and_interpreter_together_are_an_error() {
    let (code, out, err) = motus(&["simulate", "examples/foucault.toml", "--jit", "--interpreter"]);
    assert_ne!(code, 0);
    assert!(out.is_empty());
    assert!(err.contains("--interpreter") && err.contains("--jit"), "{err}");
}
