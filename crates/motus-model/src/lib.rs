//! motus-model: model files (TOML) read into a [`motus_mechanics::Problem`], with
//! diagnostics that name the file, line and column and underline the offending part.
//!
//! The format is documented key by key in `docs/model-format.md`. In short:
//!
//! ```toml
//! name = "simple pendulum"
//! source = "(6.67b)"
//! [parameters]
//! m = 1.0
//! g = 9.81
//! l = 2.0
//! [coordinates]
//! system = "cylindrical"
//! fixed = { r = "l", z = "0" }
//! [unknowns]
//! T = "rod tension"
//! [forces]
//! weight = "m*g*i"
//! tension = "-T*e_r"
//! ```
//!
//! - [`parse_model`] reads a model from text, [`load`] from a file (the only IO here).
//! - [`derive_model`] derives its equations of motion, with the derivation's failures
//!   (inconsistent, underdetermined, not linear, a basis vector the system lacks) located in
//!   the file.
//! - Every failure is a [`ModelError`]; [`ModelError::report`] renders it.
//!
//! Expressions in the file keep their place: the spans of every [`motus_expr::Ast`] of the
//! model (in [`Force::expr`](motus_mechanics::Force)) are byte offsets into the model file.

mod condition;
mod error;
mod read;
pub mod units;

pub use condition::ConditionError;
pub use error::{ModelError, SourceFile};
pub use motus_mechanics;
pub use read::{Setting, SimulateSettings};

use motus_expr::{Expr, Span, Symbol};
use motus_mechanics::{
    DeriveError, EquationsOfMotion, MechanicsError, Problem, ScalarRow, SystemKind, derive,
};

/// A parameter of `[parameters]`: its value (which `--set` and sweeps change) and what the
/// file declares of it besides (unit, description, sign), in one record.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub symbol: Symbol,
    pub value: f64,
    /// The unit, as written.
    pub unit: Option<String>,
    /// The unit's dimension: expressions are checked against it.
    pub dimension: Option<units::Dim>,
    pub about: Option<String>,
    /// Declared positive in the problem's assumptions (the default; `positive = false` for a
    /// parameter that may be negative or zero, such as a force component or a latitude).
    pub positive: bool,
    /// The parameter's key in the file.
    pub span: Span,
}

/// An initial value of `[initial]`: of a free coordinate (`phi`) or its rate (`phi'`).
#[derive(Clone, Debug, PartialEq)]
pub struct Initial {
    pub coordinate: Symbol,
    /// The value; one written as an expression is here at the parameter values.
    pub value: f64,
    /// The value written as an expression of the parameters (`x = "a"`), for the analysis
    /// (which keeps it symbolic) and to re-evaluate `value` when parameters change
    /// ([`Model::evaluate_initial`]); `None` for a number (or a value set for a run).
    pub expression: Option<Expr>,
    /// The key in the file; `None` for a value set from outside it (`--set`).
    pub span: Option<Span>,
}

/// The value of parameter `s` among `parameters`, if it is one.
pub fn parameter_value(parameters: &[Parameter], s: Symbol) -> Option<f64> {
    parameters.iter().find(|p| p.symbol == s).map(|p| p.value)
}

/// The initial value of `s` (a coordinate or a rate) among `initial`, if it has one.
pub fn initial_value(initial: &[Initial], s: Symbol) -> Option<f64> {
    initial.iter().find(|i| i.coordinate == s).map(|i| i.value)
}

/// Where the parts of a model are in its file, to locate the derivation's failures.
#[derive(Clone, Debug, Default)]
struct ModelSpans {
    parameters: Option<Span>,
    /// Each unknown's key.
    unknown_entries: Vec<(Symbol, Span)>,
    frame: Option<Span>,
    /// Each particle's parts, in the order of the particles.
    particles: Vec<ParticleSpans>,
    /// Each implicit constraint's name and expression.
    constraints: Vec<(String, Span)>,
}

