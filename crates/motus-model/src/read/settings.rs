//! `[simulate]` read into [`SimulateSettings`]: each key's value with its span in the file, so
//! that the simulator's checks (a tolerance out of range) can point at it. The stop conditions
//! are read by `simulate.rs` into [`StopCondition`](crate::StopCondition)s.

use motus_expr::{Expr, Func, Span};
use toml::de::{DeTable, DeValue};

use super::{Item, Reader, SIMULATE_KEYS, entries, span};
use crate::StopCondition;
use crate::error::ModelError;

/// A value of `[simulate]` and where it is written.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting<T> {
    pub value: T,
    /// The value's bytes in the model's file.
    pub span: Span,
}

/// `[simulate]` as written: every key is optional (the simulator has the defaults), types are
/// checked here, ranges by the simulator (which knows whether a flag overrides the value).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulateSettings {
    pub t0: Option<Setting<f64>>,
    pub t_end: Option<Setting<f64>>,
    /// The output interval; 0 for the solver's steps.
    pub dt: Option<Setting<f64>>,
    /// The method's name as written (`dop853`, `dopri5`, `radau5`, `bdf`).
    pub method: Option<Setting<String>>,
    pub rtol: Option<Setting<f64>>,
    pub atol: Option<Setting<f64>>,
    /// An integer, not yet checked to be positive.
    pub max_steps: Option<Setting<i64>>,
    pub max_step: Option<Setting<f64>>,
}

impl Reader<'_> {
    /// `[simulate]`: its settings, its stop conditions and its recorded conditions
    /// (`record_when`), each in order.
    pub(super) fn simulate_settings(
        &self,
        table: &DeTable<'_>,
    ) -> Result<(SimulateSettings, Vec<StopCondition>, Vec<StopCondition>), ModelError> {
        let mut settings = SimulateSettings::default();
        let (mut stop_when, mut record_when) = (Vec::new(), Vec::new());
        for (k, v) in entries(table) {
            let key = k.get_ref().as_ref();
            let number = || -> Result<Option<Setting<f64>>, ModelError> {
                Ok(Some(Setting { value: self.number(key, v)?, span: span(v) }))
            };
            match key {
                "t0" => settings.t0 = number()?,
                "t_end" => settings.t_end = number()?,
                "dt" => settings.dt = number()?,
                "rtol" => settings.rtol = number()?,
                "atol" => settings.atol = number()?,
                "max_step" => settings.max_step = number()?,
                "max_steps" => {
                    let value = match v.get_ref() {
                        DeValue::Integer(i) => {
                            i64::from_str_radix(&i.as_str().replace('_', ""), i.radix()).ok()
                        }
                        _ => None,
                    };
                    let value = value.ok_or_else(|| self.wrong_type(key, "an integer", v))?;
                    settings.max_steps = Some(Setting { value, span: span(v) });
                }
                "method" => {
                    settings.method = Some(Setting { value: self.string(key, v)?.to_owned(), span: span(v) })
                }
                "stop_when" | "record_when" => {
                    let items: Vec<&Item<'_>> = match v.get_ref() {
                        DeValue::String(_) => vec![v],
                        DeValue::Array(a) => a.iter().collect(),
                        _ => {
                            return Err(self.wrong_type(
                                key,
                                "a condition such as \"y < 0\", or an array of them",
                                v,
                            ));
                        }
                    };
                    let conditions = if key == "stop_when" { &mut stop_when } else { &mut record_when };
                    for c in items {
                        conditions.push(self.stop_condition(key, c)?);
                    }
                }
                _ => return Err(self.unknown_key("key", k, "in [simulate]", &SIMULATE_KEYS)),
            }
        }
        Ok((settings, stop_when, record_when))
    }
}

