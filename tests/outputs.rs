//! `[outputs]` (issue 15, item 2): quantities the user names, printed by `motus derive` as
//! functions of the state with the fixed coordinates (and their rates) put in, and the
//! mistakes a user makes writing them, each located in the file with a hint.

use motus::expr::{Assumptions, Symbol};
use motus_model::{ModelError, parse_model};

mod common;
use common::{assert_equiv, motus, p};

const MODEL: &str = "tests/data/outputs/pendulum-on-a-spring-rod.toml";

/// Each output of the driven-rod pendulum, by hand from its definition with
/// r = l + a*sin(w*t), r' = a*w*cos(w*t) put in.
#[test]
fn outputs_are_functions_of_the_state() {
    let (code, json, err) = motus(&["derive", "--format", "json", MODEL]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let outputs = v["outputs"].as_array().expect("outputs");
    let r = "(l + a*sin(w*t))";
    let rate = "(a*w*cos(w*t))";
    let want = [
        ("x_bob", format!("{r}*cos(phi)")),
        ("y_bob", format!("{r}*sin(phi)")),
        ("height", format!("l - {r}*cos(phi)")),
        ("speed_squared", format!("{rate}^2 + {r}^2*phi'^2")),
        ("lengthening", rate.to_owned()),
    ];
    assert_eq!(outputs.len(), want.len());
    let positive = Assumptions::positive(["m", "g", "l", "a", "w"].map(Symbol::new));
    for (o, (name, by_hand)) in outputs.iter().zip(&want) {
        assert_eq!(o["name"], *name);
        let got = p(o["expr"].as_str().expect("text"));
        assert!(!got.contains(Symbol::new("r")) && !got.contains(Symbol::with_order("r", 1)), "{got}");
        assert_equiv(&got, &p(by_hand), &positive, name);
    }
    // the text form lists them after the reactions, in the file's order
    let (_, text, _) = motus(&["derive", MODEL]);
    let block = text.split("outputs:\n").nth(1).expect("an outputs block");
    let names: Vec<&str> = block.lines().map(|l| l.trim().split(" = ").next().unwrap_or("")).collect();
    assert_eq!(names, want.map(|(n, _)| n));
    // and LaTeX has a row for each
    let (_, latex, _) = motus(&["derive", "--format", "latex", MODEL]);
    assert!(latex.contains(r"\mathrm{lengthening} &= a w\cos\left(t w\right)"), "{latex}");
}

/// A model without `[outputs]` has no `outputs` key in its JSON (other models' output is
/// unchanged).
#[test]
fn no_outputs_no_key() {
    let (_, json, _) = motus(&["derive", "--format", "json", "examples/pendulum-cylindrical.toml"]);
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    assert!(v.get("outputs").is_none(), "{json}");
}

const HEAD: &str = "[parameters]\nm = { value = 1.0, unit = \"kg\" }\ng = { value = 9.81, unit = \"m/s^2\" }\n\
    l = { value = 2.0, unit = \"m\" }\n[coordinates]\nsystem = \"cylindrical\"\nfixed = { r = \"l\", z = \"0\" }\n\
    [unknowns]\nT = \"rod tension\"\n[forces]\nweight = \"m*g*i\"\ntension = \"-T*e_r\"\n[outputs]\n";

/// The error of a model whose `[outputs]` ends with `line`, its text at the error's span, and
/// its report (which names the file, line and column).
fn error(line: &str) -> (ModelError, String) {
    let src = format!("{HEAD}{line}\n");
    let e = parse_model("bad.toml", &src).expect_err("a bad output");
    let (l, c) = e.line_column().expect("located");
    assert!(e.report().contains(&format!("bad.toml:{l}:{c}")), "{}", e.report());
    let at = e.span().map(|s| src[s.start..s.end].to_owned()).unwrap_or_default();
    (e, at)
}

#[test]
fn mistakes_in_outputs() {
    // a name the model does not have: the nearest one
    let (e, at) = error("h = \"l*(1 - cos(ph))\"");
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "ph"), "{e:?}");
    assert_eq!(at, "ph");
    assert_eq!(e.hint().as_deref(), Some("did you mean `phi`?"));
    // an acceleration is not part of the state
    let (e, at) = error("a_t = \"l*phi''\"");
    assert_eq!(at, "phi''");
    assert!(e.hint().is_some_and(|h| h.contains("higher derivative")), "{e:?}");
    // a reaction is printed and simulated already
    let (e, _) = error("pull = \"2*T\"");
    assert!(e.hint().is_some_and(|h| h.contains("unknown reaction")), "{e:?}");
    // a name that is taken
    let (e, at) = error("g = \"l*phi'\"");
    assert!(matches!(&e, ModelError::DuplicateName { name, .. } if name == "g"), "{e:?}");
    assert_eq!(at, "g");
    let (e, _) = error("phi = \"l*phi'\"");
    assert!(matches!(&e, ModelError::DuplicateName { .. }), "{e:?}");
    // a name that is not one
    let (e, _) = error("\"2h\" = \"l\"");
    assert!(matches!(&e, ModelError::InvalidName { .. }), "{e:?}");
    // a table needs its expression, and knows its keys
    let (e, _) = error("h = { unit = \"m\" }");
    assert!(matches!(&e, ModelError::MissingKey { key: "expr", .. }), "{e:?}");
    let (e, at) = error("h = { expr = \"l\", units = \"m\" }");
    assert!(matches!(&e, ModelError::UnknownKey { .. }), "{e:?}");
    assert_eq!(at, "units");
    // a unit that is not one, and a dimension that is not the unit's
    let (e, _) = error("h = { expr = \"l\", unit = \"furlong\" }");
    assert!(matches!(&e, ModelError::BadUnit { what: "output", name, .. } if name == "h"), "{e:?}");
    let (e, _) = error("h = { expr = \"l*phi'\", unit = \"m\" }");
    assert!(matches!(&e, ModelError::Dimension { .. }), "{e:?}");
    assert!(e.to_string().contains("output `h`"), "{e}");
    // an output must be an expression
    let (e, _) = error("h = true");
    assert!(matches!(&e, ModelError::WrongType { .. }), "{e:?}");
}

