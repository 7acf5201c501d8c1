//! A run on the mass-matrix form `M(q, t) q'' = f(q, q', t)` (motus-compile's
//! `MassMatrixSystem`: `q''` by LU at each evaluation), for the models whose explicit solution
//! is too long to derive or to evaluate (the n-link pendulum).

use super::stop::ConditionValues;
use anyhow::bail;
use motus_compile::{Inputs, MassMatrixSystem, Tape, TapeBuilder, solve_mass_matrix};
use motus_expr::Symbol;
use motus_mechanics::MassMatrixForm;
use motus_model::Model;
use std::sync::Arc;

/// The first switching function of `form` (in `M`, then `f`, then the reactions) that depends
/// on the time or the state (`step(p)` of a parameter `p` does not switch along a run): the
/// mass-matrix runs do not hold switches, so such a form is refused rather than solved
/// across its jumps (issue 15 item 4; `motus_compile::TapeBuilder::hold_switches` serves
/// the explicit system).
pub(crate) fn first_switch(
    form: &MassMatrixForm,
    parameters: &[motus_model::Parameter],
) -> Option<motus_expr::Expr> {
    let rows = form.mass_matrix.iter().flatten().chain(&form.forcing);
    let mut found = None;
    for e in rows.chain(form.reactions.iter().map(|r| &r.expr)) {
        e.visit(&mut |x| {
            if found.is_none()
                && let motus_expr::Kind::Call(f, _) = x.kind()
                && f.is_switching()
                && x.symbols().iter().any(|s| parameters.iter().all(|p| p.symbol != *s))
            {
                found = Some(x.clone());
            }
        });
        if found.is_some() {
            break;
        }
    }
    found
}

/// The compiled form and the stop conditions over `(t, [y, reactions], p)`.
pub(crate) struct MassMatrixRun {
    pub(crate) system: MassMatrixSystem,
    states: Vec<Symbol>,
    values: Vec<f64>,
    conditions: Arc<Tape>,
    /// Copies of the system's tapes for the stop conditions (made once, shared by the runs).
    tape: Arc<Tape>,
    reaction_tape: Arc<Tape>,
}

impl MassMatrixRun {
    /// `form` of `model` compiled, natively when `native` (and the build has the JIT).
    pub(crate) fn new(model: &Model, form: &MassMatrixForm, native: bool) -> anyhow::Result<MassMatrixRun> {
        let file = model.file.name();
        if !model.problem.constraints.is_empty() {
            // the projection onto [constraints] works on the explicit system's tapes
            bail!("{file}: the mass-matrix form is not simulated with [constraints]; use --form explicit");
        }
        if let Some(switch) = first_switch(form, &model.parameters) {
            bail!(
                "{file}: the switch `{switch}` is in the mass-matrix form, whose runs do not restart at \
                 switches (the steps would cross its jump with the error control alone); use --form \
                 explicit (Form::Explicit), which holds each switch and restarts the solve there"
            );
        }
        let time = model.problem.time;
        let system = MassMatrixSystem::from_form(form, time, &model.parameter_values())
            .map_err(|e| anyhow::anyhow!("{file}: cannot compile the equations: {e}"))?;
        #[cfg(feature = "jit")]
        let system = if native {
            system.into_native().map_err(|e| {
                anyhow::anyhow!("{file}: cannot compile to native code: {e} (--interpreter runs without it)")
            })?
        } else {
            system
        };
        #[cfg(not(feature = "jit"))]
        let _ = native;
        let states: Vec<Symbol> = form.free_coordinates.iter().flat_map(|q| [*q, q.derivative()]).collect();
        let inputs: Vec<Symbol> = states.iter().chain(system.reaction_symbols()).copied().collect();
        let parameters: Vec<Symbol> = model.parameters.iter().map(|p| p.symbol).collect();
        let compile = |e: motus_compile::CompileError| {
            anyhow::anyhow!("{file}: cannot compile the stop conditions: {e}")
        };
        let mut b = TapeBuilder::new(Inputs::new(time, inputs, parameters)).map_err(compile)?;
        let outputs = super::record::watched(model)
            .map(|c| b.expr(&c.value, &c.text))
            .collect::<Result<Vec<_>, _>>()
            .map_err(compile)?;
        let conditions = Arc::new(b.tape(&outputs).map_err(compile)?);
        let values = model.parameters.iter().map(|p| p.value).collect();
        let (tape, reaction_tape) =
            (Arc::new(system.tape().clone()), Arc::new(system.reaction_tape().clone()));
        Ok(MassMatrixRun { system, states, values, conditions, tape, reaction_tape })
    }

