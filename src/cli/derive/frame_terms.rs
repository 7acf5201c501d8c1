//! The trace of a model with `[frames]`: each frame's own fictitious terms, separately, and
//! whether its `fictitious` choice keeps them (the composition is motus-mechanics' frames.rs).

use std::fmt::Write as _;

use motus_expr::{Expr, Normalizer};
use motus_model::Model;
use motus_model::motus_mechanics::{Placement, kinematics_of_particles};

/// The lines for particle `name` (`of` its " of NAME" or empty), on the basis vectors
/// `basis`; empty for a model without `[frames]` (the one `[frame]`'s trace is unchanged).
pub(super) fn frame_terms_text(
    m: &Model,
    name: &str,
    of: &str,
    basis: &[&str],
    show: &dyn Fn(&Expr) -> String,
) -> String {
    let problem = &m.problem;
    if problem.frame.name.is_none() {
        return String::new();
    }
    let placements: Vec<(&str, &Placement)> =
        problem.particles.iter().map(|p| (p.name.as_str(), &p.placement)).collect();
    let mut normalizer = Normalizer::new(&problem.assumptions);
    // the derivation ran this already; an error there would have stopped it
    let Ok(all) = kinematics_of_particles(&placements, &problem.frame, problem.time, &mut normalizer) else {
        return String::new();
    };
    let Some(k) = problem.particles.iter().position(|p| p.name == name).map(|i| &all[i]) else {
        return String::new();
    };
    let mut s = String::new();
    let _ = writeln!(s, "frame terms{of} on {} (each frame's own; in a):", basis.join(", "));
    if k.frame_terms.is_empty() {
        let _ = writeln!(s, "  (none: the frames do not move)");
    }
    let Some(on) = &k.basis else { return s };
    for (frame, term, vector, kept) in &k.frame_terms {
        let parts: Vec<String> = on.iter().map(|b| show(&normalizer.normal_expr(&vector.dot(b)))).collect();
        let status = if *kept { "kept" } else { "dropped" };
        let _ = writeln!(s, "  {frame} {term} = ({})  {status}", parts.join(", "));
    }
    s
}
