//! Issue 11, models: no silently wrong physics from divisors that vanish once the fixed
//! coordinates are in, linear-time diagnostics on large inputs, and the papercuts of names
//! and units. Each failure is a diagnostic with file, line:column, span and hint.

use motus::model::{ModelError, derive_model, load, parse_model};
use std::ffi::OsString;

fn data(name: &str) -> String {
    format!("{}/tests/data/models/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Load and derive `name`; the error.
fn model_error(name: &str) -> ModelError {
    match load(std::path::Path::new(&data(name))) {
        Err(e) => e,
        Ok(model) => derive_model(&model).expect_err("an undefined model"),
    }
}

/// The text of `e`'s span in `src`.
fn spanned<'s>(e: &ModelError, src: &'s str) -> &'s str {
    let span = e.span().expect("a span");
    &src[span.start..span.end]
}

#[test]
fn force_undefined_where_a_coordinate_is_fixed() {
    let name = "undefined-where-fixed.toml";
    let src = std::fs::read_to_string(data(name)).unwrap();
    let e = model_error(name);
    assert!(matches!(&e, ModelError::Force { .. }), "{e:?}");
    assert!(e.to_string().contains("undefined where r = l: division by `r - l`, which is 0 there"), "{e}");
    assert_eq!(spanned(&e, &src), "r - l");
    // the divisor, not the numerator: the second `r - l` on line 15
    assert_eq!(e.line_column(), Some((15, 26)));
    let report = e.report();
    assert!(report.contains(&format!("{name}:15:26")), "{report}");
    assert!(report.contains("free the coordinate"), "the hint: {report}");
}

#[test]
fn unit_of_a_vector_that_is_zero_where_fixed() {
    let name = "unit-of-zero.toml";
    let src = std::fs::read_to_string(data(name)).unwrap();
    let e = model_error(name);
    assert!(e.to_string().contains("undefined where z = 0: `unit` of `k*z`"), "{e}");
    assert_eq!(spanned(&e, &src), "z*k");
    assert_eq!(e.line_column(), Some((14, 20)));
}

#[test]
fn mass_undefined_where_a_coordinate_is_fixed() {
    let name = "mass-undefined-where-fixed.toml";
    let src = std::fs::read_to_string(data(name)).unwrap();
    let e = model_error(name);
    assert!(matches!(&e, ModelError::Parse { key, .. } if key == "mass"), "{e:?}");
    assert!(e.to_string().contains("undefined where r = l"), "{e}");
    assert_eq!(spanned(&e, &src), "r - l");
    assert_eq!(e.line_column(), Some((3, 20)));
    assert!(e.report().contains(&format!("{name}:3:20")), "{}", e.report());
}

#[test]
fn literal_zero_has_every_dimension() {
    let model = load(std::path::Path::new(&data("zero-with-units.toml"))).expect("z - 0 is a length");
    let eom = derive_model(&model).unwrap();
    assert_eq!(eom.equations.len(), 3);
    // a dimensionless number other than 0 is still refused where a length is due
    let src = std::fs::read_to_string(data("zero-with-units.toml")).unwrap().replace("(z - 0)", "(z - 1)");
    let e = parse_model("bad.toml", &src).expect_err("1 is no length");
    assert!(matches!(e, ModelError::Dimension { .. }), "{e:?}");
    assert_eq!(spanned(&e, &src), "1");
}

#[test]
fn names_start_with_a_letter() {
    let e = model_error("underscore-parameter.toml");
    assert!(matches!(&e, ModelError::InvalidName { name, .. } if name == "_"), "{e:?}");
    assert_eq!(e.line_column(), Some((5, 1)));
    assert!(e.hint().unwrap().contains("starting with a letter"));
    // the same for the other declared names: unknowns, particles, coordinate names
    let head = "[parameters]\nm = 1.0\n";
    for (src, name) in [
        (format!("{head}[coordinates]\nsystem = \"cartesian\"\n[unknowns]\n_N = \"normal\"\n"), "_N"),
        (
            format!(
                "{head}[particles._A]\nmass = \"m\"\n[particles._A.coordinates]\nsystem = \"cartesian\"\n"
            ),
            "_A",
        ),
        (
            format!(
                "{head}[particles.A]\nmass = \"m\"\n[particles.A.coordinates]\nsystem = \"cartesian\"\n\
                 names = [\"_x\", \"y\", \"z\"]\n"
            ),
            "_x",
        ),
    ] {
        let e = parse_model("bad.toml", &src).expect_err(name);
        assert!(matches!(&e, ModelError::InvalidName { name: n, .. } if n == name), "{e:?}");
    }
}

