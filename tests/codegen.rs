//! `motus codegen MODEL --lang rust|c`: the exported source, compiled with the machine's C
//! compiler and rustc, computes what the compiled closure of `motus simulate` computes.

use motus::model::{derive_model, load};
use motus_compile::FirstOrderSystem;

mod common;
use common::{example, motus};

/// A fresh directory under the system's temporary directory.
fn scratch_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("motus-codegen-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Deterministic states to evaluate at.
fn states(n: usize, k: usize) -> Vec<f64> {
    (0..n).map(|i| 0.3 + 0.7 * ((i * 7 + k * 13) % 11) as f64 / 11.0).collect()
}

/// The closure's outputs (rhs then reactions) at `y`, as printed by `{:e}`-free `{:?}`.
fn closure_outputs(system: &FirstOrderSystem, y: &[f64]) -> Vec<f64> {
    let mut dy = vec![0.0; system.dimension()];
    system.rhs(0.7, y, &mut dy);
    let mut r = vec![0.0; system.reaction_names().len()];
    system.reactions(0.7, y, &mut r);
    dy.into_iter().chain(r).collect()
}

fn parse_outputs(text: &str) -> Vec<Vec<f64>> {
    text.lines().map(|l| l.split_whitespace().map(|v| v.parse().expect("a number")).collect()).collect()
}

fn close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (x, y) in a.iter().zip(b) {
        // the math libraries may differ in the last bits
        assert!((x - y).abs() <= 1e-13 * x.abs().max(1.0), "{what}: {a:?} vs {b:?}");
    }
}

const MODELS: [&str; 4] =
    ["pendulum-cylindrical.toml", "foucault.toml", "two-charges.toml", "bead-on-wire.toml"];

#[test]
fn exported_c_matches_the_closure() {
    for name in MODELS {
        let (code, src, err) = motus(&["codegen", &example(name), "--lang", "c"]);
        assert_eq!((code, err.as_str()), (0, ""), "{name}");
        let model = load(example(name)).unwrap();
        let eom = derive_model(&model).unwrap();
        let system =
            FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values()).unwrap();
        let (n, np, nr) = (system.dimension(), model.parameters.len(), system.reaction_names().len());
        let params: Vec<String> = model.parameter_values().iter().map(|(_, v)| format!("{v:?}")).collect();
        let mut main = format!(
            "{src}\n#include <stdio.h>\n#include <stdlib.h>\nint main(int argc, char **argv) {{\n  double y[{n}], p[{np}] = {{{}}}, out[{}];\n",
            params.join(", "),
            n.max(nr).max(1)
        );
        main.push_str(&format!(
            "  for (int i = 0; i < {n}; i++) y[i] = strtod(argv[i + 1], 0);\n  rhs(0.7, y, p, out);\n  for (int i = 0; i < {n}; i++) printf(\"%.17g \", out[i]);\n"
        ));
        if nr > 0 {
            main.push_str(&format!(
                "  reactions(0.7, y, p, out);\n  for (int i = 0; i < {nr}; i++) printf(\"%.17g \", out[i]);\n"
            ));
        }
        main.push_str("  printf(\"\\n\");\n  return 0;\n}\n");
        let dir = scratch_dir(&name.replace('.', "_"));
        std::fs::write(dir.join("rhs.c"), main).unwrap();
        let status = std::process::Command::new("cc")
            .args(["-O1", "-o"])
            .arg(dir.join("rhs"))
            .arg(dir.join("rhs.c"))
            .arg("-lm")
            .status()
            .expect("cc runs");
        assert!(status.success(), "{name}: the exported C compiles");
        for k in 0..3 {
            let y = states(n, k);
            let args: Vec<String> = y.iter().map(|v| format!("{v:?}")).collect();
            let run = std::process::Command::new(dir.join("rhs")).args(&args).output().expect("runs");
            let got = parse_outputs(&String::from_utf8(run.stdout).unwrap());
            close(&got[0], &closure_outputs(&system, &y), name);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn exported_rust_matches_the_closure() {
    let name = "foucault.toml";
    let (code, src, err) = motus(&["codegen", &example(name), "--lang", "rust"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let model = load(example(name)).unwrap();
    let eom = derive_model(&model).unwrap();
    let system =
        FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values()).unwrap();
    let (n, nr) = (system.dimension(), system.reaction_names().len());
    let params: Vec<String> = model.parameter_values().iter().map(|(_, v)| format!("{v:?}")).collect();
    let main = format!(
        "{src}\nfn main() {{\n    let y: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();\n    let p = [{}];\n    let mut out = vec![0.0; {n}];\n    rhs(0.7, &y, &p, &mut out);\n    let mut r = vec![0.0; {nr}];\n    reactions(0.7, &y, &p, &mut r);\n    for v in out.iter().chain(&r) {{ print!(\"{{v:?}} \"); }}\n    println!();\n}}\n",
        params.join(", ")
    );
    let dir = scratch_dir("rust");
    std::fs::write(dir.join("rhs.rs"), main).unwrap();
    let status = std::process::Command::new("rustc")
        .args(["--edition", "2021", "-O", "-o"])
        .arg(dir.join("rhs"))
        .arg(dir.join("rhs.rs"))
        .status()
        .expect("rustc runs");
    assert!(status.success(), "the exported Rust compiles");
    for k in 0..3 {
        let y = states(n, k);
        let args: Vec<String> = y.iter().map(|v| format!("{v:?}")).collect();
        let run = std::process::Command::new(dir.join("rhs")).args(&args).output().expect("runs");
        let got = parse_outputs(&String::from_utf8(run.stdout).unwrap());
        // Rust's f64 methods are the interpreter's: bit for bit
        assert_eq!(got[0], closure_outputs(&system, &y), "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
