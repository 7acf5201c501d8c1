//! `motus codegen` for real use (issue 17 item 4, issue 13 item 4): every bundled example's C
//! compiles with `cc -std=c99 -Wall -Wextra -pedantic -Werror` and its Rust with
//! `rustc -D warnings` (explicit, mass-matrix and `--jacobian` code of both forms); `--prefix` lets two
//! models link into one program; `--header` declares them for a separate `main.c`; model text
//! cannot break the file. The tests fail when `cc` or `rustc` is missing (`.ci/run` installs
//! a C compiler; rustc comes with the toolchain).

mod common;

use common::temp_dir::TempDir;
use common::{bundled_models, example, motus};
use motus::model::{derive_model, load};
use motus_compile::{FirstOrderSystem, MassMatrixSystem};
use std::process::Command;

const STRICT_C: [&str; 6] = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O1"];

/// `cc ARGS`, which must succeed without a diagnostic (the test fails without a compiler).
fn cc(args: &[&str], what: &str) {
    let run = Command::new("cc")
        .args(args)
        .output()
        .expect("cc runs (the test needs a C compiler: .ci/run installs gcc)");
    assert!(run.status.success(), "{what}: cc {args:?}\n{}", String::from_utf8_lossy(&run.stderr));
    assert!(run.stderr.is_empty(), "{what}: cc printed\n{}", String::from_utf8_lossy(&run.stderr));
}

/// `rustc ARGS` with `-D warnings`, which must succeed.
fn rustc(args: &[&str], what: &str) {
    let run = Command::new("rustc")
        .args(["--edition", "2021", "-D", "warnings"])
        .args(args)
        .output()
        .expect("rustc runs (the test needs the Rust toolchain)");
    assert!(run.status.success(), "{what}: rustc {args:?}\n{}", String::from_utf8_lossy(&run.stderr));
}

fn codegen(args: &[&str]) -> String {
    let (code, src, err) = motus(&[&["codegen"], args].concat());
    assert_eq!((code, err.as_str()), (0, ""), "codegen {args:?}");
    src
}

/// The model's file name without `.toml`, as an identifier.
fn stem(path: &std::path::Path) -> String {
    path.file_stem().unwrap().to_string_lossy().replace('-', "_")
}

#[test]
fn every_example_compiles_as_strict_c99_in_every_form() {
    let dir = TempDir::new("codegen-real-use", "strict-c");
    let models = bundled_models();
    let mut compiled = 0;
    for model in &models {
        let path = model.display().to_string();
        let name = stem(model);
        let header = dir.path(&format!("{name}.h"));
        let sources = [
            ("auto", codegen(&[&path, "--lang", "c"])),
            ("mass-matrix", codegen(&[&path, "--lang", "c", "--form", "mass-matrix"])),
            ("mass-matrix-jacobian", codegen(&[&path, "--lang", "c", "--form", "mass-matrix", "--jacobian"])),
            (
                "jacobian",
                codegen(&[
                    &path,
                    "--lang",
                    "c",
                    "--form",
                    "explicit",
                    "--jacobian",
                    "--prefix",
                    &name,
                    "--header",
                    &header,
                ]),
            ),
        ];
        for (form, src) in sources {
            let file = dir.write(&format!("{name}-{form}.c"), &src);
            cc(
                &STRICT_C.iter().copied().chain(["-c", &file, "-o", &dir.path("x.o")]).collect::<Vec<_>>(),
                &format!("{path} {form}"),
            );
            compiled += 1;
        }
    }
    assert!(models.len() >= 30, "the bundled examples: {}", models.len());
    assert_eq!(compiled, 4 * models.len());
}