/// Where the parts of one particle are.
#[derive(Clone, Debug, Default)]
struct ParticleSpans {
    coordinates: Span,
    /// Each fixed coordinate's key.
    fixed: Vec<(Symbol, Span)>,
    /// The `[forces]` table (its header), or the particle's declaration (the file's start for
    /// a one-particle model) when there is none.
    forces: Span,
    /// Each force's symbols as written, in the order of the forces.
    force_symbols: Vec<Vec<(Symbol, Span)>>,
    /// The symbols of `mass` as written, when it is given.
    mass_symbols: Vec<(Symbol, Span)>,
}

/// A stop condition of `[simulate] stop_when`, such as `y < 0` or `N < 0`: the simulation
/// stops when it becomes true (a transition from false), located exactly.
#[derive(Clone, Debug)]
pub struct StopCondition {
    /// As written.
    pub text: String,
    /// `lhs - rhs`: the condition is `value < 0` (`below`) or `value > 0`.
    pub value: motus_expr::Expr,
    pub below: bool,
    /// Where the condition is in the file.
    pub span: Span,
}

/// A quantity of `[outputs]`: a function of the state and `t` the user names
/// (`height = "l*(1 - cos(phi))"`), printed by `derive` and a column of `simulate`.
#[derive(Clone, Debug)]
pub struct Output {
    pub symbol: Symbol,
    /// As written, with the fixed coordinates and their rates put in: an expression of `t`,
    /// the parameters, the free coordinates and their rates.
    pub expr: Expr,
    /// Where the expression is in the file.
    pub span: Span,
    /// The unit, as written (its dimension is checked where the parameters' units decide it).
    pub unit: Option<String>,
    pub about: Option<String>,
}

/// A model read from a file.
#[derive(Clone, Debug)]
pub struct Model {
    /// `name`, or the file name.
    pub name: String,
    /// `source`: where the model comes from (the chapter's equation), or empty.
    pub source: String,
    /// The coordinate system (of the first particle, when there are several).
    pub system: SystemKind,
    /// What [`motus_mechanics::derive`] needs: the one particle `P` of a model with top-level
    /// `[coordinates]` and `[forces]`, or the particles of `[particles.NAME]`, in order.
    pub problem: Problem,
    /// Each parameter (value, unit, description, sign), in the order of the file; look one up
    /// by its symbol with [`Model::parameter`].
    pub parameters: Vec<Parameter>,
    /// Each unknown reaction and its description.
    pub unknowns: Vec<(Symbol, String)>,
    /// `[initial]`: values of free coordinates (`phi`) and rates (`phi'`), in the order of the
    /// file, each with its expression when it is written as one.
    pub initial: Vec<Initial>,
    /// `[simulate]`: each setting as written, with its place (keys and types checked).
    pub simulate: SimulateSettings,
    /// `[simulate] stop_when`: the conditions that end a simulation, in order.
    pub stop_when: Vec<StopCondition>,
    /// `[simulate] record_when`: conditions whose every crossing a simulation records (time
    /// and state) without stopping, in order.
    pub record_when: Vec<StopCondition>,
    /// `[outputs]`, in the order of the file.
    pub outputs: Vec<Output>,
    /// The file the model was read from.
    pub file: SourceFile,
    spans: ModelSpans,
}

/// Read the model in `src`, the text of a file named `file_name` (the name is used in
/// diagnostics only).
pub fn parse_model(file_name: &str, src: &str) -> Result<Model, ModelError> {
    read::read(file_name, src)
}

/// Read the model file at `path`.
pub fn load(path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
    let path = path.as_ref();
    let src = std::fs::read_to_string(path)
        .map_err(|e| ModelError::Io { path: path.display().to_string(), reason: e.to_string() })?;
    parse_model(&path.display().to_string(), &src)
}

/// Derive the equations of motion of `model`; a failure is located in the model's file.
pub fn derive_model(model: &Model) -> Result<EquationsOfMotion, ModelError> {
    // implicit constraints: gradients nonzero and independent at the initial state
    read::check_at_start(model)?;
    derive(&model.problem).map_err(|e| model.locate(e))
}

/// Derive the mass-matrix form `M q'' = f` of `model` (the reactions as expressions of `q''`);
/// a failure is located in the model's file.
pub fn derive_model_mass_matrix(model: &Model) -> Result<motus_mechanics::MassMatrixForm, ModelError> {
    motus_mechanics::derive_mass_matrix(&model.problem).map_err(|e| model.locate(e))
}

