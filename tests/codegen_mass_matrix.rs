//! `motus codegen --form mass-matrix` (issue 13, item 4): the exported C fills `M` and `f` and
//! solves `M q'' = f`; compiled with the machine's C compiler (the tests fail without `cc`),
//! it computes what the compiled `MassMatrixSystem` computes, on the double pendulum, and what
//! the n-link pendulum's hand mechanics give. A symmetric `M` is solved by LDLᵀ, with LU where a
//! pivot vanishes: the exported solve is called on matrices whose solutions are known.

use motus::mechanics::derive_mass_matrix;
use motus::model::load;
use motus_compile::MassMatrixSystem;

mod common;
use common::motus;
use common::temp_dir::TempDir;
use common::xorshift::XorShift;
#[path = "common/n_link.rs"]
mod n_link;

/// `cc -O2 SRC -o EXE -lm` in `dir`, which must succeed; the executable's path.
fn compile_c(dir: &TempDir, name: &str, src: &str) -> String {
    let (file, exe) = (dir.write(&format!("{name}.c"), src), dir.path(name));
    let run = std::process::Command::new("cc")
        .args(["-O2", "-std=c99", "-Wall", "-o", &exe, &file, "-lm"])
        .output()
        .expect("cc runs (the test needs a C compiler: .ci/run installs gcc)");
    assert!(run.status.success(), "{name}: {}", String::from_utf8_lossy(&run.stderr));
    exe
}

/// The numbers a program prints.
fn run(exe: &str, args: &[String]) -> Vec<f64> {
    let out = std::process::Command::new(exe).args(args).output().expect("runs");
    assert!(out.status.success(), "{exe} {args:?}");
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .split_whitespace()
        .map(|v| v.parse().expect("a number"))
        .collect()
}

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

