//! Plots that cannot lie (issue 17, item 1): `motus simulate --plot` draws from the solver's
//! dense output at the plot's own resolution (not `--dt`), one panel per quantity on a shared
//! time axis, paths in the plane, angles wrapped on request, the reactions of a prescribed
//! motion, Greek names and units on the axes, model strings escaped, and nothing but SVG.

mod common;
use common::temp_dir::TempDir;
use common::{bundled_models, example, motus};

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The value of attribute `name` in the tag text `tag`.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    Some(&tag[start..start + tag[start..].find('"')?])
}

/// The curves of an SVG: the points of its polylines of stroke width 2 (the axes and ticks are
/// of width 1), in pixels, in the order drawn.
fn curves(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .map(|piece| &piece[..piece.find("/>").expect("a polyline ends")])
        .filter(|tag| attribute(tag, "stroke-width") == Some("2"))
        .map(|tag| {
            attribute(tag, "points")
                .expect("points")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect()
        })
        .collect()
}

/// The texts of the SVG (labels, ticks, title), unescaped only of surrounding space.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|piece| {
            let body = &piece[piece.find('>').expect("a text tag ends") + 1..];
            body[..body.find("</text>").expect("a text closes")].trim().to_owned()
        })
        .collect()
}

/// The interior strict extrema of a sequence, ties (equal neighbours, as pixels round) merged.
fn interior_extrema(values: impl Iterator<Item = f64>) -> usize {
    let mut v: Vec<f64> = Vec::new();
    for x in values {
        if v.last() != Some(&x) {
            v.push(x);
        }
    }
    v.windows(3).filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0).count()
}

/// Foucault's pendulum at its default grid (t_end = 3600 s, output every 18 s, longer than the
/// 16.4 s swing): the drawn x(t) has every swing. Oracle, (6.113o) with (6.113f): released from
/// rest at x0, x = x0*(cos(omega*t)*cos(omega* t) + (omega/omega*)*sin(omega*t)*sin(omega* t)),
/// omega = Omega*sin(lambda), omega* = sqrt(omega^2 + g/l); its extrema on (0, 3600) counted
/// from the closed form sampled every millisecond.
#[test]
fn foucault_at_the_default_grid_shows_every_swing() {
    let dir = TempDir::new("plots", "foucault");
    let (svg, csv) = (dir.path("fs.svg"), dir.path("fs.csv"));
    let (code, _, err) = motus(&["simulate", &example("foucault-small.toml"), "--plot", &svg, "--out", &csv]);
    assert_eq!((code, err.as_str()), (0, ""));
    // the file's grid is as coarse as before: 201 rows cannot show 400-odd extrema
    let rows = read(&csv).lines().count() - 1;
    assert_eq!(rows, 201);

    let (g, l, big_omega, lambda, x0, t_end) = (9.81f64, 67.0f64, 7.292e-5f64, 0.8527f64, 1.0, 3600.0);
    let omega = big_omega * lambda.sin();
    let omega_star = (omega * omega + g / l).sqrt();
    let x = |t: f64| {
        x0 * ((omega * t).cos() * (omega_star * t).cos()
            + omega / omega_star * (omega * t).sin() * (omega_star * t).sin())
    };
    let n = 3_600_000;
    let exact = interior_extrema((0..=n).map(|k| x(t_end * k as f64 / n as f64)));
    // about two per swing of 2*pi/omega* = 16.4 s
    let swings = t_end * omega_star / std::f64::consts::PI;
    assert!((exact as f64 - swings).abs() <= 1.0, "{exact} extrema, {swings} half-swings");
    assert!(exact > 2 * rows, "{exact}: the test needs more extrema than the grid has rows");

    let text = read(&svg);
    let drawn = curves(&text);
    assert_eq!(drawn.len(), 2, "one panel for x, one for y");
    // SVG y grows downwards: an extremum is one either way
    let drawn_x = interior_extrema(drawn[0].iter().map(|p| p.1));
    assert_eq!(drawn_x, exact, "extrema of the drawn x(t)");
    // the panels share the time axis: the same first and last pixel column
    assert_eq!(drawn[0].first().map(|p| p.0), drawn[1].first().map(|p| p.0));
    assert_eq!(drawn[0].last().map(|p| p.0), drawn[1].last().map(|p| p.0));
    // the labels name the quantities with their units (the model's are SI)
    let labels = texts(&text);
    for want in ["x (m)", "y (m)", "t (s)"] {
        assert!(labels.iter().any(|t| t == want), "no label {want}: {labels:?}");
    }
    // --dt does not change the plot: the solver's steps are the same, the grid is the plot's
    let coarse = dir.path("coarse.svg");
    let (code, _, _) =
        motus(&["simulate", &example("foucault-small.toml"), "--plot", &coarse, "--dt", "100"]);
    assert_eq!(code, 0);
    assert_eq!(read(&coarse), text);
}

