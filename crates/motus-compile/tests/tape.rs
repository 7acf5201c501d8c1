//! Tapes on hand-picked expressions: what is shared, folded and lowered, and the errors.

use motus_compile::{CompileError, Inputs, Op, Scratch, Tape, TapeBuilder};
use motus_expr::{Expr, Func, Symbol, parse};

fn inputs() -> Inputs {
    let s = Symbol::new;
    Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y")], vec![s("a"), s("g")])
}

fn tape(src: &str) -> Tape {
    Tape::compile(&[parse(src).expect("parses")], &inputs()).expect("compiles")
}

/// The value of `src` at `t = 0.3`, `x = 0.7`, `x' = -1.1`, `y = 2.5`, `a = 1.5`, `g = 9.81`.
fn value(src: &str) -> f64 {
    let mut out = [0.0];
    tape(src).eval(0.3, &[0.7, -1.1, 2.5], &[1.5, 9.81], &mut out);
    out[0]
}

/// Tape and `motus_expr` evaluation agree at the point of [`value`].
#[track_caller]
fn check_value(src: &str, expected: f64) {
    let got = value(src);
    let tolerance = 1e-14 * expected.abs().max(1.0);
    assert!((got - expected).abs() <= tolerance, "{src}: tape gives {got}, expected {expected}");
    let e = parse(src).expect("parses");
    let env = |s: Symbol| match (s.name(), s.order()) {
        ("t", 0) => Some(0.3),
        ("x", 0) => Some(0.7),
        ("x", 1) => Some(-1.1),
        ("y", 0) => Some(2.5),
        ("a", 0) => Some(1.5),
        ("g", 0) => Some(9.81),
        _ => None,
    };
    let reference = e.eval(&env).expect("defined");
    assert!((got - reference).abs() <= tolerance, "{src}: tape gives {got}, eval {reference}");
}

#[test]
fn common_subexpressions_are_shared() {
    let t = tape("sin(x)^2 + sin(x)");
    assert_eq!(t.count(Op::Sin), 1, "{t}");
    assert_eq!(t.instructions().len(), 3, "sin, square, add:\n{t}");
    // across outputs, and through different expression nodes of the same value
    let outputs = [parse("cos(x)*g/a").unwrap(), parse("cos(x)*g/a + cos(x)").unwrap()];
    let t = Tape::compile(&outputs, &inputs()).unwrap();
    assert_eq!(t.count(Op::Cos), 1, "{t}");
    assert_eq!(t.count(Op::Div), 1, "{t}");
    // commutative operands are ordered: x*y and y*x are one product
    let mut b = TapeBuilder::new(inputs()).unwrap();
    let p = b.expr(&parse("sin(x*y)").unwrap(), "p").unwrap();
    let q = b.expr(&parse("cos(y*x)").unwrap(), "q").unwrap();
    let t = b.tape(&[p, q]).unwrap();
    assert_eq!(t.count(Op::Mul), 1, "{t}");
}

#[test]
fn constants_are_folded() {
    // 2*3 is folded by the expression constructors already; 2*pi, sqrt(2), sin(1) by the tape
    let t = tape("2*3*x");
    assert_eq!(t.instructions().len(), 1, "{t}");
    let t = tape("2*pi*x + sqrt(2)*sin(1)");
    assert_eq!(t.instructions().len(), 2, "a product and a sum:\n{t}");
    assert_eq!(t.count(Op::Sin), 0);
    assert_eq!(t.count(Op::Sqrt), 0);
    let c = 2f64.sqrt() * 1f64.sin();
    assert!(t.constants().contains(&c), "{:?}", t.constants());
    let t = tape("sin(1) + cos(2)*pi");
    assert!(t.instructions().is_empty(), "{t}");
    assert_eq!(value("sin(1) + cos(2)*pi"), 1f64.sin() + 2f64.cos() * std::f64::consts::PI);
}

#[test]
fn dead_code_is_dropped_and_slots_reused() {
    let mut b = TapeBuilder::new(inputs()).unwrap();
    let used = b.expr(&parse("x + y").unwrap(), "used").unwrap();
    b.expr(&parse("exp(sin(x))*cosh(y)").unwrap(), "unused").unwrap();
    let t = b.tape(&[used]).unwrap();
    assert_eq!(t.instructions().len(), 1, "{t}");
    assert_eq!(t.count(Op::Exp), 0);
    // a chain of 20 operations needs one temporary slot, not 20
    let chain = (0..20).fold("x".to_owned(), |acc, _| format!("sin({acc})"));
    let t = tape(&chain);
    assert_eq!(t.instructions().len(), 20);
    assert_eq!(t.slot_count(), 6 + 1, "inputs t, x, x', y, a, g and one temporary:\n{t}");
    let expected = (0..20).fold(0.7f64, |acc, _| acc.sin());
    assert_eq!(value(&chain), expected);
}