/// Derive the equations of motion of `model` by the moment of momentum about the frame's
/// origin ((6.79); (6.80) about a moving origin), for one particle: the equations only, since
/// the reactions whose line passes through the origin drop out and no other may be unknown.
/// No component equations are kept (there is no Newton–Euler trace).
pub fn derive_model_by_moment(model: &Model) -> Result<EquationsOfMotion, ModelError> {
    let equations = motus_mechanics::moment_of_momentum(&model.problem).map_err(|e| model.locate(e))?;
    Ok(EquationsOfMotion {
        free_coordinates: equations.iter().map(|e| e.coordinate).collect(),
        equations,
        reactions: Vec::new(),
        components: Vec::new(),
    })
}

/// [`Model::evaluate_initial`] on the parts of a model it reads and writes (a run's copies of
/// them, without a copy of the whole model).
pub fn evaluate_initial(parameters: &[Parameter], initial: &mut [Initial]) -> Result<(), Symbol> {
    for i in initial.iter_mut() {
        let Some(e) = &i.expression else { continue };
        i.value =
            e.eval(&|p| parameter_value(parameters, p)).ok().filter(|v| v.is_finite()).ok_or(i.coordinate)?;
    }
    Ok(())
}

impl Model {
    /// Parameter `s` (value, unit, description, sign), if it is one.
    pub fn parameter(&self, s: Symbol) -> Option<&Parameter> {
        self.parameters.iter().find(|p| p.symbol == s)
    }

    /// Each parameter and its value, in the order of the file (what the compiled systems take).
    pub fn parameter_values(&self) -> Vec<(Symbol, f64)> {
        self.parameters.iter().map(|p| (p.symbol, p.value)).collect()
    }

    /// The initial value of `s` (a coordinate or a rate), if `[initial]` gives one.
    pub fn initial_value(&self, s: Symbol) -> Option<f64> {
        initial_value(&self.initial, s)
    }

    /// Re-evaluate the `[initial]` values written as expressions at the current parameter
    /// values (after a change of the parameters), and return the first that has no finite
    /// value there, if one has not (the previous value is then kept).
    pub fn evaluate_initial(&mut self) -> Result<(), Symbol> {
        evaluate_initial(&self.parameters, &mut self.initial)
    }

    /// Whether the model declares its particles in `[particles.NAME]` (rather than being the
    /// one particle `P` of top-level `[coordinates]` and `[forces]`).
    pub fn has_named_particles(&self) -> bool {
        !(self.problem.particles.len() == 1 && self.problem.particles[0].name == read::PARTICLE)
    }

    /// The first place a force (or else a mass) names `s`, or the first `[forces]` header.
    fn where_used(&self, s: Symbol) -> Span {
        let uses = |symbols: &[(Symbol, Span)]| symbols.iter().find(|(t, _)| *t == s).map(|(_, at)| *at);
        let particles = &self.spans.particles;
        particles
            .iter()
            .flat_map(|p| p.force_symbols.iter())
            .find_map(|symbols| uses(symbols))
            .or_else(|| particles.iter().find_map(|p| uses(&p.mass_symbols)))
            .unwrap_or_else(|| particles.first().map(|p| p.forces).unwrap_or_default())
    }

    /// The message's name of a row of the solve: "the `k` component of particle `A`" ("the `k`
    /// component" in a one-particle model), or the constraint's.
    fn row_text(&self, row: ScalarRow) -> String {
        let particles = &self.problem.particles;
        let (particle, basis) = match row {
            ScalarRow::Constraint { constraint } => {
                let name = self.problem.constraints.get(constraint).map(|c| c.name.as_str()).unwrap_or("");
                return format!("second time derivative of constraint `{name}`");
            }
            ScalarRow::Component { particle, basis } => {
                let names = particles.get(particle).map(|p| p.placement.system.basis_names());
                (particle, names.and_then(|n| n.get(basis).copied()).unwrap_or(""))
            }
            ScalarRow::Moment { particle, axis } => {
                (particle, ["i", "j", "k"].get(axis).copied().unwrap_or(""))
            }
        };
        match (self.has_named_particles(), particles.get(particle)) {
            (true, Some(p)) => format!("`{basis}` component of particle `{}`", p.name),
            _ => format!("`{basis}` component"),
        }
    }