/// Every bundled example plots (exit 0) a well-formed, non-empty SVG: each curve has points
/// and the SVG closes.
#[test]
fn every_bundled_example_plots() {
    let dir = TempDir::new("plots", "bundled");
    let models = bundled_models();
    assert!(models.len() >= 20, "{} models", models.len());
    for model in &models {
        let name = model.file_stem().unwrap().to_string_lossy().into_owned();
        let svg = dir.path(&format!("{name}.svg"));
        let (code, _, err) = motus(&["simulate", &model.display().to_string(), "--plot", &svg]);
        assert_eq!(code, 0, "{name}: {err}");
        let text = read(&svg);
        assert_well_formed(&text);
        let drawn = curves(&text);
        assert!(!drawn.is_empty(), "{name}: no curve");
        for (i, c) in drawn.iter().enumerate() {
            assert!(c.len() >= 2, "{name}: curve {i} has {} points", c.len());
        }
    }
}

/// `--path x,y` on the projectile (6.35) draws y against x: every drawn point lies on the
/// trajectory y(x) of the CSV (computed on a fine grid), mapped to pixels by the bounding
/// boxes, to within 2 pixels. A plot of y against t would miss by tens of pixels (the drag
/// slows x, so x is not proportional to t).
#[test]
fn the_projectile_path_is_y_against_x() {
    let dir = TempDir::new("plots", "path");
    let (svg, csv) = (dir.path("path.svg"), dir.path("path.csv"));
    let model = example("projectile-drag.toml");
    let (code, _, err) =
        motus(&["simulate", &model, "--plot", &svg, "--path", "x,y", "--out", &csv, "--dt", "0.001"]);
    assert_eq!(code, 0);
    assert!(common::stop_note(&err, "y < 0").is_some(), "{err}");
    let text = read(&csv);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (ix, iy) =
        (header.iter().position(|c| *c == "x").unwrap(), header.iter().position(|c| *c == "y").unwrap());
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            (v[ix], v[iy])
        })
        .collect();
    assert!(rows.windows(2).all(|w| w[1].0 > w[0].0), "x increases");
    let y_at = |x: f64| {
        let k = rows.partition_point(|r| r.0 < x).clamp(1, rows.len() - 1);
        let (a, b) = (rows[k - 1], rows[k]);
        a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
    };
    let bbox = |ps: &[(f64, f64)]| {
        ps.iter().fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |b, p| {
            (b.0.min(p.0), b.1.max(p.0), b.2.min(p.1), b.3.max(p.1))
        })
    };
    let drawn = curves(&read(&svg));
    assert_eq!(drawn.len(), 1);
    let path = &drawn[0];
    assert!(path.len() > 100, "{} points", path.len());
    let (px0, px1, py0, py1) = bbox(path);
    let (x0, x1, y0, y1) = bbox(&rows);
    let mut worst: f64 = 0.0;
    for &(px, py) in path {
        let x = x0 + (px - px0) / (px1 - px0) * (x1 - x0);
        // pixels grow downwards: the highest point is the least py
        let want = py1 - (y_at(x) - y0) / (y1 - y0) * (py1 - py0);
        worst = worst.max((py - want).abs());
    }
    assert!(worst <= 2.0, "a drawn point {worst} px off the trajectory");
    // the axes are x and y, both lengths in metres
    let labels = texts(&read(&svg));
    assert!(labels.iter().any(|t| t == "x (m)") && labels.iter().any(|t| t == "y (m)"), "{labels:?}");
}

