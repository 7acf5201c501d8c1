//! `[simulate]` stop conditions: `lhs < rhs`, or comparisons joined by `and`/`or`, over the time, parameters, free coordinates and
//! their rates, and the reactions.

use motus_expr::{Ast, Span, check_divisors, parse_ast};

use super::settings::ConditionTree;
use super::{Item, Reader, span, text_offset};
use crate::StopCondition;
use crate::error::ModelError;

impl Reader<'_> {
    /// A stop condition `lhs < rhs` (or `<=`, `>`, `>=`) in a string of [simulate] `stop_when`,
    /// over `t`, the parameters, the free coordinates and their rates, and the reactions.
    /// `key`: `stop_when`, or `record_when` (the same conditions, recorded without stopping).
    pub(super) fn stop_condition(&self, key: &str, item: &Item<'_>) -> Result<StopCondition, ModelError> {
        let text = self.string(key, item)?;
        let at = span(item);
        let offset = text_offset(at.text(self.src), text).ok_or_else(|| ModelError::Escape {
            file: self.file.clone(),
            key: key.into(),
            span: at,
        })?;
        let start = at.start + offset;
        let whole = Span::new(start, start + text.len());
        let bad = |message: &str, at: std::ops::Range<usize>| ModelError::BadCondition {
            file: self.file.clone(),
            text: text.to_owned(),
            message: message.to_owned(),
            span: Span::new(start + at.start, start + at.end),
        };
        // comparisons joined by `and`/`or` (read/settings.rs)
        let tree = super::settings::condition_tree(text).map_err(|e| bad(&e.message, e.at))?;
        let part = |from: usize, to: usize| -> Result<Ast, ModelError> {
            let piece = &text[from..to];
            let mut ast = parse_ast(piece)
                .and_then(|ast| check_divisors(&ast, &self.assumptions).map(|()| ast).map_err(|e| vec![e]))
                .map_err(|errors| ModelError::Parse {
                    file: self.file.clone(),
                    key: key.into(),
                    errors: errors.into_iter().map(|e| e.shifted(start + from)).collect(),
                })?;
            ast.for_each_node_mut(&mut |n| n.span = n.span.shifted(start + from));
            for (s, span) in ast.symbols_with_spans() {
                let plain = s.order() == 0;
                let ok = (plain
                    && (self.parameter_set.contains(&s) || self.unknowns.contains(&s) || s.name() == "t"))
                    || (s.order() <= 1 && self.all_free().contains(&s.base()));
                if !ok {
                    let mut names: Vec<String> =
                        self.parameters.iter().chain(&self.unknowns).map(|s| s.to_string()).collect();
                    for q in self.all_free() {
                        names.push(q.to_string());
                        names.push(q.derivative().to_string());
                    }
                    names.push("t".into());
                    let hint = match motus_expr::suggest::nearest(&s.to_string(), names) {
                        Some(near) => format!("did you mean `{near}`?"),
                        None => "a stop condition may use `t`, the parameters, the free coordinates and their rates (`y'`), and the unknown reactions".into(),
                    };
                    return Err(ModelError::UnknownSymbol {
                        file: self.file.clone(),
                        name: s.to_string(),
                        place: if key == "record_when" {
                            "the recorded condition"
                        } else {
                            "the stop condition"
                        }
                        .into(),
                        span,
                        hint,
                    });
                }
            }
            Ok(ast)
        };
        let (value, below) = match &tree {
            ConditionTree::Compare { lhs, op, rhs } => (
                part(lhs.start, lhs.end)?.to_expr() - part(rhs.start, rhs.end)?.to_expr(),
                op.starts_with('<'),
            ),
            _ => (
                tree.value(&mut |lhs, rhs| {
                    Ok::<_, ModelError>(
                        part(lhs.start, lhs.end)?.to_expr() - part(rhs.start, rhs.end)?.to_expr(),
                    )
                })?,
                true,
            ),
        };
        Ok(StopCondition { text: text.to_owned(), value, below, span: whole })
    }
}