#[test]
fn every_example_compiles_as_rust_without_warnings_in_every_form() {
    // one crate of one module per model and form: one rustc run per form
    let dir = TempDir::new("codegen-real-use", "rust");
    let models = bundled_models();
    for (form, extra) in [
        ("auto", &[][..]),
        ("mass_matrix", &["--form", "mass-matrix"][..]),
        ("jacobian", &["--form", "explicit", "--jacobian"][..]),
        ("mass_matrix_jacobian", &["--form", "mass-matrix", "--jacobian"][..]),
    ] {
        let mut krate = String::new();
        for model in &models {
            let src = codegen(&[&[model.display().to_string().as_str()][..], extra].concat());
            krate.push_str(&format!("pub mod {} {{\n{src}}}\n", stem(model)));
        }
        let file = dir.write(&format!("{form}.rs"), &krate);
        rustc(
            &[
                "--crate-type",
                "lib",
                "--emit",
                "metadata",
                "-o",
                &dir.path(&format!("lib{form}.rmeta")),
                &file,
            ],
            form,
        );
    }
}

/// Deterministic pseudo-random numbers in [lo, hi) (a 64-bit LCG; no dependency).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn parameters(model: &motus::model::Model) -> String {
    model.parameter_values().iter().map(|(_, v)| format!("{v:?}")).collect::<Vec<_>>().join(", ")
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|v| v.parse().expect("a number")).collect()
}