    /// The parameter values, in the order of the model's parameters.
    pub(crate) fn parameter_values(&self) -> &[f64] {
        &self.values
    }

    /// New parameter values for the next runs (the compiled tapes and native code kept).
    pub(crate) fn set_parameters(&mut self, values: &[f64]) -> Result<(), motus_compile::CompileError> {
        self.system.set_parameters(values)?;
        self.values.clear();
        self.values.extend_from_slice(values);
        Ok(())
    }

    /// The states `q1, q1', q2, q2', …`.
    pub(crate) fn states(&self) -> &[Symbol] {
        &self.states
    }

    /// The stop conditions' values at `(t, y)`: the reactions need `q''`, so `M q'' = f` is
    /// solved there too (on copies of the tapes, made once: events are evaluated apart from the solve);
    /// a singular `M` gives NaN (the condition counts as false, the solve reports it).
    pub(crate) fn condition_values(&self) -> ConditionValues {
        let (tape, reaction_tape) = (self.tape.clone(), self.reaction_tape.clone());
        let conditions = self.conditions.clone();
        let values = self.values.clone();
        let n = self.system.coordinates().len();
        let reactions = self.system.reaction_symbols().len();
        let symmetric = self.system.is_symmetric();
        Arc::new(move |t: f64, y: &[f64], out: &mut [f64]| {
            let mut mf = vec![0.0; n * n + n];
            tape.eval(t, y, &values, &mut mf);
            // the run's own solve, so that a condition sees the run's `q''` bits
            let mut perm = vec![0; n];
            if solve_mass_matrix(symmetric, n, &mut mf, &mut perm, t, |o| tape.eval(t, y, &values, o))
                .is_err()
            {
                out.fill(f64::NAN);
                return;
            }
            let f = &mf[n * n..];
            let mut extended: Vec<f64> = y.iter().chain(f.iter()).copied().collect();
            let mut r = vec![0.0; reactions];
            reaction_tape.eval(t, &extended, &values, &mut r);
            extended.truncate(y.len());
            extended.extend_from_slice(&r);
            conditions.eval(t, &extended, &values, out);
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The triple pendulum (its `M` symmetric: solved by LDLᵀ) watched by `T3 < 0` (a stop) and
    /// `T1 > 40` (recorded): the conditions' values at a state are the run's own reactions
    /// there, bit for bit (they solve `M q'' = f` as the run does, not by LU).
    #[test]
    fn conditions_see_the_runs_reactions_bits() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/triple-pendulum.toml");
        let source = std::fs::read_to_string(path).expect("the example");
        let source =
            source.replace("[simulate]\n", "[simulate]\nstop_when = \"T3 < 0\"\nrecord_when = \"T1 > 40\"\n");
        let model = motus_model::parse_model("triple.toml", &source).expect("reads");
        let form = motus_model::derive_model_mass_matrix(&model).expect("derives");
        let run = MassMatrixRun::new(&model, &form, false).expect("compiles");
        assert!(run.system.is_symmetric(), "the n-link's M is symmetric");
        let values = run.condition_values();
        let names: Vec<String> = run.system.reaction_symbols().iter().map(ToString::to_string).collect();
        let (t1, t3) =
            (names.iter().position(|n| n == "T1").unwrap(), names.iter().position(|n| n == "T3").unwrap());
        for k in 0..50 {
            // states spread by the golden ratio's fractional parts
            let y: Vec<f64> = (0..6)
                .map(|j| 4.0 * (((6 * k + j + 1) as f64) * 0.618_033_988_749_895).fract() - 2.0)
                .collect();
            let mut reactions = vec![0.0; names.len()];
            run.system.reactions(0.0, &y, &mut reactions).expect("regular");
            let mut out = vec![0.0; 2];
            values(0.0, &y, &mut out);
            // `T3 < 0` is watched as `T3 - 0` or its negation, `T1 > 40` as `T1 - 40` or its negation
            assert_eq!(out[0].abs().to_bits(), reactions[t3].abs().to_bits(), "T3 at {y:?}");
            let w = (reactions[t1] - 40.0).abs();
            assert_eq!(out[1].abs().to_bits(), w.to_bits(), "T1 at {y:?}");
        }
    }
}
