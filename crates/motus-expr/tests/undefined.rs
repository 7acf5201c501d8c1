//! The undefined value: built by the constructors at every division by zero and every
//! constant outside a function's domain, absorbing in every operation, never folded to a
//! number by the normal form, printed `undefined` and read back.

use motus_expr::{Assumptions, Expr, Normalizer, Symbol, parse};

fn e(src: &str) -> Expr {
    parse(src).unwrap_or_else(|err| panic!("{src}: {err:?}"))
}

fn positive(names: &[&str]) -> Assumptions {
    let mut a = Assumptions::real();
    for n in names {
        a.assume_positive(Symbol::new(n));
    }
    a
}

#[test]
fn constructors_make_undefined_values() {
    for src in [
        "0^(-1)",
        "1/0",
        "0/0",
        "0*(1/0)",
        "x/0",
        "0^(-1/2)",
        "log(0)",
        "log(-2)",
        "asin(2)",
        "acos(-3/2)",
        "tan(pi/2)",
        "tan(-3*pi/2)",
        "atan2(0, 0)",
        "acos(1)/acos(1)",
        "log(0) - log(0)",
        "sin(pi)/sin(pi)",
        "1/(log(1))",
        "undefined",
        "x + undefined",
        "0*undefined",
        "undefined^0",
        "sin(undefined)",
    ] {
        let v = e(src);
        assert!(v.is_undefined(), "{src} gave {v}");
        assert!(v.contains_undefined(), "{src}");
        assert_eq!(v.to_string(), "undefined", "{src}");
    }
}

#[test]
fn exact_special_values_are_folded() {
    for (src, value) in [
        ("acos(1)", "0"),
        ("acos(0)", "pi/2"),
        ("acos(-1)", "pi"),
        ("asin(0)", "0"),
        ("asin(1)", "pi/2"),
        ("asin(-1)", "-pi/2"),
        ("atan(0)", "0"),
        ("atan(1)", "pi/4"),
        ("atan(-1)", "-pi/4"),
        ("atan2(0, 2)", "0"),
        ("atan2(0, -2)", "pi"),
        ("atan2(3, 0)", "pi/2"),
        ("atan2(-3, 0)", "-pi/2"),
        ("log(1)", "0"),
        ("sinh(0)", "0"),
        ("tanh(0)", "0"),
        ("cosh(0)", "1"),
        ("exp(0)", "1"),
        ("sin(pi)", "0"),
        ("sin(pi/2)", "1"),
        ("sin(-pi/2)", "-1"),
        ("cos(pi)", "-1"),
        ("cos(pi/2)", "0"),
        ("cos(3*pi)", "-1"),
        ("tan(pi)", "0"),
        ("tan(0)", "0"),
        ("0^0", "1"),
        ("x^0", "1"),
        ("0^2", "0"),
    ] {
        assert_eq!(e(src).to_string(), value, "{src}");
    }
    // and the values agree with f64 (an oracle independent of the folding)
    for (src, f) in [
        ("acos(0)", 0f64.acos()),
        ("asin(-1)", (-1f64).asin()),
        ("atan(1)", 1f64.atan()),
        ("atan2(-3, 0)", (-3f64).atan2(0.0)),
        ("atan2(0, -2)", 0f64.atan2(-2.0)),
    ] {
        let v = e(src).eval(&|_| None).expect("a value");
        assert!((v - f).abs() < 1e-15, "{src}: {v} vs {f}");
    }
}

#[test]
fn defined_values_stay_defined() {
    for src in ["x/x", "0/x", "log(x)", "asin(x)", "0^x", "sqrt(-1)", "tan(x)", "atan2(y, x)", "1/2"] {
        assert!(!e(src).contains_undefined(), "{src}");
    }
}

#[test]
fn undefined_reads_back_in_every_position() {
    for src in ["undefined", "log(0)", "x + 1/0"] {
        let v = e(src);
        assert_eq!(e(&v.to_string()), v, "{src}");
    }
    assert_eq!(motus_expr::to_latex(&Expr::undefined()), "\\text{undefined}");
    let names = |s: Symbol| s.to_string();
    assert!(motus_expr::to_rust(&Expr::undefined(), &names).is_err(), "no Rust code for undefined");
    assert!(motus_expr::to_c(&Expr::undefined(), &names).is_err(), "no C code for undefined");
}

#[test]
fn evaluation_and_derivatives_of_undefined() {
    let u = Expr::undefined();
    assert!(u.eval(&|_| Some(1.0)).is_err());
    assert!(u.eval_with_error(&|_| Some(1.0)).is_err());
    assert!(u.eval_complex(&|_| None).is_err());
    let x = Symbol::new("x");
    assert!(u.diff(x).expect("differentiable").is_undefined(), "d/dx undefined is not 0");
}

#[test]
fn normal_form_never_folds_undefined() {
    let real = Assumptions::real();
    let pos = positive(&["x"]);
    for (src, assumptions) in [
        ("(sqrt(x^2) - x)/(sqrt(x^2) - x)", &pos),
        ("1/(sqrt(x^2) - x)", &pos),
        ("(sqrt(x^2) - x)^(-2)", &pos),
        ("log(sqrt(x^2) - x)", &pos),
        ("x/(sin(x)^2 + cos(x)^2 - 1)", &real),
        ("(x - x)^(-1/2)", &real),
        ("tan(x + pi/2 - x)", &real),
        ("1/(exp(log(y)) - y)", &pos),
        ("(x + 1)/((x + 1)^2 - x^2 - 2*x - 1)", &real),
        ("y - y + 1/((x+1)*(x-1) - x^2 + 1)", &real),
    ] {
        let v = e(src);
        let mut n = Normalizer::new(assumptions);
        assert!(n.normalize(&v).is_undefined(), "{src}: {}", v.normal(assumptions));
        assert!(n.is_undefined(&v), "{src}");
        assert!(!n.is_zero(&v), "{src}");
        assert!(v.normal(assumptions).is_undefined(), "{src}");
        assert!(v.is_undefined_under(assumptions), "{src}");
        assert!(!v.is_identically_zero_under(assumptions), "{src}");
        assert!(!v.equivalent(&v, assumptions), "{src}: undefined equals nothing");
        assert!(!v.equivalent(&Expr::zero(), assumptions), "{src}");
    }
    // removable singularities are still cancelled: only divisors that ARE zero are undefined
    for (src, value) in
        [("x/x", "1"), ("(x^2 - 1)/(x - 1)", "x + 1"), ("(sqrt(x^2) - x)/(sqrt(x^2) - x)", "1")]
    {
        let v = e(src);
        assert_eq!(v.normal(&real).to_string(), value, "{src}");
        assert!(!v.is_undefined_under(&real), "{src}");
    }
}

#[test]
fn zero_under_assumptions() {
    let pos = positive(&["x"]);
    let v = e("sqrt(x^2) - x");
    assert!(v.is_identically_zero_under(&pos));
    assert!(!v.is_identically_zero_under(&Assumptions::real()));
    assert!(!v.is_identically_zero());
    assert!(e("sin(x)^2 + cos(x)^2 - 1").is_identically_zero());
    assert!(!e("1/0").is_identically_zero());
}
