//! The SVG of a plot: one panel per quantity on a shared time axis, or one quantity against
//! another in the plane; axis labels with Greek letters and units; every model string made safe
//! for XML (plotters escapes `& < > " '`, [`xml_safe`] the characters XML forbids).

use super::plot::{Column, Layout, PlotData};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Width of every plot, in pixels.
const WIDTH: u32 = 900;
/// Height of one panel against time.
const PANEL_HEIGHT: u32 = 190;
/// Side of a plot in the plane.
const PLANE_SIDE: u32 = 720;

/// `text` as it may appear in an XML 1.0 document: the characters XML forbids (NUL and the
/// other C0 controls but tab, newline and carriage return; U+FFFE, U+FFFF) written as `\u{..}`.
/// plotters escapes `& < > " '` itself.
pub(crate) fn xml_safe(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let forbidden = (c < ' ' && !matches!(c, '\t' | '\n' | '\r')) || matches!(c, '\u{FFFE}' | '\u{FFFF}');
        if forbidden {
            out.push_str(&c.escape_unicode().to_string());
        } else {
            out.push(c);
        }
    }
    out
}

/// The curves' colours (those of matplotlib's "tab10", darkest first): distinct, and dark
/// enough on white to read as thin lines.
const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

/// Font sizes of the axis names and the tick labels.
const AXIS_FONT: u32 = 15;
const TICK_FONT: u32 = 12;

