//! `[simulate]` stop and recorded conditions: read by [`read_condition`] (the one reader of
//! conditions, also `--stop-when`'s), the spans of its errors moved into the file.

use motus_expr::{Span, Symbol};

use super::{Item, Reader, span, text_offset};
use crate::StopCondition;
use crate::condition::{ConditionError, read_condition};
use crate::error::ModelError;

impl Reader<'_> {
    /// A condition in a string of [simulate] `stop_when` (`key`), or of `record_when` (the
    /// same conditions, recorded without stopping), over `t`, the parameters, the free
    /// coordinates and their rates, and the reactions.
    pub(super) fn stop_condition(&self, key: &str, item: &Item<'_>) -> Result<StopCondition, ModelError> {
        let text = self.string(key, item)?;
        let at = span(item);
        let offset = text_offset(at.text(self.src), text).ok_or_else(|| ModelError::Escape {
            file: self.file.clone(),
            key: key.into(),
            span: at,
        })?;
        let start = at.start + offset;
        let mut names: Vec<Symbol> = self.parameters.iter().chain(&self.unknowns).copied().collect();
        for q in self.all_free() {
            names.push(q);
            names.push(q.derivative());
        }
        names.push(Symbol::new("t"));
        let (value, below) = read_condition(text, &names, &self.assumptions).map_err(|e| match e {
            ConditionError::Parse(errors) => ModelError::Parse {
                file: self.file.clone(),
                key: key.into(),
                errors: errors.into_iter().map(|e| e.shifted(start)).collect(),
            },
            ConditionError::UnknownName { name, span, hint } => ModelError::UnknownSymbol {
                file: self.file.clone(),
                name,
                place: if key == "record_when" { "the recorded condition" } else { "the stop condition" }
                    .into(),
                span: span.shifted(start),
                hint,
            },
        })?;
        Ok(StopCondition { text: text.to_owned(), value, below, span: Span::new(start, start + text.len()) })
    }
}
