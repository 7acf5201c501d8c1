//! The parser on the expressions of the brief, one test per kind of error (kind, exact span
//! and, for some, the rendered report), spans of the syntax tree, and inputs that try to make
//! the parser crash, hang or allocate without bound.

use motus_expr::{
    AstKind, BigRational, BinOp, Callee, Expr, Func, NumberProblem, ParseError, ParseErrorKind, Span, Symbol,
    check_divisors_real, parse, parse_ast,
};

/// `src` parses, and the result prints as `expected`.
#[track_caller]
fn check(src: &str, expected: &str) {
    match parse(src) {
        Ok(e) => assert_eq!(e.to_string(), expected, "parsing {src:?}"),
        Err(errors) => panic!("{src:?} did not parse:\n{}", ParseError::report_all(&errors, "t", src)),
    }
}

fn v(name: &str) -> Expr {
    Expr::var(name)
}

fn q(n: i64, d: i64) -> Expr {
    Expr::rational(n, d)
}

#[test]
fn expressions_of_the_brief() {
    for (src, printed) in [
        ("-c*speed*vel", "-c*speed*vel"),
        ("m*g*(sin(a)*i - cos(a)*j)", "g*m*(i*sin(a) - j*cos(a))"),
        ("phi''", "phi''"),
        ("q*(E*k + cross(vel, B*k))", "q*(E*k + cross(vel, B*k))"),
        ("(R^2 + z^2)^(3/2)", "(R^2 + z^2)^(3/2)"),
        ("9.81", "981/100"),
        ("1/2*x", "x/2"),
        ("-x^2", "-x^2"),
        ("2^-1", "1/2"),
        ("sqrt(x)", "sqrt(x)"),
        ("x/(2*y)", "x/(2*y)"),
        ("a - (b - c)", "a - (b - c)"),
        ("m0/sqrt(1 - s'^2/c^2)", "m0/sqrt(1 - s'^2/c^2)"),
        ("Omega*(-cos(lambda)*i + sin(lambda)*k)", "Omega*(k*sin(lambda) - i*cos(lambda))"),
        ("-T*e_r", "-T*e_r"),
        ("nu*N", "N*nu"),
        ("atan2(y, x) + dot(pos, vel) + norm(unit(vel))", "atan2(y, x) + dot(pos, vel) + norm(unit(vel))"),
        ("2*pi", "2*pi"),
    ] {
        check(src, printed);
    }
}

#[test]
fn structure_of_what_is_parsed() {
    let (x, y) = (v("x"), v("y"));
    assert_eq!(parse("phi''"), Ok(Expr::sym(Symbol::with_order("phi", 2))));
    assert_eq!(parse("pi"), Ok(Expr::pi()));
    assert_eq!(parse("1/2*x"), Ok(q(1, 2) * x.clone()));
    assert_eq!(parse("-x^2"), Ok(Expr::neg(Expr::powi(x.clone(), 2))));
    assert_eq!(parse("(-x)^2"), Ok(Expr::powi(x.clone(), 2)));
    assert_eq!(parse("x^-y"), Ok(Expr::pow(x.clone(), Expr::neg(y.clone()))));
    assert_eq!(parse("x^y^2"), Ok(Expr::pow(x.clone(), Expr::powi(y.clone(), 2))));
    assert_eq!(parse("2^3^2"), Ok(Expr::int(512)), "right-associative");
    assert_eq!(parse("-2^2"), Ok(Expr::int(-4)), "the sign binds looser than ^");
    assert_eq!(parse("-x*y"), Ok(Expr::mul(vec![Expr::int(-1), x.clone(), y.clone()])));
    assert_eq!(parse("x - y - 1"), Ok(Expr::sub(Expr::sub(x.clone(), y.clone()), Expr::one())));
    assert_eq!(parse("x/y/2"), Ok(Expr::div(Expr::div(x.clone(), y.clone()), Expr::int(2))));
    assert_eq!(parse("+x"), Ok(x.clone()));
    assert_eq!(parse("- -x"), Ok(x.clone()));
    assert_eq!(parse("sqrt(x + y)"), Ok(Expr::sqrt(&x + &y)));
    assert_eq!(parse("atan2(y, x)"), Ok(Expr::call(Func::Atan2, vec![y.clone(), x.clone()])));
    assert_eq!(parse(" \t(\n x )\r\n"), Ok(x));
}