#[test]
fn sums_subtract_and_products_divide() {
    let t = tape("x - y");
    assert_eq!((t.count(Op::Sub), t.count(Op::Neg), t.instructions().len()), (1, 0, 1), "{t}");
    let t = tape("-x - y");
    assert_eq!((t.count(Op::Add), t.count(Op::Neg), t.instructions().len()), (1, 1, 2), "{t}");
    // parameters' factors are grouped, computed once per parameter values (the prelude), the
    // sign with them
    let t = tape("-g/a*sin(x)");
    assert_eq!((t.count(Op::Div), t.count(Op::Neg)), (1, 1), "{t}");
    assert_eq!(t.prelude().len(), 2, "g/a and its negation:\n{t}");
    assert_eq!(t.instructions().len(), 2, "sin and a product per call:\n{t}");
    let t = tape("2*g*x*x'/a + a*g + x + 3");
    assert_eq!(t.prelude().len(), 4, "2*g/a, a*g, and their sum with 3:\n{t}");
    assert_eq!(t.instructions().len(), 4, "x*x', its product with 2*g/a, two sums:\n{t}");
    check_value("-g/a*sin(x)", -9.81 / 1.5 * 0.7f64.sin());
    check_value("x - 2*y + 3", 0.7 - 5.0 + 3.0);
    check_value("x/3 + 2*x/3", 0.7);
    check_value("-x - y - a", -(0.7 + 2.5 + 1.5));
}

#[test]
fn powers() {
    // small integer powers are multiplications, negative ones a division
    for (src, muls) in [("x^2", 1), ("x^3", 2), ("x^4", 2), ("x^5", 3), ("x^8", 3), ("x^-1", 0), ("x^-3", 2)]
    {
        let t = tape(src);
        assert_eq!(t.count(Op::Mul), muls, "{src}:\n{t}");
        assert_eq!(t.count(Op::Powi(0)) + t.count(Op::Powf), 0, "{src}:\n{t}");
        assert_eq!(t.count(Op::Div), usize::from(src.contains('-')), "{src}:\n{t}");
    }
    for k in -7..=12 {
        let got = value(&format!("y^({k})"));
        let expected = 2.5f64.powi(k);
        assert!((got - expected).abs() <= 4.0 * f64::EPSILON * expected.abs(), "y^{k}: {got} vs {expected}");
        // negative bases
        let got = value(&format!("(-y)^({k})"));
        let expected = (-2.5f64).powi(k);
        assert!(
            (got - expected).abs() <= 4.0 * f64::EPSILON * expected.abs(),
            "(-y)^{k}: {got} vs {expected}"
        );
    }
    // large powers call powi
    let t = tape("x^100");
    assert_eq!(t.count(Op::Powi(100)), 1, "{t}");
    // (`f64::powi` of constants is folded by the compiler, which may round differently)
    let expected = 2.5f64.powi(100);
    assert!((value("y^100") / expected - 1.0).abs() < 1e-13);
    assert!((value("y^-100") * expected - 1.0).abs() < 1e-13);
    // roots
    assert_eq!(tape("sqrt(x)").count(Op::Sqrt), 1);
    let t = tape("y^(3/2)");
    assert_eq!((t.count(Op::Sqrt), t.count(Op::Mul), t.count(Op::Powf)), (1, 1, 0), "{t}");
    check_value("y^(3/2)", 2.5f64.powf(1.5));
    check_value("y^(-1/2)", 1.0 / 2.5f64.sqrt());
    check_value("y^(-5/2)", 2.5f64.powf(-2.5));
    assert_eq!(tape("y^(1/3)").count(Op::Cbrt), 1);
    check_value("(-8*y)^(1/3)", -(20f64.cbrt()));
    check_value("(-y)^(2/3)", 2.5f64.powf(2.0 / 3.0));
    check_value("(-y)^(1/5)", -(2.5f64.powf(0.2)));
    check_value("(-y)^(4/5)", 2.5f64.powf(0.8));
    check_value("y^(1/4)", 2.5f64.powf(0.25));
    check_value("y^x", 2.5f64.powf(0.7));
    assert!(value("(-y)^(1/4)").is_nan());
}

