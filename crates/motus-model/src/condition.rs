//! A condition of a run (`[simulate] stop_when`/`record_when` in a file, `--stop-when`,
//! `--record-when`) read one way wherever it is written: parsed by motus-expr's
//! [`parse_condition`] (the language of `if`'s first argument), its divisors checked, its
//! names the model's, and made one value whose sign says whether it holds
//! ([`condition_value`]). The file's reader moves the spans into the file; a flag's reader
//! (the `motus` binary) names the flag.

use motus_expr::parse::{ParseError, condition_value, parse_condition};
use motus_expr::{Assumptions, Span, Symbol, check_divisors};

use crate::{Model, StopCondition};

/// Why a text is not a condition of the model; the spans are in the text.
#[derive(Clone, Debug, PartialEq)]
pub enum ConditionError {
    /// Not a condition, or a part undefined (a divisor that is identically 0).
    Parse(Vec<ParseError>),
    /// A name that is not `t`, a parameter, a free coordinate or its rate, or a reaction.
    UnknownName { name: String, span: Span, hint: String },
}

impl ConditionError {
    /// What is wrong (the first mistake), in one line.
    pub fn message(&self) -> String {
        match self {
            ConditionError::Parse(errors) => errors.first().map(ParseError::message).unwrap_or_default(),
            ConditionError::UnknownName { name, .. } => format!("`{name}` is not a name of this model"),
        }
    }

    /// The bytes of the text the mistake is at.
    pub fn span(&self) -> Span {
        match self {
            ConditionError::Parse(errors) => errors.first().map(|e| e.span).unwrap_or_default(),
            ConditionError::UnknownName { span, .. } => *span,
        }
    }

    /// What to write instead, where there is a suggestion.
    pub fn hint(&self) -> Option<String> {
        match self {
            ConditionError::Parse(errors) => errors.first().and_then(ParseError::hint),
            ConditionError::UnknownName { hint, .. } => Some(hint.clone()),
        }
    }
}

/// `text` read as a condition over `names` (the model's `t`, parameters, free coordinates and
/// their rates, reactions), divisors checked under `assumptions`: the condition's value and
/// side as [`condition_value`] gives them.
pub(crate) fn read_condition(
    text: &str,
    names: &[Symbol],
    assumptions: &Assumptions,
) -> Result<(motus_expr::Expr, bool), ConditionError> {
    let ast = parse_condition(text).map_err(ConditionError::Parse)?;
    check_divisors(&ast, assumptions).map_err(|e| ConditionError::Parse(vec![e]))?;
    for (s, span) in ast.symbols_with_spans() {
        if !names.contains(&s) {
            let written: Vec<String> = names.iter().map(Symbol::to_string).collect();
            let hint = match motus_expr::suggest::nearest(&s.to_string(), written) {
                Some(near) => format!("did you mean `{near}`?"),
                None => "a condition may use `t`, the parameters, the free coordinates and their rates (`y'`), and the reactions".into(),
            };
            return Err(ConditionError::UnknownName { name: s.to_string(), span, hint });
        }
    }
    Ok(condition_value(&ast))
}

impl Model {
    /// `text` read as a condition of this model exactly as `[simulate] stop_when` reads one
    /// (for `--stop-when`, `--record-when`): the errors' spans are in `text`, and the
    /// condition's span is empty (it is not in the file).
    pub fn condition(&self, text: &str) -> Result<StopCondition, ConditionError> {
        let text = text.trim();
        let (value, below) = read_condition(text, &self.condition_names(), &self.problem.assumptions)?;
        Ok(StopCondition { text: text.to_owned(), value, below, span: Span::new(0, 0) })
    }

    /// The names a condition may use: the parameters, the reactions, the free coordinates
    /// and their rates, and the time.
    fn condition_names(&self) -> Vec<Symbol> {
        let mut names: Vec<Symbol> = self.parameters.iter().map(|p| p.symbol).collect();
        names.extend(self.unknowns.iter().map(|(u, _)| *u));
        for p in &self.problem.particles {
            for q in p.placement.free_coordinates() {
                names.push(q);
                names.push(q.derivative());
            }
        }
        names.push(self.problem.time);
        names
    }
}