#[test]
fn numbers_are_exact() {
    let n = |src: &str| parse(src).unwrap().as_num().cloned().unwrap();
    let r = |a: i64, b: i64| BigRational::new(a.into(), b.into());
    assert_eq!(n("0.1"), r(1, 10));
    assert_eq!(n("9.81"), r(981, 100));
    assert_eq!(n("1e-3"), r(1, 1000));
    assert_eq!(n("2.5E4"), r(25000, 1));
    assert_eq!(n("2.5e+4"), r(25000, 1));
    assert_eq!(n(".5"), r(1, 2));
    assert_eq!(n("5."), r(5, 1));
    assert_eq!(n("007"), r(7, 1));
    assert_eq!(n("1e0"), r(1, 1));
    assert_eq!(n("1.25e-0001"), r(1, 8));
    assert_eq!(parse("1e1000").unwrap().to_string(), format!("1{}", "0".repeat(1000)));
    assert_eq!(n(&format!("0.{}1", "0".repeat(998))), BigRational::new(1.into(), num_bigint_pow10(999)));
    // the largest allowed: 100000 digits, exponent ±100000
    let big = format!("{}.{}e-100000", "7".repeat(50_000), "3".repeat(50_000));
    assert!(parse(&big).unwrap().as_num().is_some());
}

fn num_bigint_pow10(k: usize) -> motus_expr::BigInt {
    format!("1{}", "0".repeat(k)).parse().unwrap()
}

// ----- syntax tree and spans -------------------------------------------------------------

#[test]
fn symbols_are_found_with_their_spans() {
    let src = "q*(E*k + cross(vel, B*k)) - phi''";
    let ast = parse_ast(src).unwrap();
    let found: Vec<(String, &str, Span)> = ast
        .symbols_with_spans()
        .into_iter()
        .map(|(s, span)| (s.to_string(), &src[span.start..span.end], span))
        .collect();
    let expected = [
        ("q", 0..1),
        ("E", 3..4),
        ("k", 5..6),
        ("vel", 15..18),
        ("B", 20..21),
        ("k", 22..23),
        ("phi''", 28..33),
    ];
    assert_eq!(found.len(), expected.len());
    for ((name, text, span), (want, range)) in found.iter().zip(expected) {
        assert_eq!((name.as_str(), *text, *span), (want, want, Span::from(range)));
    }
    assert_eq!(ast.to_expr(), parse(src).unwrap());
}

#[test]
fn nodes_carry_their_spans() {
    let src = "(a + b)*sqrt(c) - -d";
    let ast = parse_ast(src).unwrap();
    assert_eq!(ast.span, Span::new(0, 20));
    let AstKind::Sum(terms) = &ast.kind else { panic!("{ast:?}") };
    let [(BinOp::Add, product), (BinOp::Sub, negation)] = [&terms[0], &terms[1]].map(|t| (t.op, &t.ast))
    else {
        panic!("{terms:?}")
    };
    assert_eq!(terms.len(), 2);
    assert_eq!(product.span, Span::new(0, 15), "includes the parentheses of its operand");
    let AstKind::Product(factors) = &product.kind else { panic!("{product:?}") };
    let [sum, call] = [&factors[0].ast, &factors[1].ast];
    assert_eq!(factors[0].upto, Span::new(0, 7), "the chain up to it, with its parentheses");
    assert_eq!(sum.span, Span::new(1, 6), "the sum itself, inside its parentheses");
    assert!(matches!(&call.kind, AstKind::Call { func: Callee::Sqrt, args } if args.len() == 1));
    assert_eq!(call.span, Span::new(8, 15));
    assert!(matches!(negation.kind, AstKind::Neg(_)));
    assert_eq!(negation.span, Span::new(18, 20));
    assert!(matches!(parse_ast("pi").unwrap().kind, AstKind::Pi));
    let cos = parse_ast("cos(x)").unwrap();
    assert!(matches!(cos.kind, AstKind::Call { func: Callee::Func(Func::Cos), .. }));
}

// ----- errors ----------------------------------------------------------------------------