const PARAMETERS: &str = "[parameters]\nm = 1.0\ng = 9.81\nl = 2.0\na = 1.5\nb = 0.5\nx = 0.3\ny = 0.7\n";

/// A cylindrical pendulum (`r = l`, `z = 0`) with the force `f`.
fn pendulum(f: &str) -> String {
    format!(
        "{PARAMETERS}[coordinates]\nsystem = \"cylindrical\"\nfixed = {{ r = \"l\", z = \"0\" }}\n\
         [unknowns]\nT = \"rod tension\"\nN = \"normal force\"\n\
         [forces]\nsupport = \"-T*e_r + N*e_z\"\nf = \"{f}\"\n"
    )
}

/// Expressions that are 0 for every value of their symbols in the pendulum (with `r = l`,
/// `z = 0`, and so `r' = z' = 0`), in disguise.
const ZEROS: [&str; 16] = [
    "sin(x)^2 + cos(x)^2 - 1",
    "(a + b)^2 - a^2 - 2*a*b - b^2",
    "sqrt(x^2) - abs(x)",
    "cos(2*x) - 1 + 2*sin(x)^2",
    "cosh(y)^2 - sinh(y)^2 - 1",
    "(a - b)*(a + b) - a^2 + b^2",
    "2*sin(x)*cos(x) - sin(2*x)",
    "x - x",
    "r - l",
    "r^2 - l^2",
    "z",
    "sin(z)",
    "r*cos(phi) - l*cos(phi)",
    "r'",
    "z' + z",
    "(r - l)*phi'",
];

/// Multiples of a zero: still zero.
const SCALES: [&str; 3] = ["1", "-a/3", "x^2 + 1"];

/// Where a zero makes a force undefined: the force with `{}` for the zero, and the part
/// that must be reported (with `{}` for the zero).
const ROLES: [(&str, &str); 4] = [
    ("m*g*i/({})", "{}"),
    ("m*g*i*({})^(-1)", "{}"),
    ("m*g*unit(({})*k)", "({})*k"),
    ("m*g*i*log({})", "{}"),
];

/// Every disguised zero in every role is reported, at the part that is zero, whether it is
/// zero as written (refused when the model is read) or once `r = l` and `z = 0` are in
/// (refused by the derivation); never a force derived from a folded 0/0.
#[test]
fn disguised_zeros_are_reported_at_their_span() {
    let mut reported = 0;
    for zero in ZEROS {
        for scale in SCALES {
            let scaled = if scale == "1" { zero.to_owned() } else { format!("({scale})*({zero})") };
            for (role, part) in ROLES {
                let force = role.replace("{}", &scaled);
                let part = part.replace("{}", &scaled);
                let src = pendulum(&force);
                let e = match parse_model("zero.toml", &src) {
                    Err(e) => e,
                    Ok(model) => derive_model(&model).expect_err(&force),
                };
                assert!(
                    matches!(&e, ModelError::Parse { key, .. } | ModelError::Force { force: key, .. } if key == "f"),
                    "{force}: {e:?}"
                );
                let message = e.to_string();
                assert!(
                    message.contains("undefined") || message.contains("division by zero"),
                    "{force}: {message}"
                );
                // the part's bytes in the file: inside the force's string
                let at = src.find(&format!("f = \"{force}\"")).unwrap() + 5 + force.find(&part).unwrap();
                let span = e.span().unwrap();
                assert_eq!((span.start, span.end), (at, at + part.len()), "{force}: {message}");
                assert!(e.hint().is_some(), "{force}");
                reported += 1;
            }
        }
    }
    assert_eq!(reported, ZEROS.len() * SCALES.len() * ROLES.len());
    assert_eq!(reported, 192);
}