/// A stop condition's structure: comparisons (`<`, `<=`, `>`, `>=`) joined by `and` and `or`
/// (`and` binds tighter; parentheses group), as byte ranges of the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ConditionTree {
    /// `lhs op rhs`, each side's bytes in the text.
    Compare {
        lhs: std::ops::Range<usize>,
        op: &'static str,
        rhs: std::ops::Range<usize>,
    },
    And(Vec<ConditionTree>),
    Or(Vec<ConditionTree>),
}

/// Why a condition's text is not a condition, and the bytes it is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConditionError {
    pub message: String,
    pub at: std::ops::Range<usize>,
}

impl ConditionTree {
    /// Whether every comparison includes equality (`<=`, `>=`).
    pub fn inclusive(&self) -> bool {
        match self {
            ConditionTree::Compare { op, .. } => op.len() == 2,
            ConditionTree::And(parts) | ConditionTree::Or(parts) => {
                parts.iter().all(ConditionTree::inclusive)
            }
        }
    }

    /// The condition as one value `g` that is negative exactly where it holds, given each
    /// comparison's `lhs - rhs` by `difference`: `lhs < rhs` is `lhs - rhs`, `lhs > rhs` is
    /// `rhs - lhs`, `a and b` is `max(g_a, g_b)`, `a or b` is `min(g_a, g_b)` (written with
    /// `abs`: continuous, so that the solver locates the change of sign as an event).
    pub fn value<E>(
        &self,
        difference: &mut dyn FnMut(std::ops::Range<usize>, std::ops::Range<usize>) -> Result<Expr, E>,
    ) -> Result<Expr, E> {
        match self {
            ConditionTree::Compare { lhs, op, rhs } => {
                let d = difference(lhs.clone(), rhs.clone())?;
                Ok(if op.starts_with('<') { d } else { Expr::neg(d) })
            }
            ConditionTree::And(parts) | ConditionTree::Or(parts) => {
                let and = matches!(self, ConditionTree::And(_));
                let mut values = parts.iter().map(|p| p.value(difference));
                let mut acc = values.next().expect("two parts or more")?;
                for v in values {
                    let v = v?;
                    // max(a, b) = (a + b + |a - b|)/2, min(a, b) = (a + b - |a - b|)/2
                    let gap = Expr::call1(Func::Abs, acc.clone() - v.clone());
                    let gap = if and { gap } else { Expr::neg(gap) };
                    acc = Expr::mul(vec![Expr::rational(1, 2), Expr::add(vec![acc, v, gap])]);
                }
                Ok(acc)
            }
        }
    }
}

/// `text` read as a condition: `or` of `and` of comparisons or parenthesised conditions.
pub fn condition_tree(text: &str) -> Result<ConditionTree, ConditionError> {
    let mut open = Vec::new();
    for (i, c) in text.char_indices() {
        match c {
            '(' => open.push(i),
            ')' if open.pop().is_none() => {
                return Err(ConditionError { message: "a `)` without its `(`".into(), at: i..i + 1 });
            }
            _ => {}
        }
    }
    if let Some(i) = open.pop() {
        return Err(ConditionError { message: "a `(` without its `)`".into(), at: i..i + 1 });
    }
    parse_or(text, 0..text.len())
}