/// `src` fails with exactly one error, of `kind`, at `span`.
#[track_caller]
fn fails(src: &str, kind: ParseErrorKind, span: std::ops::Range<usize>) -> ParseError {
    let errors = parse(src).expect_err(src);
    assert_eq!(errors.len(), 1, "{src:?}: {errors:?}");
    let err = errors.into_iter().next().unwrap();
    assert_eq!(err.kind, kind, "{src:?}");
    assert_eq!(err.span, Span::from(span), "{src:?}");
    assert_eq!(err.to_string(), err.message());
    assert!(!err.message().ends_with('.'));
    err
}

#[test]
fn unknown_function() {
    let err = fails("sinn(x)", ParseErrorKind::UnknownFunction { name: "sinn".into() }, 0..4);
    assert_eq!(err.message(), "unknown function `sinn`");
    assert_eq!(err.hint().as_deref(), Some("did you mean `sin`?"));
    insta::assert_snapshot!("unknown_function", err.report("model.toml", "sinn(x)"));

    let hint = |src: &str| parse(src).unwrap_err()[0].hint().unwrap();
    assert_eq!(hint("atna(y)"), "did you mean `atan`?");
    assert_eq!(hint("sqr(y)"), "did you mean `sqrt`?");
    assert_eq!(hint("ln(y)"), "did you mean `log`?");
    assert_eq!(hint("arctan(y)"), "did you mean `atan`?");
    assert!(hint("m(x + 1)").ends_with("to multiply, write `m*(…)`"), "{}", hint("m(x + 1)"));
    fails("x'(t)", ParseErrorKind::UnknownFunction { name: "x'".into() }, 0..2);
}

#[test]
fn wrong_arity() {
    let kind = ParseErrorKind::WrongArity { func: "atan2".into(), expected: 2, found: 1 };
    let err = fails("atan2(x)", kind, 0..8);
    assert_eq!(err.message(), "`atan2` takes 2 arguments but 1 was given");
    assert_eq!(err.hint().as_deref(), Some("write `atan2(y, x)`"));
    insta::assert_snapshot!("wrong_arity", err.report("model.toml", "atan2(x)"));

    let kind = ParseErrorKind::WrongArity { func: "sin".into(), expected: 1, found: 2 };
    let err = fails("1 + sin(x, y)", kind, 4..13);
    assert_eq!(err.message(), "`sin` takes 1 argument but 2 were given");
    let kind = ParseErrorKind::WrongArity { func: "sqrt".into(), expected: 1, found: 0 };
    fails("sqrt()", kind, 0..6);
}

#[test]
fn unclosed_paren() {
    let err = fails("(x + y", ParseErrorKind::UnclosedParen, 0..1);
    assert_eq!(err.message(), "unclosed parenthesis");
    insta::assert_snapshot!("unclosed_paren", err.report("model.toml", "(x + y"));
    fails("2*sin(x", ParseErrorKind::UnclosedParen, 5..6);
    fails("((x) + (y)", ParseErrorKind::UnclosedParen, 0..1);
}

#[test]
fn unmatched_close_paren() {
    let err = fails("x + y)", ParseErrorKind::UnmatchedCloseParen, 5..6);
    assert_eq!(err.message(), "unmatched closing parenthesis");
    insta::assert_snapshot!("unmatched_close_paren", err.report("model.toml", "x + y)"));
    // reading goes on after it
    let errors = parse("x) * y)").unwrap_err();
    let spans: Vec<Span> = errors.iter().map(|e| e.span).collect();
    assert_eq!(spans, [Span::new(1, 2), Span::new(6, 7)]);
}

#[test]
fn trailing_input() {
    let kind = ParseErrorKind::TrailingInput { found: "name `y`".into() };
    let err = fails("x y", kind, 2..3);
    assert_eq!(err.message(), "unexpected name `y` after a complete expression");
    insta::assert_snapshot!("trailing_input", err.report("model.toml", "x y"));
    // the span runs to the end of the input
    fails("2*x 3 + y ", ParseErrorKind::TrailingInput { found: "number `3`".into() }, 4..9);
}

#[test]
fn empty() {
    let err = fails("", ParseErrorKind::Empty, 0..0);
    assert_eq!(err.message(), "empty expression");
    insta::assert_snapshot!("empty", err.report("model.toml", ""));
    fails("   ", ParseErrorKind::Empty, 0..3);
}

