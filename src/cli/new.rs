//! `motus new NAME [--system cartesian|cylindrical|spherical|intrinsic]`: a commented template
//! model in `NAME.toml` that derives and simulates as it is, to edit into one's own.

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use motus_expr::print::escape::visible;
use std::io::Write;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum System {
    Cartesian,
    Cylindrical,
    Spherical,
    Intrinsic,
}

#[derive(Debug, Args)]
pub struct NewArgs {
    /// The model's file (`.toml` is added when missing) and, with `_` and `-` as spaces, its name.
    #[arg(value_name = "NAME")]
    name: PathBuf,
    /// The coordinate system of the template (docs/model-format.md).
    #[arg(long, value_enum, default_value_t = System::Cartesian)]
    system: System,
}

const HEADER: &str = "\
# A motus model (docs/model-format.md). Edit it, then:
#   motus derive FILE        the equations of motion and the reactions
#   motus simulate FILE      the trajectory (--plot FILE.svg to draw it)
#   motus analyze FILE       equilibria, stability, closed forms
#   motus report FILE -o FILE.html
# Expressions use the parameters, the coordinates, their rates (x' is dx/dt), t, and the
# basis vectors of the system (i, j, k; e_r, e_phi, …); forces are vectors.
";

/// The body of the template of `system` (after `name` and `source`).
fn body(system: System) -> &'static str {
    match system {
        System::Cartesian => {
            "\
[parameters]
m = { value = 1.0, unit = \"kg\", about = \"mass\" }
g = { value = 9.81, unit = \"m/s^2\", about = \"gravity\" }
c = { value = 0.1, unit = \"kg/s\", about = \"linear drag coefficient\" }

[coordinates]
system = \"cartesian\"          # x, y, z along i, j, k
fixed = { z = \"0\" }             # free: x, y (motion in the vertical plane)

[forces]
weight = \"-m*g*j\"               # j points up
drag = \"-c*vel\"                 # vel is the particle's velocity (speed is its length)

[initial]
x = 0.0
y = 0.0
\"x'\" = 10.0
\"y'\" = 10.0

[simulate]
t_end = 3.0
stop_when = \"y < 0\"             # stop on landing
"
        }
        System::Cylindrical => {
            "\
[parameters]
m = { value = 1.0, unit = \"kg\", about = \"mass of the bob\" }
g = { value = 9.81, unit = \"m/s^2\", about = \"gravity\" }
l = { value = 1.0, unit = \"m\", about = \"length of the rod\" }

[coordinates]
system = \"cylindrical\"        # r, phi, z along e_r, e_phi, e_z (= k)
fixed = { r = \"l\", z = \"0\" }    # free: phi, the angle from i (here the downward vertical)

[unknowns]
T = \"rod tension\"               # a reaction: solved for with the equations of motion

[forces]
weight = \"m*g*i\"                # i points down
tension = \"-T*e_r\"

[initial]
phi = 0.5
\"phi'\" = 0.0

[simulate]
t_end = 10.0
"
        }
        System::Spherical => {
            "\
[parameters]
m = { value = 1.0, unit = \"kg\", about = \"mass of the bob\" }
g = { value = 9.81, unit = \"m/s^2\", about = \"gravity\" }
l = { value = 1.0, unit = \"m\", about = \"length of the rod\" }

[coordinates]
system = \"spherical\"          # r, theta (from k), phi (about k) along e_r, e_theta, e_phi
fixed = { r = \"l\" }             # free: theta, phi

[unknowns]
T = \"rod tension\"

[forces]
weight = \"m*g*k\"                # k points down, theta is measured from it
tension = \"-T*e_r\"

[initial]
theta = 0.5
\"theta'\" = 0.0
phi = 0.0
\"phi'\" = 1.0

[simulate]
t_end = 10.0
"
        }
        System::Intrinsic => {
            "\
[parameters]
m = { value = 1.0, unit = \"kg\", about = \"mass of the bead\" }
g = { value = 9.81, unit = \"m/s^2\", about = \"gravity\" }
l = { value = 1.0, unit = \"m\", about = \"radius of the circular wire\" }

[coordinates]
system = \"intrinsic\"          # s, the arc length, along e_t; e_n toward the centre
curvature = \"1/l\"               # the path: a circle of radius l

[unknowns]
N = \"normal force of the wire\"

[forces]
weight = \"-m*g*(sin(s/l)*e_t + cos(s/l)*e_n)\"   # s = 0 at the lowest point
normal = \"N*e_n\"

[initial]
s = 0.5
\"s'\" = 0.0

[simulate]
t_end = 10.0
"
        }
    }
}

/// A TOML basic string's content.
fn toml_string(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// The template of a model called `name` in `system`.
fn template(name: &str, system: System) -> String {
    let system_name = format!("{system:?}").to_lowercase();
    format!(
        "{HEADER}\nname = \"{}\"\nsource = \"template: motus new --system {system_name}\"\n\n{}",
        toml_string(name),
        body(system)
    )
}

pub fn run(args: &NewArgs, out: &mut dyn Write, _err: &mut dyn Write) -> anyhow::Result<u8> {
    let mut path = args.name.clone();
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        let mut s = path.into_os_string();
        s.push(".toml");
        path = PathBuf::from(s);
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("model");
    let name = stem.replace(['_', '-'], " ");
    if path.exists() {
        bail!(
            "{} exists already: give another name (motus new never overwrites a file)",
            visible(&path.display().to_string())
        );
    }
    let mut file = crate::cli::atomic::AtomicFile::create(&path)?;
    file.write_all(template(&name, args.system).as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    file.commit()?;
    writeln!(out, "wrote {}", visible(&path.display().to_string()))?;
    Ok(0)
}