/// The n-link pendulum's exported C (n = 3, 8, 12: a symmetric `M`, so LDLᵀ) against the
/// accelerations of its hand mechanics (tests/common/n_link.rs: `M_jk = S_max(j,k) l_j l_k
/// cos(phi_j - phi_k)`, `f_j = -sum_k S_max(j,k) l_j l_k sin(phi_j - phi_k) phi_k'^2 - S_j g l_j
/// sin(phi_j)`, solved by Gaussian elimination with partial pivoting) at random states.
#[test]
fn exported_c_of_the_n_link_pendulum_solves_by_ldlt_as_its_hand_mechanics() {
    let dir = TempDir::new("codegen-mm", "n-link");
    let mut compared = 0;
    for n in [3, 8, 12] {
        let chain = n_link::NLink::new(n);
        let model = dir.write(&format!("n{n}.toml"), &chain.model());
        let (code, src, err) = motus(&["codegen", &model, "--form", "mass-matrix", "--lang", "c"]);
        assert_eq!((code, err.as_str()), (0, ""));
        assert!(src.contains("static int solve_mass_matrix_lu(double *m, double *f)"), "LDLᵀ in front of LU");
        let params: Vec<String> = motus::model::load(&model)
            .expect("loads")
            .parameter_values()
            .iter()
            .map(|(_, v)| format!("{v:?}"))
            .collect();
        let main = format!(
            "{src}\n#include <stdio.h>\n#include <stdlib.h>\nint main(int argc, char **argv) {{\n  \
             double y[{ny}], dy[{ny}], p[] = {{{}}};\n  (void)argc;\n  \
             for (int i = 0; i < {ny}; i++) y[i] = strtod(argv[i + 1], 0);\n  \
             printf(\"%d\", rhs(0.0, y, p, dy));\n  for (int i = 0; i < {ny}; i++) printf(\" %.17g\", dy[i]);\n  \
             printf(\"\\n\");\n  return 0;\n}}\n",
            params.join(", "),
            ny = 2 * n
        );
        let exe = compile_c(&dir, &format!("n{n}"), &main);
        let mut rng = XorShift::new(0x9e37_79b9_7f4a_7c15u64 ^ n as u64);
        let mut uniform = |lo: f64, hi: f64| rng.uniform(lo, hi);
        for _ in 0..6 {
            let (phi, rate): (Vec<f64>, Vec<f64>) =
                (0..n).map(|_| (uniform(-3.0, 3.0), uniform(-2.0, 2.0))).unzip();
            let y: Vec<String> =
                phi.iter().zip(&rate).flat_map(|(q, w)| [format!("{q:?}"), format!("{w:?}")]).collect();
            let got = run(&exe, &y);
            assert_eq!(got[0], 0.0, "a regular M at {phi:?}");
            let want = chain.accelerations(&phi, &rate);
            let scale = want.iter().fold(1.0f64, |a, w| a.max(w.abs()));
            for i in 0..n {
                assert_eq!(got[1 + 2 * i], rate[i], "the rate");
                let acc = got[2 + 2 * i];
                assert!(
                    (acc - want[i]).abs() <= 1e-9 * scale,
                    "n = {n}, phi{}'' {acc} vs {} at {phi:?}",
                    i + 1,
                    want[i]
                );
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 18);
}

/// A 2 × 2 system: `M` row-major, `f`, the solve's status, `x`.
type Case = ([f64; 4], [f64; 2], f64, [f64; 2]);

/// Matrices whose solutions are known, through the exported `solve_mass_matrix` of a symmetric
/// `M` (the double pendulum's, n = 2), in C and in Rust: positive definite (LDLᵀ), a zero
/// leading pivot (LDLᵀ stops; LU with its row swap solves it), singular and NaN (LU's status).
#[test]
fn the_exported_symmetric_solve_hands_what_ldlt_cannot_solve_to_lu() {
    let cases: [Case; 5] = [
        ([4.0, 2.0, 2.0, 3.0], [8.0, 7.0], 0.0, [1.25, 1.5]),
        ([0.0, 1.0, 1.0, 0.0], [2.0, 3.0], 0.0, [3.0, 2.0]),
        ([1.0, 2.0, 2.0, 1.0], [3.0, 3.0], 0.0, [1.0, 1.0]),
        ([1.0, 1.0, 1.0, 1.0], [1.0, 1.0], 2.0, [f64::NAN; 2]),
        ([f64::NAN, 0.0, 0.0, 1.0], [1.0, 1.0], 1.0, [f64::NAN; 2]),
    ];
    let dir = TempDir::new("codegen-mm", "fallback");
    let (code, c_src, err) = motus(&["codegen", MODEL, "--form", "mass-matrix", "--lang", "c"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(c_src.contains("static int solve_mass_matrix_lu(double *m, double *f)"), "LDLᵀ in front of LU");
    let c_main = format!(
        "{c_src}\n#include <stdio.h>\n#include <stdlib.h>\nint main(int argc, char **argv) {{\n  \
         double m[4], f[2];\n  (void)argc;\n  for (int i = 0; i < 4; i++) m[i] = strtod(argv[i + 1], 0);\n  \
         for (int i = 0; i < 2; i++) f[i] = strtod(argv[i + 5], 0);\n  \
         int status = solve_mass_matrix(m, f);\n  printf(\"%d %.17g %.17g\\n\", status, f[0], f[1]);\n  return 0;\n}}\n"
    );
    let c_exe = compile_c(&dir, "fallback", &c_main);
    let (code, rust_src, err) = motus(&["codegen", MODEL, "--form", "mass-matrix", "--lang", "rust"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(
        rust_src.contains("fn solve_mass_matrix_lu(m: &mut [f64], f: &mut [f64])"),
        "LDLᵀ in front of LU"
    );
    let rust_main = format!(
        "{rust_src}\nfn main() {{\n    let a: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();\n    \
         let (mut m, mut f) = ([a[0], a[1], a[2], a[3]], [a[4], a[5]]);\n    \
         let status = match solve_mass_matrix(&mut m, &mut f) {{ Ok(()) => 0, Err(k) => 1 + k }};\n    \
         println!(\"{{status}} {{:?}} {{:?}}\", f[0], f[1]);\n}}\n"
    );
    let file = dir.write("fallback.rs", &rust_main);
    let rust_exe = dir.path("fallback-rs");
    let out = std::process::Command::new("rustc")
        .args(["--edition", "2021", "-D", "warnings", "-O", "-o", &rust_exe, &file])
        .output()
        .expect("rustc runs (the test needs the Rust toolchain)");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut compared = 0;
    for (m, f, status, x) in cases {
        let args: Vec<String> = m.iter().chain(&f).map(|v| format!("{v:?}")).collect();
        for exe in [&c_exe, &rust_exe] {
            let got = run(exe, &args);
            assert_eq!(got[0], status, "{exe}: the status of {m:?}");
            if status == 0.0 {
                for (g, w) in got[1..].iter().zip(&x) {
                    assert!((g - w).abs() <= 1e-15 * w.abs(), "{exe}: {m:?} x = {got:?}, want {x:?}");
                }
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 10);
}
