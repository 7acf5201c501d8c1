//! `[simulate]` read into [`SimulateSettings`]: each key's value with its span in the file, so
//! that the simulator's checks (a tolerance out of range) can point at it. The stop conditions
//! are read by `simulate.rs` into [`StopCondition`](crate::StopCondition)s.

use motus_expr::Span;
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