/// `simulate` adds each output as a column after the reactions, at every row the value of
/// its definition (here evaluated by hand from the row's `t`, `phi`, `phi'`), with `--set`
/// parameters in; the library's trajectory has the same columns.
#[test]
fn outputs_are_columns_of_a_run() {
    let run = motus::Model::load(MODEL)
        .and_then(|m| m.simulate(&motus::Settings::default().t_end(3.0).dt(0.1).set("a", 0.2)))
        .expect("runs");
    let names = run.names().to_vec();
    assert_eq!(names, ["t", "phi", "phi'", "T", "x_bob", "y_bob", "height", "speed_squared", "lengthening"]);
    let (l, a, w) = (2.0, 0.2, 3.0);
    let col = |n: &str| run.column(n).expect(n);
    let mut compared = 0;
    for i in 0..run.len() {
        let (t, phi, rate) = (col("t")[i], col("phi")[i], col("phi'")[i]);
        let r = l + a * (w * t).sin();
        let r_rate = a * w * (w * t).cos();
        let by_hand = [
            ("x_bob", r * phi.cos()),
            ("y_bob", r * phi.sin()),
            ("height", l - r * phi.cos()),
            ("speed_squared", r_rate * r_rate + r * r * rate * rate),
            ("lengthening", r_rate),
        ];
        for (n, want) in by_hand {
            assert!(
                (col(n)[i] - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{n} at t = {t}: {} vs {want}",
                col(n)[i]
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 5 * 31);
    // the command line writes the same header
    let (code, csv, err) = motus(&["simulate", MODEL, "--t-end", "0.2", "--dt", "0.1"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(csv.lines().next(), Some("t,phi,phi',T,x_bob,y_bob,height,speed_squared,lengthening"));
}

/// An output without a value at a row (`1/sin(phi)` at `phi = 0`) stops the run with a
/// message naming it, never a silent `inf` column.
#[test]
fn an_output_without_a_value_is_an_error() {
    let src = format!("{HEAD}cosecant = \"1/sin(phi)\"\n[initial]\nphi = 0.0\n\"phi'\" = 0.0\n");
    let m = motus::Model::from_toml_named("bad.toml", &src).expect("reads");
    let e = m.simulate(&motus::Settings::default().t_end(1.0)).expect_err("no value at phi = 0");
    assert!(e.to_string().contains("the output `cosecant` is not finite at t = 0"), "{e}");
}
