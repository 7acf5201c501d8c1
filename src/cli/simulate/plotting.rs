//! `--plot`: the columns described for the labels, the plot's own solve on its own grid, and
//! the SVG written.

use super::plot::{Column, Layout, PlotData, Request, layout, samples};
use super::{Prepared, Settings, run_into};
use crate::cli::atomic::AtomicFile;
use anyhow::Context;
use motus_expr::{AstKind, Symbol};
use motus_model::Model;
use motus_model::motus_mechanics::SystemKind;
use motus_model::motus_mechanics::forces::ALL_BASIS_NAMES;
use motus_model::units::{self, Dim};
use std::io::Write;
use std::path::Path;

/// Below motus-ode's bound of 1e9 intervals on a grid.
const MAX_GRID_INTERVALS: f64 = 5e8;

/// Units whose scale is SI's: only then is a length in metres and a time in seconds. A model
/// that declares any other (`ft`, `min`, `deg`) or none at all gets names without units.
const SI_UNITS: [&str; 14] = ["kg", "m", "s", "N", "J", "W", "Pa", "Hz", "rad", "A", "C", "V", "T", "ohm"];

/// Whether the model gives units, all of them SI's.
fn si_units(model: &Model) -> bool {
    let declared: Vec<&str> = model.parameters.iter().filter_map(|p| p.unit.as_deref()).collect();
    !declared.is_empty()
        && declared.iter().all(|u| {
            u.split(|c: char| !c.is_ascii_alphabetic())
                .filter(|w| !w.is_empty())
                .all(|w| SI_UNITS.contains(&w))
        })
}

/// Whether coordinate `index` of `system` is an angle (else a length).
fn is_angle(system: SystemKind, index: usize) -> bool {
    matches!((system, index), (SystemKind::Cylindrical, 1) | (SystemKind::Spherical, 1 | 2))
}

/// Whether the reaction `unknown` is a force by the model's units: every force it appears in
/// checks with it a force and at least one fails with it a pure number (a term `-N*e_r`). A
/// reaction whose place does not decide (a coefficient without a unit beside it) is not.
fn reaction_is_force(model: &Model, unknown: Symbol) -> bool {
    let coordinates: Vec<(Symbol, Dim)> = model
        .problem
        .particles
        .iter()
        .flat_map(|p| {
            let system = p.placement.system;
            p.placement
                .coordinates
                .iter()
                .enumerate()
                .map(move |(i, (s, _))| (*s, if is_angle(system, i) { Dim::NONE } else { Dim::LENGTH }))
        })
        .collect();
    let vectors: Vec<String> = model.problem.particles.iter().map(|p| p.name.clone()).collect();
    let velocity = Dim::LENGTH / Dim::TIME;
    let dim_of = |candidate: Dim| {
        let coordinates = &coordinates;
        let vectors = &vectors;
        move |kind: &AstKind| -> Option<Dim> {
            let AstKind::Sym(s) = kind else { return None };
            if let Some((_, d)) = coordinates.iter().find(|(c, _)| *c == s.base()) {
                return Some((0..s.order()).fold(*d, |d, _| d / Dim::TIME));
            }
            if s.order() > 0 {
                return None;
            }
            if *s == unknown {
                return Some(candidate);
            }
            if let Some(p) = model.parameters.iter().find(|p| p.symbol == *s) {
                return p.dimension;
            }
            let name = s.name();
            let of_particle = |prefix: &str| {
                name == prefix
                    || name
                        .strip_prefix(prefix)
                        .and_then(|n| n.strip_prefix('_'))
                        .is_some_and(|n| vectors.iter().any(|v| v == n))
            };
            if name == "t" {
                Some(Dim::TIME)
            } else if ALL_BASIS_NAMES.contains(&name) {
                Some(Dim::NONE)
            } else if name == "speed" || of_particle("vel") {
                Some(velocity)
            } else if of_particle("pos") {
                Some(Dim::LENGTH)
            } else {
                None
            }
        }
    };
    let (as_force, as_number) = (dim_of(Dim::force()), dim_of(Dim::NONE));
    let mut decided = false;
    for force in model.problem.particles.iter().flat_map(|p| &p.forces) {
        if !force.expr.symbols_with_spans().iter().any(|(s, _)| *s == unknown) {
            continue;
        }
        if units::check(&force.expr, Dim::force(), "force", &as_force).is_err() {
            return false;
        }
        decided |= units::check(&force.expr, Dim::force(), "force", &as_number).is_err();
    }
    decided
}

