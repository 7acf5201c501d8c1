//! The analysis of a model: motus-analysis's [`System`] built from a model file's data, and
//! the form of the equations an analysis works on.
//!
//! motus-analysis works on equations and their context (time, parameter values, assumptions,
//! initial values) and knows nothing of model files; this module, in the facade that knows
//! both, reads that context off a [`motus_model::Model`]. Everything motus-analysis exports
//! is re-exported here, so `motus::analysis::X` names the crate's items too.

pub use motus_analysis::*;

pub use crate::derivation::mass_matrix_may_couple;
use crate::derivation::{Forms, largest_coupled_block};
use motus_expr::{Assumptions, Expr, Symbol};
use motus_mechanics::{EquationsOfMotion, MassMatrixForm};
use motus_model::{Model, ModelError};

/// The largest mass-matrix form (operations of `M` and `f`, without the reactions) that is
/// analysed: above it the report says so instead of working for minutes.
pub const MAX_ANALYSED_OPERATIONS: usize = 2000;

/// The `[initial]` values of a model: an expression where the file writes one (symbolic), an
/// exact number otherwise.
fn initial_values(model: &Model) -> Vec<(Symbol, Expr)> {
    model
        .initial
        .iter()
        .map(|i| match &i.expression {
            Some(e) => (i.coordinate, e.clone()),
            None => (i.coordinate, number(i.value)),
        })
        .collect()
}

/// The system of a model and its explicit equations: the model's time, parameter values,
/// assumptions and `[initial]` values.
pub fn system(model: &Model, eom: &EquationsOfMotion) -> Result<System, AnalysisError> {
    with_context(model, System::from_equations, eom)
}

/// The system of a model in the mass-matrix form `M(q, t) q'' = f(q, q', t)`.
pub fn system_mass_matrix(model: &Model, form: &MassMatrixForm) -> Result<System, AnalysisError> {
    with_context(model, System::from_mass_matrix, form)
}

/// A [`System`] constructor given the model's context (time, parameter values, assumptions,
/// initial values), read here once for both forms.
type FromForm<F> =
    fn(&F, Symbol, Vec<(Symbol, f64)>, Assumptions, Vec<(Symbol, Expr)>) -> Result<System, AnalysisError>;

fn with_context<F>(model: &Model, build: FromForm<F>, form: &F) -> Result<System, AnalysisError> {
    build(
        form,
        model.problem.time,
        model.parameter_values(),
        model.problem.assumptions.clone(),
        initial_values(model),
    )
}

/// Analyse the explicit equations `eom` derived from `model` (see motus-analysis).
pub fn analyze(model: &Model, eom: &EquationsOfMotion, options: &Options) -> Result<Analysis, AnalysisError> {
    analyze_system(&system(model, eom)?, options)
}

/// Analyse the mass-matrix form `M q'' = f` of `model` (a coupled chain, whose explicit solve
/// is long): equilibria from `f(q, 0) = 0`, the linearisation `M(q_E)^-1` times `f`'s.
pub fn analyze_mass_matrix(
    model: &Model,
    form: &MassMatrixForm,
    options: &Options,
) -> Result<Analysis, AnalysisError> {
    analyze_system(&system_mass_matrix(model, form)?, options)
}

/// The equations an analysis works on, or why there is none.
pub enum AnalysedForm {
    /// `q'' = f(q, q', t)`, one row per coordinate.
    Explicit(EquationsOfMotion),
    /// `M q'' = f` when the mass matrix couples two or more accelerations: the explicit solve
    /// of a chain grows steeply, and its linearisation is `M(q_E)^-1` times `f`'s.
    MassMatrix(MassMatrixForm),
    /// Not analysed, and why (the text after "not analysed: ").
    Refused(String),
}

/// The form analysed (`motus analyze`, `linearize`, `report`, [`crate::Model::analyze`]):
/// refused with implicit constraints (equilibria and stability must be taken on the
/// constraint, which the analysis does not yet do) and above [`MAX_ANALYSED_OPERATIONS`]; the
/// mass-matrix form where `M` couples accelerations; else the explicit solve. The mass-matrix
/// form is derived only where `M` may couple ([`mass_matrix_may_couple`]). (A search that
/// finds more than [`MAX_EQUILIBRIUM_CANDIDATES`] equilibria is refused by the analysis
/// itself: [`analyze_chosen`].)
pub fn choose_form(model: &Model) -> Result<AnalysedForm, ModelError> {
    choose_form_in(&mut Forms::new(model))
}

/// [`choose_form`] with the forms already derived for other parts (`motus report`).
pub(crate) fn choose_form_in(forms: &mut Forms<'_>) -> Result<AnalysedForm, ModelError> {
    let model = forms.model();
    if !model.problem.constraints.is_empty() {
        return Ok(AnalysedForm::Refused(
            "the model has implicit constraints ([constraints]); equilibria and stability must be taken on the constraint, and the analysis does not yet restrict itself to it (write the coordinates the constraint leaves free instead)"
                .to_owned(),
        ));
    }
    // (a form that fails falls back to the explicit solve, whose error is the one reported)
    if mass_matrix_may_couple(model)
        && let Ok(form) = forms.mass_matrix()
        && let coupled = largest_coupled_block(form)
        && coupled >= 2
    {
        let size: usize =
            form.mass_matrix.iter().flatten().chain(&form.forcing).map(Expr::operation_count).sum();
        if size > MAX_ANALYSED_OPERATIONS {
            return Ok(AnalysedForm::Refused(format!(
                "the equations are too large to analyse ({size} operations in M and f, more than {MAX_ANALYSED_OPERATIONS})"
            )));
        }
        return Ok(AnalysedForm::MassMatrix(form.clone()));
    }
    forms.explicit().cloned().map(AnalysedForm::Explicit)
}

/// The analysis of the form [`choose_form`] chose, or why there is none: the form's refusal,
/// or the analysis's own when its search finds more than [`MAX_EQUILIBRIUM_CANDIDATES`]
/// equilibria ([`AnalysisError::TooManyEquilibria`], found by the one search the analysis
/// makes, before any linearisation). Every other analysis error is an error.
pub fn analyze_chosen(
    model: &Model,
    form: &AnalysedForm,
    options: &Options,
) -> Result<crate::Analyzed, AnalysisError> {
    let analysis = match form {
        AnalysedForm::Refused(why) => return Ok(crate::Analyzed::Refused(why.clone())),
        AnalysedForm::Explicit(eom) => analyze(model, eom, options),
        AnalysedForm::MassMatrix(form) => analyze_mass_matrix(model, form, options),
    };
    match analysis {
        Ok(a) => Ok(crate::Analyzed::Done(Box::new(a))),
        Err(e @ AnalysisError::TooManyEquilibria { .. }) => Ok(crate::Analyzed::Refused(e.to_string())),
        Err(e) => Err(e),
    }
}

/// `motus analyze --format json`'s document for a model not analysed: no equilibria, no closed
/// form, and the reason as the one note (the keys in the order they have always been written).
#[derive(serde::Serialize)]
pub struct AnalysisRefused {
    closed_form: Option<String>,
    equilibria: Vec<String>,
    notes: Vec<String>,
}

impl AnalysisRefused {
    /// `why`: the text after "not analysed: ".
    pub fn new(why: &str) -> AnalysisRefused {
        AnalysisRefused {
            closed_form: None,
            equilibria: Vec::new(),
            notes: vec![format!("not analysed: {why}")],
        }
    }
}