#[test]
fn unexpected_token() {
    let kind = |expected: &str, found: &str| ParseErrorKind::UnexpectedToken {
        expected: expected.into(),
        found: found.into(),
    };
    let err = fails("x +", kind("an expression", "end of input"), 3..3);
    assert_eq!(err.message(), "expected an expression, found end of input");
    insta::assert_snapshot!("unexpected_end", err.report("model.toml", "x +"));
    let err = fails("x**2", kind("an operator", "`**`"), 1..3);
    assert_eq!(err.hint().as_deref(), Some("powers are written with `^`, as in `x^2`"));
    fails("(x y)", kind("an operator or `)`", "name `y`"), 3..4);
    fails("atan2(x y)", kind("`,` or `)`", "name `y`"), 8..9);
    fails("atan2(x, )", kind("an expression", "`)`"), 9..10);
    fails("()", kind("an expression", "`)`"), 1..2);
    fails("x*/y", kind("an expression", "`/`"), 2..3);
    fails("(*x)", kind("an expression", "`*`"), 1..2);
    let err = fails("2*sin x", kind("`(` after the function name `sin`", "name `x`"), 6..7);
    assert_eq!(err.hint().as_deref(), Some("`sin` is a function: call it as `sin(…)`"));
}

#[test]
fn invalid_number() {
    let invalid = |text: &str, problem| ParseErrorKind::InvalidNumber { text: text.into(), problem };
    let err = fails("3..4", invalid("3..4", NumberProblem::Malformed), 0..4);
    assert_eq!(err.message(), "invalid number `3..4`");
    insta::assert_snapshot!("invalid_number", err.report("model.toml", "3..4"));
    let err = fails("1 + 2x", invalid("2x", NumberProblem::MissingOperator { number_len: 1 }), 4..6);
    assert_eq!(err.hint().as_deref(), Some("to multiply, write `2*x`"));
    fails("1e", invalid("1e", NumberProblem::MissingOperator { number_len: 1 }), 0..2);
    fails("1.2.3", invalid("1.2.3", NumberProblem::Malformed), 0..5);
    let err = fails("1e999999999", invalid("1e999999999", NumberProblem::ExponentTooLarge), 0..11);
    assert_eq!(err.message(), "the exponent of number `1e999999999` is too large");
    fails("2e-100001", invalid("2e-100001", NumberProblem::ExponentTooLarge), 0..9);
    let long = "9".repeat(100_001);
    let errors = parse(&long).unwrap_err();
    assert!(matches!(
        &errors[0].kind,
        ParseErrorKind::InvalidNumber { text, problem: NumberProblem::TooManyDigits } if text.ends_with('…')
    ));
    assert_eq!(errors[0].span, Span::new(0, 100_001));
}

#[test]
fn unexpected_char() {
    let err = fails("x $ y", ParseErrorKind::UnexpectedChar { ch: '$' }, 2..3);
    assert_eq!(err.message(), "unexpected character `$`");
    insta::assert_snapshot!("unexpected_char", err.report("model.toml", "x $ y"));
    // spans are bytes: `φ` is two
    let err = fails("2*φ", ParseErrorKind::UnexpectedChar { ch: 'φ' }, 2..4);
    assert!(err.hint().unwrap().contains("`phi`"));
    let err = fails("(x)'", ParseErrorKind::UnexpectedChar { ch: '\'' }, 3..4);
    assert!(err.hint().unwrap().contains("`x'`"));
    fails("x × y", ParseErrorKind::UnexpectedChar { ch: '×' }, 2..4);
}

#[test]
fn too_deep_and_too_many_primes() {
    // 256 levels are fine, in a test thread's small stack
    let ok = format!("{}x{}", "(".repeat(255), ")".repeat(255));
    assert_eq!(parse(&ok), Ok(v("x")));
    let ok = format!("{}x{}", "sin(".repeat(255), ")".repeat(255));
    assert!(parse(&ok).is_ok());
    let deep = format!("{}x{}", "(".repeat(300), ")".repeat(300));
    fails(&deep, ParseErrorKind::TooDeep { limit: 256 }, 256..257);
    fails(&"-".repeat(100_000), ParseErrorKind::TooDeep { limit: 256 }, 256..257);
    let tower = vec!["x"; 1000].join("^");
    assert!(matches!(parse(&tower).unwrap_err()[0].kind, ParseErrorKind::TooDeep { .. }));
    fails(&"(".repeat(1_000_000), ParseErrorKind::TooDeep { limit: 256 }, 256..257);

    assert_eq!(parse(&format!("x{}", "'".repeat(255))), Ok(Expr::sym(Symbol::with_order("x", 255))));
    fails(&format!("x{}", "'".repeat(256)), ParseErrorKind::TooManyPrimes { count: 256 }, 0..257);
}