/// The columns `t, states…, reactions…` of `prepared`, each with its unit where the model
/// gives one: SI units throughout, and for a reaction, a place in a force that decides it.
pub(crate) fn columns(model: &Model, prepared: &Prepared) -> Vec<Column> {
    let si = si_units(model);
    let angle_of = |base: motus_expr::Symbol| {
        model.problem.particles.iter().find_map(|p| {
            let i = p.placement.coordinates.iter().position(|(s, _)| *s == base)?;
            Some(is_angle(p.placement.system, i))
        })
    };
    let mut out = vec![Column { name: "t".to_owned(), unit: si.then(|| "s".to_owned()), angle: false }];
    for s in prepared.system.states() {
        let angle = angle_of(s.base()).unwrap_or(false);
        let base = if angle { "rad" } else { "m" };
        let unit = si.then(|| if s.order() == 0 { base.to_owned() } else { format!("{base}/s") });
        out.push(Column { name: s.to_string(), unit, angle: angle && s.order() == 0 });
    }
    for name in prepared.system.reaction_names() {
        let unknown = model.unknowns.iter().map(|(u, _)| *u).find(|u| u.to_string() == name);
        let unit = (si && unknown.is_some_and(|u| reaction_is_force(model, u))).then(|| "N".to_owned());
        out.push(Column { name, unit, angle: false });
    }
    out
}

/// What `--plot` draws, checked before the run.
pub(crate) struct Plot<'a> {
    pub(crate) path: &'a Path,
    pub(crate) layout: Layout,
    pub(crate) columns: Vec<Column>,
    pub(crate) wrap: bool,
}

impl<'a> Plot<'a> {
    pub(crate) fn new(
        path: &'a Path,
        request: &Request,
        wrap: bool,
        model: &Model,
        prepared: &Prepared,
    ) -> anyhow::Result<Self> {
        let columns = columns(model, prepared);
        let layout = layout(request, &columns, prepared.dimension())?;
        Ok(Self { path, layout, columns, wrap })
    }

    /// Solve again on the plot's own grid (the solver's dense output: `steps` accepted steps
    /// of the run, which reached `t_last`, give [`samples`] points from t0 to there) and write
    /// the SVG. The same options but the grid, so the same steps (the grid does not change
    /// them) and the same stop or failure, at the same time; `partial` marks the title of a
    /// failed run. A failure of the plot's solve alone (a reaction not finite at a time of
    /// the plot's finer grid only) gives a plot titled partial too, and its reason, for a note.
    pub(crate) fn write(
        &self,
        model: &Model,
        settings: &Settings,
        prepared: &Prepared,
        (steps, t_last): (usize, f64),
        partial: bool,
    ) -> anyhow::Result<Option<String>> {
        let (covered, whole) = (t_last - settings.t0, settings.t_end - settings.t0);
        // the solver refuses a grid of more than 1e9 intervals over [t0, t_end]
        let dt = (covered / samples(steps) as f64).max(whole / MAX_GRID_INTERVALS);
        let plot_settings = Settings { dt: Some(dt), ..settings.clone() };
        let mut data =
            PlotData::new(self.layout.clone(), &self.columns, self.wrap, (settings.t0, settings.t_end));
        let ended = run_into(model, &plot_settings, prepared, &mut data);
        let own_failure = match ended.failure {
            Some(e) if !partial => Some(format!("{e:#}")),
            _ => None,
        };
        let title = if partial || own_failure.is_some() {
            format!("{} (partial)", model.name)
        } else {
            model.name.clone()
        };
        let text = super::plot_svg::svg(&data, &title, &self.columns)
            .map_err(|e| anyhow::anyhow!("--plot {}: {e}", self.path.display()))?;
        let mut file = AtomicFile::create(self.path)?;
        file.write_all(text.as_bytes()).with_context(|| format!("cannot write {}", self.path.display()))?;
        file.commit()?;
        Ok(own_failure)
    }
}