/// The byte ranges between the top-level (outside parentheses) occurrences of the word `word`
/// in `text[range]`.
fn split_word(text: &str, range: std::ops::Range<usize>, word: &str) -> Vec<std::ops::Range<usize>> {
    let bytes = text.as_bytes();
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_' || b == b'\'';
    let (mut depth, mut start, mut out) = (0i32, range.start, Vec::new());
    let mut i = range.start;
    while i < range.end {
        match bytes[i] {
            b'(' => depth += 1,
            b')' => depth -= 1,
            _ if depth == 0
                && text[i..range.end].starts_with(word)
                && (i == range.start || !ident(bytes[i - 1]))
                && (i + word.len() == range.end || !ident(bytes[i + word.len()])) =>
            {
                out.push(start..i);
                i += word.len();
                start = i;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out.push(start..range.end);
    out
}

fn trimmed(text: &str, r: std::ops::Range<usize>) -> std::ops::Range<usize> {
    let piece = &text[r.clone()];
    let start = r.start + (piece.len() - piece.trim_start().len());
    let end = r.end - (piece.len() - piece.trim_end().len());
    start..end.max(start)
}

/// An empty part of `parts` (split at `word`): the error at the word next to it.
fn check_parts(text: &str, parts: &[std::ops::Range<usize>], word: &str) -> Result<(), ConditionError> {
    for (i, p) in parts.iter().enumerate() {
        if parts.len() > 1 && text[p.clone()].trim().is_empty() {
            let at =
                if i + 1 < parts.len() { p.end..p.end + word.len() } else { p.start - word.len()..p.start };
            return Err(ConditionError { message: format!("`{word}` needs a comparison on each side"), at });
        }
    }
    Ok(())
}

fn parse_or(text: &str, range: std::ops::Range<usize>) -> Result<ConditionTree, ConditionError> {
    let parts = split_word(text, range, "or");
    check_parts(text, &parts, "or")?;
    if parts.len() == 1 {
        return parse_and(text, parts[0].clone());
    }
    Ok(ConditionTree::Or(parts.into_iter().map(|p| parse_and(text, p)).collect::<Result<_, _>>()?))
}

fn parse_and(text: &str, range: std::ops::Range<usize>) -> Result<ConditionTree, ConditionError> {
    let parts = split_word(text, range, "and");
    check_parts(text, &parts, "and")?;
    if parts.len() == 1 {
        return parse_comparison(text, parts[0].clone());
    }
    Ok(ConditionTree::And(parts.into_iter().map(|p| parse_comparison(text, p)).collect::<Result<_, _>>()?))
}

/// A comparison, or a condition in parentheses.
fn parse_comparison(text: &str, range: std::ops::Range<usize>) -> Result<ConditionTree, ConditionError> {
    let r = trimmed(text, range.clone());
    let piece = &text[r.clone()];
    if piece.is_empty() {
        return Err(ConditionError { message: "an empty condition".into(), at: range });
    }
    // `( … )` around the whole piece: a grouped condition
    if piece.starts_with('(') {
        let mut depth = 0;
        let close = piece.char_indices().find_map(|(i, c)| {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                _ => {}
            }
            (depth == 0).then_some(i)
        });
        if close == Some(piece.len() - 1) {
            if piece[1..piece.len() - 1].trim().is_empty() {
                return Err(ConditionError { message: "an empty condition".into(), at: r });
            }
            return parse_or(text, r.start + 1..r.end - 1);
        }
    }
    let mut depth = 0i32;
    let mut found = Vec::new();
    let bytes = piece.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'(' => depth += 1,
            b')' => depth -= 1,
            b'<' | b'>' => {
                let op: &'static str = match (bytes[i], bytes.get(i + 1)) {
                    (b'<', Some(b'=')) => "<=",
                    (b'>', Some(b'=')) => ">=",
                    (b'<', _) => "<",
                    _ => ">",
                };
                found.push((i, op, depth));
                i += op.len();
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    match found.as_slice() {
        [] => Err(ConditionError {
            message: "no comparison: write it as `lhs < rhs` or `lhs > rhs`".into(),
            at: r,
        }),
        [(i, op, 0)] => Ok(ConditionTree::Compare {
            lhs: r.start..r.start + i,
            op,
            rhs: r.start + i + op.len()..r.end,
        }),
        [(i, op, _)] => Err(ConditionError {
            message: "a comparison inside parentheses of an expression: put the parentheses around the whole comparison".into(),
            at: r.start + i..r.start + i + op.len(),
        }),
        [_, (i, op, _), ..] => Err(ConditionError {
            message: "more than one comparison".into(),
            at: r.start + i..r.start + i + op.len(),
        }),
    }
}