/// The Greek letters by name, lower case then the capitals that differ from Latin ones.
const GREEK: [(&str, &str); 34] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("delta", "δ"),
    ("epsilon", "ε"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("iota", "ι"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("omicron", "ο"),
    ("pi", "π"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("tau", "τ"),
    ("upsilon", "υ"),
    ("phi", "φ"),
    ("chi", "χ"),
    ("psi", "ψ"),
    ("omega", "ω"),
    ("Gamma", "Γ"),
    ("Delta", "Δ"),
    ("Theta", "Θ"),
    ("Lambda", "Λ"),
    ("Xi", "Ξ"),
    ("Pi", "Π"),
    ("Sigma", "Σ"),
    ("Phi", "Φ"),
    ("Psi", "Ψ"),
    ("Omega", "Ω"),
];

/// A name as a reader writes it: `phi'` → `φ'`, `theta_1` → `θ_1`, `f_phi` → `f_φ`; each
/// part between underscores that is not a Greek letter's name unchanged.
pub(crate) fn greek(name: &str) -> String {
    let end = name.find('\'').unwrap_or(name.len());
    let (base, primes) = name.split_at(end);
    let parts: Vec<&str> = base
        .split('_')
        .map(|part| GREEK.iter().find(|(n, _)| *n == part).map_or(part, |(_, letter)| *letter))
        .collect();
    parts.join("_") + primes
}

/// The axis label of a column: `φ' (rad/s)`, or the name alone without a unit.
pub(crate) fn label(column: &Column) -> String {
    let name = xml_safe(&greek(&column.name));
    match &column.unit {
        Some(unit) => format!("{name} ({unit})"),
        None => name,
    }
}

/// `(lo, hi)` of `values` with a margin of 3% (a constant gets ±0.5), `(0, 1)` when empty.
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() || !hi.is_finite() {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 * hi.abs().max(1.0) {
        (lo - 0.5, hi + 0.5)
    } else {
        let pad = 0.03 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("cannot plot: {e}")
}

/// The SVG text of the plot; `title` is the model's name, `columns` the trajectory's.
pub(crate) fn svg(data: &PlotData, title: &str, columns: &[Column]) -> anyhow::Result<String> {
    let series = data.series();
    let size = match &data.layout {
        Layout::Panels(panels) => (WIDTH, (40 + PANEL_HEIGHT * panels.len() as u32).max(420)),
        Layout::Plane { .. } => (PLANE_SIDE, PLANE_SIDE),
    };
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE).map_err(error)?;
        let area = root.titled(&xml_safe(title), ("sans-serif", 20)).map_err(error)?;
        match &data.layout {
            Layout::Panels(panels) => draw_panels(&area, data, panels, &series, columns)?,
            Layout::Plane { x, y, same_scale } => {
                let points = series.into_iter().next().unwrap_or_default();
                draw_plane(&area, data, (*x, *y, *same_scale), points, columns)?
            }
        }
        root.present().map_err(error)?;
    }
    Ok(text)
}

/// One panel per column, stacked, the time axis shared (its labels on the lowest panel).
fn draw_panels(
    area: &DrawingArea<SVGBackend, Shift>,
    data: &PlotData,
    panels: &[usize],
    series: &[Vec<(f64, f64)>],
    columns: &[Column],
) -> anyhow::Result<()> {
    let (t0, t1) = {
        let ts = series.iter().flat_map(|s| s.iter().map(|p| p.0));
        let (lo, hi) = ts.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if lo.is_finite() && hi > lo { (lo, hi) } else { (0.0, 1.0) }
    };
    let time = label(&columns[0]);
    let areas = area.split_evenly((panels.len(), 1));
    for (i, ((panel, &column), points)) in areas.iter().zip(panels).zip(series).enumerate() {
        let lowest = i + 1 == panels.len();
        let (y0, y1) = bounds(points.iter().map(|p| p.1));
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .x_label_area_size(if lowest { 40 } else { 8 })
            .y_label_area_size(80)
            .build_cartesian_2d(t0..t1, y0..y1)
            .map_err(error)?;
        let no_labels = |_: &f64| String::new();
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(label(&columns[column]))
            .light_line_style(WHITE.mix(0.0))
            .axis_desc_style(("sans-serif", AXIS_FONT))
            .label_style(("sans-serif", TICK_FONT));
        if lowest {
            mesh.x_desc(time.as_str());
        } else {
            mesh.x_label_formatter(&no_labels);
        }
        mesh.draw().map_err(error)?;
        let color = COLORS[i % COLORS.len()];
        for piece in cut_jumps(points.clone(), false, data.is_wrapped(column)) {
            chart.draw_series(LineSeries::new(piece, color.stroke_width(2))).map_err(error)?;
        }
    }
    Ok(())
}

/// Column `y` against column `x`, the start marked; on one scale when both are lengths, so a
/// circle looks like one.
fn draw_plane(
    area: &DrawingArea<SVGBackend, Shift>,
    data: &PlotData,
    (x, y, same_scale): (usize, usize, bool),
    points: Vec<(f64, f64)>,
    columns: &[Column],
) -> anyhow::Result<()> {
    let (mut x0, mut x1) = bounds(points.iter().map(|p| p.0));
    let (mut y0, mut y1) = bounds(points.iter().map(|p| p.1));
    if same_scale {
        // the plotting area is square to within the label areas' difference
        let (wx, wy) = (x1 - x0, y1 - y0);
        if wx > wy {
            let c = 0.5 * (y0 + y1);
            (y0, y1) = (c - 0.5 * wx, c + 0.5 * wx);
        } else {
            let c = 0.5 * (x0 + x1);
            (x0, x1) = (c - 0.5 * wy, c + 0.5 * wy);
        }
    }
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(48)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(error)?;
    chart
        .configure_mesh()
        .x_desc(label(&columns[x]))
        .y_desc(label(&columns[y]))
        .light_line_style(WHITE.mix(0.0))
        .axis_desc_style(("sans-serif", AXIS_FONT))
        .label_style(("sans-serif", TICK_FONT))
        .draw()
        .map_err(error)?;
    let color = COLORS[0];
    let start = points.first().copied();
    for piece in cut_jumps(points, data.is_wrapped(x), data.is_wrapped(y)) {
        chart.draw_series(LineSeries::new(piece, color.stroke_width(2))).map_err(error)?;
    }
    if let Some(p) = start {
        chart.draw_series([Circle::new(p, 5, BLACK.filled())]).map_err(error)?;
    }
    Ok(())
}

/// The pieces of a curve to join: where a wrapped angle jumps by more than pi the curve is
/// cut, not drawn across the plot.
fn cut_jumps(points: Vec<(f64, f64)>, wrap_x: bool, wrap_y: bool) -> Vec<Vec<(f64, f64)>> {
    let pi = std::f64::consts::PI;
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for p in points {
        let current = out.last_mut().expect("one piece at least");
        let jump = current
            .last()
            .is_some_and(|q| (wrap_x && (p.0 - q.0).abs() > pi) || (wrap_y && (p.1 - q.1).abs() > pi));
        if jump {
            out.push(vec![p]);
        } else {
            current.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greek_names() {
        assert_eq!(greek("phi'"), "φ'");
        assert_eq!(greek("theta_1"), "θ_1");
        assert_eq!(greek("Omega"), "Ω");
        assert_eq!(greek("phil"), "phil");
        assert_eq!(greek("x'"), "x'");
        assert_eq!(greek("f_phi"), "f_φ");
        assert_eq!(greek("phi_theta''"), "φ_θ''");
    }

    #[test]
    fn a_wrapped_angle_is_cut_at_its_jumps() {
        let p = cut_jumps(vec![(0.0, 3.0), (1.0, 3.1), (2.0, -3.1), (3.0, -3.0)], false, true);
        assert_eq!(p.len(), 2);
        assert_eq!(cut_jumps(vec![(0.0, 3.0), (2.0, -3.1)], false, false).len(), 1);
        assert_eq!(cut_jumps(vec![(3.0, 0.0), (-3.1, 2.0)], true, false).len(), 2);
    }
}
