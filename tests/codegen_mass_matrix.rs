//! `motus codegen --form mass-matrix` (issue 13, item 4): the exported C fills `M` and `f` and
//! solves `M q'' = f`; compiled with the machine's C compiler (the test fails without `cc`),
//! it computes what the compiled `MassMatrixSystem` computes, on the double pendulum.

use motus::mechanics::derive_mass_matrix;
use motus::model::load;
use motus_compile::MassMatrixSystem;

mod common;
use common::motus;

const MODEL: &str = "examples/double-pendulum.toml";

#[test]
fn exported_c_of_the_double_pendulum_solves_as_the_compiled_system() {
    let (code, src, err) = motus(&["codegen", MODEL, "--form", "mass-matrix", "--lang", "c"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(src.contains("int rhs(double t, const double *y, const double *p, double *dy)"), "{src}");
    let model = load(MODEL).expect("loads");
    let form = derive_mass_matrix(&model.problem).expect("derives");
    let system =
        MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values()).expect("compiles");
    let params: Vec<String> = model.parameter_values().iter().map(|(_, v)| format!("{v:?}")).collect();
    let main = format!(
        "{src}\n#include <stdio.h>\n#include <stdlib.h>\nint main(int argc, char **argv) {{\n  double y[4], dy[4], p[] = {{{}}};\n  for (int i = 0; i < 4; i++) y[i] = strtod(argv[i + 1], 0);\n  int status = rhs(0.0, y, p, dy);\n  printf(\"%d\", status);\n  if (status == 0) for (int i = 0; i < 4; i++) printf(\" %.17g\", dy[i]);\n  printf(\"\\n\");\n  return 0;\n}}\n",
        params.join(", ")
    );
    let dir = std::env::temp_dir().join(format!("motus-codegen-mm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join("rhs.c"), main).expect("written");
    let status = std::process::Command::new("cc")
        .args(["-O1", "-o"])
        .arg(dir.join("rhs"))
        .arg(dir.join("rhs.c"))
        .arg("-lm")
        .status()
        .expect("cc runs");
    assert!(status.success(), "the exported C compiles");
    let mut compared = 0;
    for k in 0..5 {
        let y: Vec<f64> = (0..4).map(|i| -2.0 + 0.9 * ((i * 7 + k * 13) % 11) as f64 / 2.0).collect();
        let args: Vec<String> = y.iter().map(|v| format!("{v:?}")).collect();
        let run = std::process::Command::new(dir.join("rhs")).args(&args).output().expect("runs");
        let text = String::from_utf8(run.stdout).expect("utf-8");
        let mut fields = text.split_whitespace();
        assert_eq!(fields.next(), Some("0"), "regular M at {y:?}: {text}");
        let got: Vec<f64> = fields.map(|v| v.parse().expect("a number")).collect();
        let mut want = [0.0; 4];
        system.try_rhs(0.0, &y, &mut want).expect("regular");
        assert_eq!(got.len(), 4);
        for (g, w) in got.iter().zip(&want) {
            // the C math library may differ from Rust's in the last bits
            assert!((g - w).abs() <= 1e-12 * w.abs().max(1.0), "{got:?} vs {want:?}");
        }
        compared += 1;
    }
    assert_eq!(compared, 5);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn exported_rust_of_the_mass_matrix_form_has_the_solve() {
    let (code, src, err) = motus(&["codegen", MODEL, "--form", "mass-matrix"]);
    assert_eq!((code, err.as_str()), (0, ""));
    for f in [
        "pub fn mass_matrix_and_forcing(",
        "pub fn solve_mass_matrix(m: &mut [f64], f: &mut [f64]) -> Result<(), usize>",
        "pub fn rhs(t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) -> Result<(), usize>",
        "pub fn reactions(",
    ] {
        assert!(src.contains(f), "{f}");
    }
}