#[test]
fn every_scalar_function() {
    check_value("sin(x) + cos(x) + tan(x)", 0.7f64.sin() + 0.7f64.cos() + 0.7f64.tan());
    check_value("asin(x) + acos(x) + atan(y)", 0.7f64.asin() + 0.7f64.acos() + 2.5f64.atan());
    check_value("atan2(y, x') + atan2(x', y)", 2.5f64.atan2(-1.1) + (-1.1f64).atan2(2.5));
    check_value("sinh(x) + cosh(x) + tanh(x')", 0.7f64.sinh() + 0.7f64.cosh() + (-1.1f64).tanh());
    check_value("exp(x') + log(y)", (-1.1f64).exp() + 2.5f64.ln());
    check_value("abs(x') + sign(x') + sign(y) + sign(x - x)", 1.1 - 1.0 + 1.0 + 0.0);
    check_value("t*x", 0.3 * 0.7);
    for f in Func::ALL.into_iter().filter(|f| f.is_vector()) {
        let args = vec![Expr::var("x"); f.arity()];
        let err = Tape::compile(&[Expr::call(f, args)], &inputs()).unwrap_err();
        assert_eq!(err, CompileError::VectorFunction(f));
    }
}

#[test]
fn unknown_symbols_are_named() {
    let err = Tape::compile(&[parse("x").unwrap(), parse("gg*x").unwrap()], &inputs()).unwrap_err();
    let CompileError::UnknownSymbol { symbol, output, suggestion, .. } = &err else { panic!("{err:?}") };
    assert_eq!(
        (symbol.to_string(), output.as_str(), suggestion.map(|s| s.to_string())),
        ("gg".into(), "output 1", Some("g".into()))
    );
    assert_eq!(
        err.to_string(),
        "unknown symbol `gg` in output 1: it is neither the time, a state nor a parameter (did you mean `g`?)"
    );
    let err = Tape::compile(&[parse("x''").unwrap()], &inputs()).unwrap_err();
    assert!(matches!(err, CompileError::UnknownSymbol { higher_derivative: true, .. }), "{err:?}");
    assert!(err.hint().unwrap().contains("higher derivative"), "{:?}", err.hint());
    let err = Tape::compile(&[parse("omega").unwrap()], &inputs()).unwrap_err();
    assert!(err.hint().unwrap().contains("declare `omega` as a parameter"), "{:?}", err.hint());
    // inputs declared twice
    let s = Symbol::new;
    let twice = Inputs::new(s("t"), vec![s("x")], vec![s("x")]);
    assert_eq!(Tape::compile(&[], &twice).unwrap_err(), CompileError::DuplicateInput(s("x")));
}

#[test]
fn out_of_range_constants_are_errors() {
    let huge = Expr::pow(Expr::int(10), Expr::int(400));
    let err = Tape::compile(&[&huge * &Expr::var("x")], &inputs()).unwrap_err();
    assert!(matches!(err, CompileError::OutOfRange(_)), "{err:?}");
}

#[test]
fn shapes_are_checked() {
    let t = tape("x + a");
    let mut out = [0.0];
    assert_eq!(
        t.try_eval(0.0, &[1.0], &[1.0, 2.0], &mut out),
        Err(CompileError::Shape { what: "states", expected: 3, got: 1 })
    );
    assert!(t.try_eval(0.0, &[1.0, 0.0, 0.0], &[2.0, 0.0], &mut out).is_ok());
    assert_eq!(out, [3.0]);
    assert!(t.bind(&[1.0]).is_err());
}

#[test]
fn scratch_buffers_and_closures() {
    let (a, b) = (tape("x*g + 1/3"), tape("x*a - 2/7"));
    let mut scratch = Scratch::new();
    let (y, p) = ([2.0, 0.0, 0.0], [1.5, 9.81]);
    let mut out = [0.0];
    // one scratch alternating between tapes with different constants
    for _ in 0..3 {
        a.eval_with(&mut scratch, 0.0, &y, &p, &mut out);
        assert_eq!(out, [2.0 * 9.81 + 1.0 / 3.0]);
        b.eval_with(&mut scratch, 0.0, &y, &p, &mut out);
        assert_eq!(out, [2.0 * 1.5 - 2.0 / 7.0]);
    }
    let f = a.bind(&p).unwrap().into_fn();
    let g = f.clone();
    f(0.0, &y, &mut out);
    assert_eq!(out, [2.0 * 9.81 + 1.0 / 3.0]);
    g(0.0, &[1.0, 0.0, 0.0], &mut out);
    assert_eq!(out, [9.81 + 1.0 / 3.0]);
}

#[test]
fn tapes_are_deterministic() {
    let src = "sin(x)^2*g/a - cos(x')*exp(-t/a) + sqrt(x^2 + y^2)^3 + atan2(y, x)";
    let listing = tape(src).to_string();
    for _ in 0..3 {
        assert_eq!(tape(src).to_string(), listing);
    }
    assert!(listing.contains("= sin x\n"), "{listing}");
}