#[test]
fn two_prefixed_models_link_into_one_program_through_their_headers() {
    let dir = TempDir::new("codegen-real-use", "link");
    let models = [("foucault", "foucault.toml"), ("sph", "spherical-pendulum.toml")];
    let mut files = Vec::new();
    let mut main = String::from(
        "#include <stdio.h>\n#include <stdlib.h>\n#include \"foucault.h\"\n#include \"sph.h\"\n\
         #include \"foucault.h\" /* twice: the include guard */\n\
         int main(int argc, char **argv) {\n  int a = 1;\n  (void)argc;\n",
    );
    let mut systems = Vec::new();
    for (prefix, name) in models {
        let header = dir.path(&format!("{prefix}.h"));
        let src = codegen(&[&example(name), "--lang", "c", "--prefix", prefix, "--header", &header]);
        assert!(src.contains(&format!("#include \"{prefix}.h\"\n")), "{src}");
        for f in ["rhs", "rhs_prelude", "rhs_cached"] {
            assert!(src.contains(&format!("void {prefix}_{f}(")), "{prefix}_{f}");
        }
        assert!(!src.contains("void rhs("), "an unprefixed name:\n{src}");
        let h = std::fs::read_to_string(&header).expect("the header is written");
        let guard = format!("MOTUS_{}_H", prefix.to_ascii_uppercase());
        assert!(h.contains(&format!("#ifndef {guard}\n#define {guard}\n")), "{h}");
        assert!(
            h.contains(&format!(
                "void {prefix}_rhs(double t, const double *y, const double *p, double *out);"
            )),
            "{h}"
        );
        files.push(dir.write(&format!("{prefix}.c"), &src));
        let model = load(example(name)).unwrap();
        let eom = derive_model(&model).unwrap();
        let system =
            FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values()).unwrap();
        let (up, n) = (prefix.to_ascii_uppercase(), system.dimension());
        assert!(h.contains(&format!("#define {up}_N_STATES {n}\n")), "{h}");
        // the sizes of the header dimension main's arrays; the states are read from argv
        main.push_str(&format!(
            "  {{\n    double y[{up}_N_STATES], dy[{up}_N_STATES], p[{up}_N_PARAMETERS] = {{{}}}, cache[{up}_RHS_CACHE_LEN];\n    \
             for (int i = 0; i < {up}_N_STATES; i++) y[i] = strtod(argv[a++], 0);\n    \
             {prefix}_rhs(0.5, y, p, dy);\n    for (int i = 0; i < {up}_N_STATES; i++) printf(\"%.17g \", dy[i]);\n    \
             {prefix}_rhs_prelude(p, cache);\n    {prefix}_rhs_cached(0.5, y, p, cache, dy);\n    \
             for (int i = 0; i < {up}_N_STATES; i++) printf(\"%.17g \", dy[i]);\n    printf(\"\\n\");\n  }}\n",
            parameters(&model)
        ));
        systems.push(system);
    }
    main.push_str("  return 0;\n}\n");
    let main_c = dir.write("main.c", &main);
    let exe = dir.path("two-models");
    let mut args: Vec<&str> = STRICT_C.to_vec();
    args.extend(["-I", dir.0.to_str().unwrap(), "-o", &exe, &main_c, &files[0], &files[1], "-lm"]);
    cc(&args, "main.c with two models");
    let mut rng = Lcg(17);
    let mut compared = 0;
    for _ in 0..4 {
        let states: Vec<Vec<f64>> =
            systems.iter().map(|s| (0..s.dimension()).map(|_| rng.next(-1.2, 1.2)).collect()).collect();
        let argv: Vec<String> = states.iter().flatten().map(|v| format!("{v:?}")).collect();
        let run = Command::new(&exe).args(&argv).output().expect("runs");
        let text = String::from_utf8(run.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2, "{text}");
        for ((system, y), line) in systems.iter().zip(&states).zip(lines) {
            let got = numbers(line);
            let n = system.dimension();
            let mut want = vec![0.0; n];
            system.rhs(0.5, y, &mut want);
            assert_eq!(got.len(), 2 * n);
            // the hoisted parts give the whole function's bits
            assert_eq!(got[..n], got[n..], "rhs_prelude + rhs_cached vs rhs");
            for (g, w) in got[..n].iter().zip(&want) {
                // the C math library may differ from Rust's in the last bits
                assert!((g - w).abs() <= 1e-13 * w.abs().max(1.0), "{got:?} vs {want:?}");
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 8);
}

#[test]
fn model_text_cannot_break_the_generated_files() {
    let dir = TempDir::new("codegen-real-use", "escape");
    let original = std::fs::read_to_string(example("damped-oscillator.toml")).unwrap();
    // a name that would end a C comment, start a preprocessor line and a Rust item
    let hostile = "name = \"oops */ #error broken\\n#error broken */ fn x() {} /* \\u2028 ??/\\\\\"\nsource = \"*/\\n}\"";
    let text = original
        .lines()
        .map(|l| {
            if l.starts_with("name = ") {
                hostile.to_owned()
            } else if l.starts_with("source = ") {
                String::new()
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let model = dir.write("hostile.toml", &text);
    let header = dir.path("hostile.h");
    let c = codegen(&[&model, "--lang", "c", "--jacobian", "--header", &header]);
    assert!(c.lines().next().unwrap().starts_with("// oops"), "{c}");
    assert!(!c.lines().any(|l| l.starts_with("#error")), "{c}");
    let h = std::fs::read_to_string(&header).unwrap();
    assert!(!h.lines().any(|l| l.starts_with("#error")), "{h}");
    let file = dir.write("hostile.c", &c);
    cc(
        &STRICT_C
            .iter()
            .copied()
            .chain(["-I", dir.0.to_str().unwrap(), "-c", &file, "-o", &dir.path("x.o")])
            .collect::<Vec<_>>(),
        "hostile C",
    );
    let rust = codegen(&[&model, "--jacobian", "--prefix", "hostile"]);
    let file = dir.write("hostile.rs", &rust);
    rustc(
        &["--crate-type", "lib", "--emit", "metadata", "-o", &dir.path("libhostile.rmeta"), &file],
        "hostile Rust",
    );
}

#[test]
fn bad_prefix_and_header_names_are_diagnosed() {
    let dir = TempDir::new("codegen-real-use", "names");
    let model = example("foucault.toml");
    for (args, hint) in [
        (vec!["--prefix", "Foo"], "lower-case"),
        (vec!["--prefix", "a*/b"], "lower-case"),
        (vec!["--prefix", "9lives"], "lower-case"),
        (vec!["--lang", "c", "--header", "x\".h"], "plain C header"),
        (vec!["--lang", "c", "--header", "model.c"], "plain C header"),
        (vec!["--header", "rust.h"], "--lang c"),
    ] {
        let (code, out, err) = motus(&[&["codegen", model.as_str()], &args[..]].concat());
        assert_eq!((code, out.as_str()), (2, ""), "{args:?}: {err}");
        assert!(err.contains(hint), "{args:?}: {err}");
    }
    // the header may not overwrite the model
    let copy = dir.write("m.h", &std::fs::read_to_string(&model).unwrap());
    let (code, _, err) = motus(&["codegen", &copy, "--lang", "c", "--header", &copy]);
    assert_ne!(code, 0, "{err}");
    // `--jacobian` in the mass-matrix form (the triple pendulum's auto form) solves with `M`
    let auto = codegen(&[&example("triple-pendulum.toml"), "--lang", "c", "--jacobian"]);
    assert!(auto.contains("int jacobian(double t, const double *y, const double *p, double *jac)"), "{auto}");
}

#[test]
fn exported_rust_of_the_mass_matrix_form_solves_as_the_compiled_system() {
    let name = "double-pendulum.toml";
    let src = codegen(&[&example(name), "--form", "mass-matrix", "--prefix", "dp"]);
    let model = load(example(name)).unwrap();
    let form = motus::mechanics::derive_mass_matrix(&model.problem).unwrap();
    let system = MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values()).unwrap();
    let main = format!(
        "{src}\nfn main() {{\n    let y: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();\n    \
         let p = [{}];\n    let mut dy = [0.0; 4];\n    dp_rhs(0.0, &y, &p, &mut dy).unwrap();\n    \
         let mut mf = [0.0; 6];\n    dp_mass_matrix_and_forcing(0.0, &y, &p, &mut mf);\n    \
         let (m, f) = mf.split_at_mut(4);\n    dp_solve_mass_matrix(m, f).unwrap();\n    \
         for v in dy.iter().chain(f.iter()) {{ print!(\"{{v:?}} \"); }}\n    println!();\n}}\n",
        parameters(&model)
    );
    let dir = TempDir::new("codegen-real-use", "mm-rust");
    let file = dir.write("dp.rs", &main);
    let exe = dir.path("dp");
    rustc(&["-O", "-o", &exe, &file], "the mass-matrix Rust");
    let mut rng = Lcg(5);
    for _ in 0..5 {
        let y: Vec<f64> = (0..4).map(|_| rng.next(-2.0, 2.0)).collect();
        let argv: Vec<String> = y.iter().map(|v| format!("{v:?}")).collect();
        let run = Command::new(&exe).args(&argv).output().expect("runs");
        let got = numbers(&String::from_utf8(run.stdout).unwrap());
        let mut want = [0.0; 4];
        system.try_rhs(0.0, &y, &mut want).expect("regular");
        assert_eq!(got.len(), 6);
        // the same operations as the compiled system (LU with partial pivoting, Rust's f64)
        for (g, w) in got[..4].iter().zip(&want) {
            assert!((g - w).abs() <= 1e-12 * w.abs().max(1.0), "{got:?} vs {want:?}");
        }
        // the solve alone gives the accelerations of rhs
        assert_eq!([got[1], got[3]], [got[4], got[5]]);
    }
}

/// Central differences of `rhs` at `y` (`h_j = 1e-5 * max(1, |y_j|)`): `fd[i*n + j]`.
fn central_differences(rhs: &dyn Fn(&[f64], &mut [f64]), y: &[f64]) -> Vec<f64> {
    let n = y.len();
    let mut fd = vec![0.0; n * n];
    let (mut up, mut down) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let h = 1e-5 * y[j].abs().max(1.0);
        let (mut yu, mut yd) = (y.to_vec(), y.to_vec());
        yu[j] += h;
        yd[j] -= h;
        rhs(&yu, &mut up);
        rhs(&yd, &mut down);
        for i in 0..n {
            fd[i * n + j] = (up[i] - down[i]) / (yu[j] - yd[j]);
        }
    }
    fd
}

/// `jac` agrees with `fd` row by row, to the differences' accuracy.
fn assert_close_rows(jac: &[f64], fd: &[f64], n: usize, what: &str) {
    for i in 0..n {
        let row = &jac[i * n..(i + 1) * n];
        let scale = row.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        for j in 0..n {
            let (a, b) = (jac[i * n + j], fd[i * n + j]);
            assert!((a - b).abs() <= 1e-6 * scale, "{what}: d dy_{i}/d y_{j}: symbolic {a}, differences {b}");
        }
    }
}

/// Builds a C program around the generated `src` (prefix `m`, `n` states, parameters `p`) that
/// reads `t` and `y` from its arguments and prints `m_jacobian`'s J, then the central differences
/// of `m_rhs`. With `status`, the functions return an int (the mass-matrix form) and a
/// non-zero one (a singular M) exits 1.
fn jacobian_program(dir: &TempDir, name: &str, src: &str, n: usize, p: &str, status: bool) -> String {
    let check = if status { "if ((call) != 0) return 1" } else { "call" };
    let main = format!(
        "{src}\n#include <stdio.h>\n#include <stdlib.h>\n\
         #define CHECK(call) {check}\n\
         int main(int argc, char **argv) {{\n  \
         double y[{n}], up[{n}], down[{n}], jac[{nn}], p[] = {{{p}}};\n  (void)argc;\n  \
         double t = strtod(argv[1], 0);\n  for (int i = 0; i < {n}; i++) y[i] = strtod(argv[i + 2], 0);\n  \
         CHECK(m_jacobian(t, y, p, jac));\n  for (int i = 0; i < {nn}; i++) printf(\"%.17g \", jac[i]);\n  printf(\"\\n\");\n  \
         for (int j = 0; j < {n}; j++) {{\n    double h = 1e-5 * fmax(1.0, fabs(y[j])), yj = y[j];\n    \
         y[j] = yj + h; double hu = y[j]; CHECK(m_rhs(t, y, p, up));\n    \
         y[j] = yj - h; double hd = y[j]; CHECK(m_rhs(t, y, p, down));\n    y[j] = yj;\n    \
         for (int i = 0; i < {n}; i++) jac[i * {n} + j] = (up[i] - down[i]) / (hu - hd);\n  }}\n  \
         for (int i = 0; i < {nn}; i++) printf(\"%.17g \", jac[i]);\n  printf(\"\\n\");\n  return 0;\n}}\n",
        nn = n * n,
    );
    let file = dir.write(&format!("{}.c", name.replace('.', "_")), &main);
    let exe = dir.path(&name.replace('.', "_"));
    cc(&STRICT_C.iter().copied().chain(["-o", &exe, &file, "-lm"]).collect::<Vec<_>>(), name);
    exe
}

/// Runs a [`jacobian_program`] at `(t, y)`: its J and the central differences, each `n*n` long.
fn run_jacobian_program(exe: &str, t: f64, y: &[f64], name: &str) -> (Vec<f64>, Vec<f64>) {
    let argv: Vec<String> = std::iter::once(t).chain(y.iter().copied()).map(|v| format!("{v:?}")).collect();
    let run = Command::new(exe).args(&argv).output().expect("runs");
    assert!(run.status.success(), "{name}: a regular M at {y:?}");
    let text = String::from_utf8(run.stdout).unwrap();
    let mut lines: Vec<Vec<f64>> = text.lines().map(numbers).collect();
    assert_eq!(lines.len(), 2, "{text}");
    let n2 = y.len() * y.len();
    assert!(lines.iter().all(|line| line.len() == n2), "{name}: {text}");
    let fd = lines.pop().unwrap();
    (lines.pop().unwrap(), fd)
}

#[test]
fn the_symbolic_jacobian_matches_central_differences_of_the_compiled_rhs_and_the_interpreter() {
    let dir = TempDir::new("codegen-real-use", "jacobian");
    let models = [
        "damped-oscillator.toml",
        "foucault.toml",
        "spherical-pendulum.toml",
        "two-charges.toml",
        "double-pendulum.toml",
        "pendulum-cylindrical.toml",
        "projectile-drag.toml",
        "bead-on-wire.toml",
    ];
    let mut compared = 0;
    for name in models {
        let src =
            codegen(&[&example(name), "--lang", "c", "--form", "explicit", "--jacobian", "--prefix", "m"]);
        let model = load(example(name)).unwrap();
        let eom = derive_model(&model).unwrap();
        let system =
            FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values()).unwrap();
        let n = system.dimension();
        let exe = jacobian_program(&dir, name, &src, n, &parameters(&model), false);
        let mut rng = Lcg(29);
        for _ in 0..4 {
            let t = rng.next(0.0, 3.0);
            // states away from the coordinate singularities (theta = 0 of a spherical pendulum)
            let y: Vec<f64> = (0..n).map(|_| rng.next(0.3, 1.3)).collect();
            let (jac, fd_compiled) = run_jacobian_program(&exe, t, &y, name);
            assert_close_rows(&jac, &fd_compiled, n, &format!("{name}: compiled rhs"));
            let fd_interpreter = central_differences(&|y, dy| system.rhs(t, y, dy), &y);
            assert_close_rows(&jac, &fd_interpreter, n, &format!("{name}: interpreter"));
            // the rates' rows are exact unit rows
            for i in (0..n).step_by(2) {
                for j in 0..n {
                    assert_eq!(jac[i * n + j], if j == i + 1 { 1.0 } else { 0.0 }, "{name}: row {i}");
                }
            }
            if name == "damped-oscillator.toml" {
                // (6.82) m x'' + c x' + k x = F(t): d x''/dx = -k/m, d x''/dx' = -c/m
                let value =
                    |s: &str| model.parameter_values().iter().find(|(p, _)| p.to_string() == s).unwrap().1;
                let (m, k, c) = (value("m"), value("k_s"), value("c"));
                assert_eq!(jac[2..], [-k / m, -c / m], "{name}");
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 4 * models.len());
}

#[test]
fn the_mass_matrix_jacobian_matches_central_differences_of_the_compiled_rhs_and_the_interpreter() {
    let dir = TempDir::new("codegen-real-use", "mm-jacobian");
    let mut compared = 0;
    for name in ["double-pendulum.toml", "triple-pendulum.toml", "pendulum-on-cart.toml"] {
        let src =
            codegen(&[&example(name), "--lang", "c", "--form", "mass-matrix", "--jacobian", "--prefix", "m"]);
        let model = load(example(name)).unwrap();
        let form = motus::mechanics::derive_mass_matrix(&model.problem).unwrap();
        let system =
            MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values()).unwrap();
        let n = system.dimension(); // the states, 2 per coordinate
        let exe = jacobian_program(&dir, name, &src, n, &parameters(&model), true);
        let mut rng = Lcg(41);
        for _ in 0..4 {
            let y: Vec<f64> = (0..n).map(|_| rng.next(-1.0, 1.0)).collect();
            let (jac, fd_compiled) = run_jacobian_program(&exe, 0.0, &y, name);
            assert_close_rows(&jac, &fd_compiled, n, &format!("{name}: compiled rhs"));
            let fd_interpreter =
                central_differences(&|y, dy| system.try_rhs(0.0, y, dy).expect("regular"), &y);
            assert_close_rows(&jac, &fd_interpreter, n, &format!("{name}: interpreter"));
            compared += 1;
        }
    }
    assert_eq!(compared, 12);
}