/// Divisors that vanish only somewhere are no error: the force derives.
#[test]
fn divisors_that_vanish_somewhere_pass() {
    for force in [
        "m*g*i/(x - 1)",
        "m*g*i/(r - 2*l)",
        "m*g*i/sin(phi)",
        "m*g*unit(r*e_r + z*k)",
        "m*g*i*log(phi^2 + 1)",
        "m*g*i*(phi - 1)^(-1)",
        "m*g*i/(sqrt(x^2) - x + 1)",
    ] {
        let model = parse_model("ok.toml", &pendulum(force)).unwrap_or_else(|e| panic!("{force}: {e}"));
        let eom = derive_model(&model).unwrap_or_else(|e| panic!("{force}: {e}"));
        assert_eq!(eom.equations.len(), 1, "{force}");
    }
}

/// `1/(sqrt(x^2) - x)` is 0/0 only where `x` is positive: refused in a model (parameters
/// are positive by default), accepted for a parameter declared `positive = false`.
#[test]
fn divisors_are_tested_under_the_parameters_signs() {
    let e = parse_model("pos.toml", &pendulum("m*g*i/(sqrt(x^2) - x)")).expect_err("x > 0");
    assert!(e.to_string().contains("sqrt(x^2) - x"), "{e}");
    let src = pendulum("m*g*i/(sqrt(x^2) - x)").replace("x = 0.3", "x = { value = -0.3, positive = false }");
    parse_model("real.toml", &src).unwrap();
}

fn motus(args: &[&str]) -> (u8, String, String) {
    let args: Vec<OsString> =
        std::iter::once("motus").chain(args.iter().copied()).map(OsString::from).collect();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(args, &mut out, &mut err);
    (code, String::from_utf8(out).unwrap(), String::from_utf8(err).unwrap())
}

/// 32,768 lines of `0/0`: each reported with its line (the lines indexed once, so the
/// reports take linear time; rescanning the file per report took over 20 s).
#[test]
fn many_diagnostics_in_one_file() {
    let n = 32_768;
    let path = std::env::temp_dir().join(format!("motus-hardening-{}-zeros.txt", std::process::id()));
    std::fs::write(&path, "0/0\n".repeat(n)).unwrap();
    let (code, out, err) = motus(&["simplify", "--file", path.to_str().unwrap()]);
    std::fs::remove_file(&path).unwrap();
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(err.matches("division by zero").count(), n);
    let name = path.display().to_string();
    assert!(err.contains(&format!("{name}:1:3")) && err.contains(&format!("{name}:{n}:3")), "line numbers");
    assert!(err.contains(&format!("{n} │ 0/0")), "the last line shown with its number");
}

/// 100,000 parameters (unused): read in linear time (declared names are looked up in a map,
/// not a list), and a clash at the end still located.
#[test]
fn many_parameters() {
    let n = 100_000;
    let mut src = String::from("[parameters]\nm = 1.0\n");
    for i in 0..n {
        src.push_str(&format!("p{i} = {i}.5\n"));
    }
    src.push_str("[coordinates]\nsystem = \"cartesian\"\n[forces]\nweight = \"-m*k\"\n");
    let model = parse_model("many.toml", &src).unwrap();
    assert_eq!(model.parameters.len(), n + 1);
    assert_eq!(
        model.parameter_values()[n],
        (motus::expr::Symbol::new(&format!("p{}", n - 1)), (n - 1) as f64 + 0.5)
    );
    assert_eq!(derive_model(&model).unwrap().equations.len(), 3);
    let clash = src.replace("[coordinates]", "[unknowns]\np7 = \"taken\"\n[coordinates]");
    let e = parse_model("many.toml", &clash).expect_err("p7 twice");
    assert!(matches!(e, ModelError::DuplicateName { .. }), "{e:?}");
    assert_eq!(e.line_column(), Some((n + 4, 1)));
}

/// `motus simplify` of a 10^6-term sum on a 256 KiB stack (it overflowed at 65,546 terms in
/// `check_divisors`): nothing recurses along the sum.
#[test]
fn simplify_a_million_terms_on_a_small_stack() {
    let n = 1_000_000;
    let (code, out, err) = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let path = std::env::temp_dir().join(format!("motus-hardening-{}-sum.txt", std::process::id()));
            std::fs::write(&path, vec!["x"; n].join(" + ")).unwrap();
            let result = motus(&["simplify", "--file", path.to_str().unwrap()]);
            std::fs::remove_file(&path).unwrap();
            result
        })
        .unwrap()
        .join()
        .expect("no stack overflow");
    assert_eq!((code, out.as_str(), err.as_str()), (0, "1000000*x\n", ""));
}
