//! Issue 11: large inputs do not overflow the stack (every walk of a parsed tree is bounded
//! by the nesting the parser allows, not by the input's length), and `check_divisors` tests
//! divisors under the assumptions and refuses `log` of zero.

use motus_expr::{
    Assumptions, AstKind, ParseErrorKind, Span, Symbol, UndefinedPart, check_divisors, check_divisors_real,
    parse_ast,
};

/// Run `f` in a thread with a 256 KiB stack: any recursion along a 10^6-long chain fails
/// deterministically there.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(256 * 1024).spawn(f).unwrap().join().expect("no stack overflow")
}

#[test]
fn a_million_term_sum_on_a_small_stack() {
    let n = 1_000_000;
    let (terms, printed_len, sum_len) = on_small_stack(move || {
        let src = vec!["x*y/(x + 1)"; n].join(" + ");
        let ast = parse_ast(&src).unwrap();
        let AstKind::Sum(terms) = &ast.kind else { panic!("a sum") };
        let count = terms.len();
        check_divisors_real(&ast).unwrap();
        let e = ast.to_expr();
        let printed = e.to_string();
        let sum_len = e.args().len();
        drop(ast);
        (count, printed.len(), sum_len)
    });
    assert_eq!((terms, sum_len), (n, n));
    assert_eq!(printed_len, n * "x*y/(x + 1)".len() + (n - 1) * 3);
}

#[test]
fn a_long_product_and_difference_on_a_small_stack() {
    on_small_stack(|| {
        let n = 200_000;
        let quotient = parse_ast(&vec!["y"; n].join("/")).unwrap();
        check_divisors_real(&quotient).unwrap();
        let AstKind::Product(factors) = &quotient.kind else { panic!("a product") };
        assert_eq!(factors.len(), n);
        // the chain so far, for messages about it: `y/y/y` up to the third operand
        assert_eq!(factors[2].upto, Span::new(0, 5));
        let difference = parse_ast(&vec!["(x*y)"; n].join(" - ")).unwrap();
        assert_eq!(difference.symbols_with_spans().len(), 2 * n);
        // the last divisor is found in a long chain
        let src = format!("{} + 1/(x - x)", vec!["x"; n].join(" + "));
        let e = check_divisors_real(&parse_ast(&src).unwrap()).unwrap_err();
        assert_eq!(e.span.text(&src), "x - x");
    });
}

#[test]
fn divisors_under_assumptions() {
    let x = Symbol::new("x");
    let positive = Assumptions::positive([x]);
    for src in ["1/(sqrt(x^2) - x)", "(sqrt(x^2) - x)/(sqrt(x^2) - x)", "(abs(x) - x)^(-1)"] {
        let ast = parse_ast(src).unwrap();
        assert_eq!(check_divisors_real(&ast), Ok(()), "{src}: not zero where x < 0");
        let e = check_divisors(&ast, &positive).unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::DivisionByZero { .. }), "{src}: {e:?}");
    }
    assert_eq!(check_divisors(&parse_ast("1/(sqrt(x^2) + x)").unwrap(), &positive), Ok(()));
}

#[test]
fn log_and_unit_of_zero() {
    for (src, what, part) in [
        ("log(0)", UndefinedPart::LogArgument, "0"),
        ("log(x - x) - log(x - x)", UndefinedPart::LogArgument, "x - x"),
        ("1 + log(sin(x)^2 + cos(x)^2 - 1)", UndefinedPart::LogArgument, "sin(x)^2 + cos(x)^2 - 1"),
        ("unit(y - y)", UndefinedPart::UnitArgument, "y - y"),
    ] {
        let e = check_divisors_real(&parse_ast(src).unwrap()).unwrap_err();
        assert!(
            matches!(&e.kind, ParseErrorKind::Undefined { what: w, at, .. } if *w == what && at.is_empty()),
            "{src}: {e:?}"
        );
        assert_eq!(e.span.text(src), part, "{src}");
        assert!(e.message().starts_with("undefined: "), "{}", e.message());
        assert!(e.hint().is_some());
        assert!(e.report("f", src).contains("f:1:"), "{src}");
    }
    for src in ["log(x)", "log(x - 1)", "log(1)", "unit(x)"] {
        assert_eq!(check_divisors_real(&parse_ast(src).unwrap()), Ok(()), "{src}");
    }
}