#[test]
fn independent_errors_are_all_reported() {
    let src = "sinn(x) + atan2(y) + $ + (z";
    let errors = parse(src).unwrap_err();
    let got: Vec<(&str, Span)> = errors
        .iter()
        .map(|e| {
            let name = match e.kind {
                ParseErrorKind::UnknownFunction { .. } => "unknown",
                ParseErrorKind::WrongArity { .. } => "arity",
                ParseErrorKind::UnexpectedChar { .. } => "char",
                ParseErrorKind::UnclosedParen => "unclosed",
                _ => "other",
            };
            (name, e.span)
        })
        .collect();
    assert_eq!(
        got,
        [
            ("unknown", Span::new(0, 4)),
            ("arity", Span::new(10, 18)),
            ("char", Span::new(21, 22)),
            ("unclosed", Span::new(25, 26)),
        ]
    );
    insta::assert_snapshot!("several_errors", ParseError::report_all(&errors, "model.toml", src));
    // but not without end
    let errors = parse(&"$".repeat(100_000)).unwrap_err();
    assert_eq!(errors.len(), 16);
}

// ----- size --------------------------------------------------------------------------------

#[test]
fn long_inputs_do_not_overflow_the_stack() {
    // A chain is as deep as it is long in the syntax tree; building, converting and dropping
    // it must not recurse along it.
    let n = 200_000;
    let sum = vec!["x"; n].join(" + ");
    let e = parse(&sum).unwrap();
    assert_eq!(e.args().len(), n);
    let ast = parse_ast(&vec!["x"; n].join(" - ")).unwrap();
    assert_eq!(ast.symbols_with_spans().len(), n);
    drop(ast);
    assert!(parse(&vec!["y"; n].join("/")).is_ok());
    assert!(parse(&vec!["(x*y)"; n].join(" - ")).is_ok());
}

#[test]
fn huge_constants_stay_symbolic() {
    // Folding `(2^4096)^4096` would make a 16-million-bit number, and one more `^4096` an
    // 8-gigabyte one: powers that large are kept as powers.
    let e = parse("((2^4096)^4096)^4096").unwrap();
    assert!(e.as_num().is_none());
    assert_eq!(parse(&e.to_string()), Ok(e));
    let e = parse("(1e10000)^100").unwrap();
    assert!(e.as_num().is_none());
    assert_eq!(
        parse("2^64"),
        Ok(Expr::num(BigRational::from_integer(motus_expr::BigInt::from(1u128 << 64))))
    );
}

/// `check_divisors`: the innermost divisor (or base of a negative power) that is identically
/// zero, with its span; divisors that vanish only somewhere pass.
#[test]
fn divisions_by_an_identically_zero_expression() {
    for (src, divisor, span) in [
        ("1/0", "0", (2, 3)),
        ("0/0", "0", (2, 3)),
        ("x/(y - y)", "y - y", (3, 8)),
        ("1/(sin(x)^2 + cos(x)^2 - 1)", "sin(x)^2 + cos(x)^2 - 1", (3, 26)),
        ("(x - x)^(-2) + 1", "x - x", (1, 6)),
        ("sin(1/(1/0))", "0", (9, 10)),
        ("2/(sqrt(x^2) - abs(x))", "sqrt(x^2) - abs(x)", (3, 21)),
    ] {
        let ast = parse_ast(src).unwrap();
        let e = check_divisors_real(&ast).expect_err(src);
        assert_eq!(e.kind, ParseErrorKind::DivisionByZero { divisor: divisor.to_owned() }, "{src}");
        assert_eq!((e.span.start, e.span.end), span, "{src}");
        assert!(e.report("f", src).contains("division by zero"), "{src}");
    }
    for src in ["1/x", "x^(-1)", "(x - 1)^(-1/2)", "(x - x)^2", "0^2", "1/(y - 1)", "1/sin(x)"] {
        assert_eq!(check_divisors_real(&parse_ast(src).unwrap()), Ok(()), "{src}");
    }
}