/// A run stopped long before `t_end` gets all the plot's points over the time it covered: the
/// projectile lands at t = 4.76 s of a t_end of 10^5 s and its path still has its 2^15 points
/// (decimated to at most 6 per interval of 1024), not the 2 points 2^15*4.76/10^5 would give.
#[test]
fn a_stop_long_before_t_end_keeps_the_plots_resolution() {
    let dir = TempDir::new("plots", "early-stop");
    let svg = dir.path("p.svg");
    let model = example("projectile-drag.toml");
    let (code, _, err) = motus(&["simulate", &model, "--plot", &svg, "--path", "x,y", "--t-end", "1e5"]);
    assert_eq!(code, 0);
    assert!(common::stop_note(&err, "y < 0").is_some(), "{err}");
    let drawn = curves(&read(&svg));
    assert!(drawn[0].len() > 1000, "{} points", drawn[0].len());
}

/// Only SVG is written: `--plot x.png` is a usage error (exit 2) before any work, no file made.
#[test]
fn a_plot_not_in_svg_is_refused() {
    let dir = TempDir::new("plots", "png");
    let png = dir.path("x.png");
    let (code, out, err) = motus(&["simulate", &example("projectile-drag.toml"), "--plot", &png]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(
        err,
        format!("error: --plot {png}: the file must end in .svg (SVG is the only plot format)\n")
    );
    assert!(!std::path::Path::new(&png).exists());
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

/// The reactions of a prescribed motion (Example 6.6, (6.19b): N = m*R*omega^2, f_phi = 0,
/// f_z = W) are plotted against t, one panel each: flat lines, labelled.
#[test]
fn a_prescribed_motion_plots_its_reactions() {
    let dir = TempDir::new("plots", "prescribed");
    let svg = dir.path("ride.svg");
    let (code, _, err) = motus(&["simulate", &example("amusement-ride.toml"), "--plot", &svg]);
    assert_eq!((code, err.as_str()), (0, ""));
    let text = read(&svg);
    let drawn = curves(&text);
    assert_eq!(drawn.len(), 3, "N, f_phi, f_z");
    for c in &drawn {
        assert!(c.len() >= 2);
        assert!(c.iter().all(|p| p.1 == c[0].1), "a constant reaction is a flat line");
        assert!(c.last().unwrap().0 - c[0].0 > 700.0, "across the panel");
    }
    let labels = texts(&text);
    // the model's units are SI, and each reaction multiplies a unit vector in a force: newtons
    for want in ["N (N)", "f_φ (N)", "f_z (N)", "t (s)"] {
        assert!(labels.iter().any(|t| t == want), "no label {want}: {labels:?}");
    }
    // the tick labels of the first panel bracket N = 70*3.048*2.84^2 = 1720.87 N
    let n = 70.0 * 3.048 * 2.84f64.powi(2);
    let ticks: Vec<f64> = labels.iter().filter_map(|t| t.parse().ok()).collect();
    assert!(ticks.iter().any(|v| *v < n) && ticks.iter().any(|v| *v > n && *v < n + 1.0), "{ticks:?}");
}

/// `--plot-vars` picks the panels (coordinates, rates, reactions) by their CSV names; Greek
/// names are written as letters, a rate's unit is over seconds; a misspelt name is a
/// diagnostic with a hint.
#[test]
fn plot_vars_choose_the_panels() {
    let dir = TempDir::new("plots", "vars");
    let svg = dir.path("v.svg");
    let model = example("pendulum-cylindrical.toml");
    let (code, _, err) = motus(&["simulate", &model, "--plot", &svg, "--plot-vars", "phi,phi',T"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let text = read(&svg);
    assert_eq!(curves(&text).len(), 3);
    let labels = texts(&text);
    for want in ["φ (rad)", "φ&apos; (rad/s)", "T (N)"] {
        assert!(labels.iter().any(|t| t == want), "no label {want}: {labels:?}");
    }
    let (code, out, err) = motus(&["simulate", &model, "--plot", &svg, "--plot-vars", "phi,phii"]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(
        err,
        "error: --plot-vars: `phii` is not a coordinate, a rate or a reaction of this model; did you mean `phi`?\n"
    );
    // the plot flags need --plot
    let (code, _, err) = motus(&["simulate", &model, "--plot-vars", "phi"]);
    assert_eq!(code, 2, "{err}");
}

/// An angle that unwinds (a pendulum started fast enough to go over the top) is plotted as
/// computed; `--wrap-angles` draws it in (-pi, pi], cut where it jumps.
#[test]
fn angles_unwind_unless_wrapped() {
    let dir = TempDir::new("plots", "wrap");
    let model = example("pendulum-cylindrical.toml");
    let ticks = |svg: &str| -> Vec<f64> { texts(&read(svg)).iter().filter_map(|t| t.parse().ok()).collect() };
    let (plain, wrapped) = (dir.path("plain.svg"), dir.path("wrapped.svg"));
    // phi' = 5 rad/s at phi = 0.5: by energy it goes over the top when phi'^2 > 2*(g/l)*(1 + cos(0.5)) = 18.4
    let args = ["simulate", &model, "--set", "phi'=5", "--plot-vars", "phi"];
    let (code, _, err) = motus(&[&args[..], &["--plot", &plain]].concat());
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = motus(&[&args[..], &["--plot", &wrapped, "--wrap-angles"]].concat());
    assert_eq!((code, err.as_str()), (0, ""));
    // time ticks go to 10; the angle's go far past pi unwrapped
    let plain_max = ticks(&plain).into_iter().fold(f64::NEG_INFINITY, f64::max);
    assert!(plain_max > 15.0, "{plain_max}");
    let wrapped_ticks: Vec<f64> = ticks(&wrapped);
    let angle_ticks: Vec<f64> = wrapped_ticks.iter().copied().filter(|v| *v < 0.0).collect();
    assert!(!angle_ticks.is_empty() && angle_ticks.iter().all(|v| *v >= -3.5), "{wrapped_ticks:?}");
    // one piece per turn: the jumps of 2*pi are not drawn
    assert!(curves(&read(&wrapped)).len() >= 3, "{}", curves(&read(&wrapped)).len());
}

/// Strings from the model reach the SVG escaped: a name with `<`, `&` and quotes is text, not
/// markup.
#[test]
fn model_strings_are_escaped() {
    let dir = TempDir::new("plots", "escape");
    let source = read(&example("projectile-drag.toml"))
        .replace("name = \"projectile with quadratic drag\"", "name = \"<b>drag</b> & 'lift' \\\"x\\\"\"");
    let model = dir.write("evil.toml", &source);
    let svg = dir.path("evil.svg");
    for extra in [&[][..], &["--path", "x,y"][..]] {
        let (code, _, err) = motus(&[&["simulate", &model, "--plot", &svg][..], extra].concat());
        assert_eq!(code, 0);
        assert!(common::stop_note(&err, "y < 0").is_some(), "{err}");
        let text = read(&svg);
        assert_well_formed(&text);
        assert!(!text.contains("<b>"), "markup from the name");
        assert!(
            text.contains("&lt;b&gt;drag&lt;/b&gt; &amp; &apos;lift&apos; &quot;x&quot;"),
            "{}",
            &text[..600]
        );
    }
}

/// Well-formed enough for any XML reader: no bare `&`, every tag closed in order.
fn assert_well_formed(svg: &str) {
    for (i, _) in svg.match_indices('&') {
        let rest = &svg[i..];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].iter().any(|e| rest.starts_with(e)),
            "a bare `&`: {}",
            &rest[..rest.len().min(20)]
        );
    }
    let mut stack: Vec<&str> = Vec::new();
    for piece in svg.split('<').skip(1) {
        let tag = &piece[..piece.find('>').expect("a tag ends")];
        assert!(!tag.contains('"') || tag.matches('"').count() % 2 == 0, "unbalanced quotes: {tag}");
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name = tag.split_whitespace().next().unwrap();
        if let Some(closing) = name.strip_prefix('/') {
            assert_eq!(stack.pop(), Some(closing), "unbalanced </{closing}>");
        } else {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
}
