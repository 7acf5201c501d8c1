//! Property tests of the parser: print/parse round trip, and robustness on any input.

use proptest::prelude::*;

use super::*;
use crate::strategy::{arb_expr, arb_expr_with};
use crate::{Expr, Kind};

/// The structure of an expression, unambiguous where the printed form may not be.
fn tree(e: &Expr) -> String {
    match e.kind() {
        Kind::Num(n) => format!("{n}"),
        Kind::Pi => "pi".to_owned(),
        Kind::Undefined => "undefined".to_owned(),
        Kind::Sym(s) => s.to_string(),
        Kind::Add(a) => format!("Add[{}]", a.iter().map(tree).collect::<Vec<_>>().join(", ")),
        Kind::Mul(a) => format!("Mul[{}]", a.iter().map(tree).collect::<Vec<_>>().join(", ")),
        Kind::Pow(b, x) => format!("Pow[{}, {}]", tree(b), tree(x)),
        Kind::Call(f, a) => format!("{f}[{}]", a.iter().map(tree).collect::<Vec<_>>().join(", ")),
    }
}

/// Parsing never panics; errors have spans inside the input on character boundaries and
/// render; a successful parse prints to text that parses back to the same expression.
fn check_any(src: &str) -> Result<(), TestCaseError> {
    match parse(src) {
        Ok(e) => {
            let printed = e.to_string();
            let again = parse(&printed);
            prop_assert_eq!(
                again.as_ref().ok(),
                Some(&e),
                "{:?} printed as {:?}: {}",
                src,
                printed,
                tree(&e)
            );
        }
        Err(errors) => {
            prop_assert!(!errors.is_empty());
            prop_assert!(errors.len() <= parser::MAX_ERRORS);
            for err in &errors {
                prop_assert!(err.span.start <= err.span.end && err.span.end <= src.len());
                prop_assert!(src.is_char_boundary(err.span.start));
                prop_assert!(src.is_char_boundary(err.span.end));
                prop_assert!(!err.message().ends_with('.'));
                let _ = err.hint();
                let report = err.report("input", src);
                prop_assert!(report.contains(&err.message()));
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn print_then_parse_is_identity(e in arb_expr()) {
        let printed = e.to_string();
        let parsed = parse(&printed);
        prop_assert_eq!(parsed.as_ref().ok(), Some(&e), "printed {:?}: {}", printed, tree(&e));
    }
}

proptest! {
    // A longer, deeper search for printer/parser disagreements:
    // `cargo test -p motus-expr --release --lib -- --ignored deep_round_trip`.
    #![proptest_config(ProptestConfig::with_cases(300_000))]

    #[test]
    #[ignore = "long: run by hand after changing the printer or the constructors"]
    fn deep_round_trip(e in arb_expr_with(7, 120)) {
        let printed = e.to_string();
        let parsed = parse(&printed);
        prop_assert_eq!(parsed.as_ref().ok(), Some(&e), "printed {:?}: {}", printed, tree(&e));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5_000))]

    #[test]
    fn any_string_is_handled(src in "\\PC{0,40}") {
        check_any(&src)?;
    }

    #[test]
    fn any_token_soup_is_handled(src in "[-+*/^()', a-z0-9.]{0,40}") {
        check_any(&src)?;
    }

    #[test]
    fn grammar_like_soup_is_handled(
        parts in prop::collection::vec(
            prop::sample::select(vec![
                "x", "y'", "pi", "2", "0.5", "1e-3", "+", "-", "*", "/", "^", "(", ")", ",",
                "sin(", "atan2(", "sqrt(", "sinn(", " ", "$", "3..4", "φ",
            ]),
            0..30,
        )
    ) {
        check_any(&parts.concat())?;
    }

    #[test]
    fn any_bytes_are_handled(bytes in prop::collection::vec(any::<u8>(), 0..60)) {
        check_any(&String::from_utf8_lossy(&bytes))?;
    }
}