    /// The coordinate along a row's direction, with its `fixed` key's place, when it is fixed.
    fn fixed_along(&self, row: ScalarRow) -> Option<(Symbol, Span)> {
        let (particle, direction) = match row {
            ScalarRow::Component { particle, basis } => (particle, Some(basis)),
            // the moment's axis is a coordinate's direction only in Cartesian coordinates
            ScalarRow::Moment { particle, axis } => {
                let system = self.problem.particles.get(particle)?.placement.system;
                (particle, (system == SystemKind::Cartesian).then_some(axis))
            }
            ScalarRow::Constraint { .. } => return None,
        };
        let coordinate = self.problem.particles.get(particle)?.placement.coordinates.get(direction?)?.0;
        let spans = self.spans.particles.get(particle)?;
        spans.fixed.iter().find(|(s, _)| *s == coordinate).copied()
    }

    /// A derivation failure as an error located in the file: the indices the failure carries
    /// (particle, basis vector, constraint, force) are mapped to the spans of the file.
    fn locate(&self, e: DeriveError) -> ModelError {
        let file = self.file.clone();
        let hint = e.hint();
        let first = self.spans.particles.first().cloned().unwrap_or_default();
        match e {
            DeriveError::Force { at, error, .. } => {
                let force = self.problem.particles[at.particle].forces[at.force].name.clone();
                ModelError::Force { file, force, error }
            }
            DeriveError::NotLinear { unknown, at, equation } => ModelError::NotLinear {
                file,
                unknown,
                component: self.row_text(at.row),
                equation,
                span: self.where_used(unknown),
                hint,
            },
            DeriveError::Inconsistent { at, residual } => {
                let span = match at.row {
                    ScalarRow::Constraint { constraint } => {
                        self.spans.constraints.get(constraint).map(|(_, s)| *s).unwrap_or(first.forces)
                    }
                    ScalarRow::Component { particle, .. } | ScalarRow::Moment { particle, .. } => {
                        self.spans.particles.get(particle).map(|p| p.forces).unwrap_or(first.forces)
                    }
                };
                ModelError::Inconsistent {
                    file,
                    component: self.row_text(at.row),
                    residual,
                    span,
                    fixed: self.fixed_along(at.row),
                    hint,
                }
            }
            DeriveError::Underdetermined { unknown } => {
                let span = self
                    .spans
                    .unknown_entries
                    .iter()
                    .find(|(s, _)| *s == unknown)
                    .map(|(_, at)| *at)
                    // an acceleration: the coordinates of its own particle
                    .or_else(|| {
                        let p = self.problem.particles.iter().position(|p| {
                            p.placement.coordinates.iter().any(|(q, _)| *q == unknown.base())
                        })?;
                        self.spans.particles.get(p).map(|s| s.coordinates)
                    })
                    .unwrap_or(first.coordinates);
                ModelError::Underdetermined { file, unknown, span, hint }
            }
            DeriveError::Mechanics(m) => {
                let (span, hint) = match &m {
                    MechanicsError::FrameNeedsCartesian => (
                        self.spans.frame.unwrap_or(first.coordinates),
                        Some(
                            "remove the [frame], or give the intrinsic `path` instead of the curvature"
                                .to_owned(),
                        ),
                    ),
                    MechanicsError::ConstraintNeedsPosition(name) => (
                        self.spans
                            .constraints
                            .iter()
                            .find(|(n, _)| n == name)
                            .map(|(_, s)| *s)
                            .unwrap_or(first.coordinates),
                        Some(
                            "write the particle in cartesian, cylindrical or spherical coordinates"
                                .to_owned(),
                        ),
                    ),
                    MechanicsError::Differentiation(_)
                    | MechanicsError::MomentOfMomentum(_)
                    | MechanicsError::Origin(_) => (first.coordinates, None),
                    MechanicsError::Frame(_) => (self.spans.frame.unwrap_or(first.coordinates), None),
                };
                ModelError::Mechanics { file, message: m.to_string(), span, hint }
            }
        }
    }
}
