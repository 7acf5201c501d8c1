//! A constraint on coordinates measured from another particle (issue 13: items 1 and 2
//! together) is refused with a diagnostic: the reaction on the origin particle (the rod pulls
//! both bobs) would be left out, and the first bob would swing as if alone. A constraint on a
//! particle placed from the frame's origin, in a model with relative coordinates, derives.

use motus::model::{derive_model, parse_model};

/// Two bobs, B about A; A free in the plane, B on a circle about A written as a constraint
/// `constraint` on the coordinates it names.
fn model(constraint: &str) -> String {
    format!(
        "[parameters]\nm1 = 1.0\nm2 = 0.5\nl1 = 1.0\nl2 = 0.7\ng = 9.81\n\
         [unknowns]\nT1 = \"rod from the pin\"\n\
         [particles.A]\nmass = \"m1\"\ncoordinates = {{ system = \"cylindrical\", names = [\"r1\", \"phi1\", \"z1\"], fixed = {{ r1 = \"l1\", z1 = \"0\" }} }}\n\
         forces = {{ weight = \"m1*g*i\", rod1 = \"-T1*e_r\" }}\n\
         [particles.B]\nmass = \"m2\"\ncoordinates = {{ system = \"cartesian\", origin = \"A\", names = [\"x2\", \"y2\", \"z2\"], fixed = {{ z2 = \"0\" }} }}\n\
         forces = {{ weight = \"m2*g*i\" }}\n\
         [constraints]\nrod2 = {{ expr = \"{constraint}\", multiplier = \"T2\" }}\n\
         [initial]\nphi1 = 1.0\n\"phi1'\" = 0.0\nx2 = 0.7\n\"x2'\" = 0.0\ny2 = 0.0\n\"y2'\" = 0.0\n"
    )
}

#[test]
fn a_constraint_on_coordinates_from_another_particle_is_refused() {
    let src = model("x2^2 + y2^2 - l2^2");
    let m = parse_model("bobs.toml", &src).expect("reads");
    let e = derive_model(&m).expect_err("refused");
    let text = e.to_string();
    assert!(
        text.contains("constraint `rod2` names the coordinates of `B`, which are measured from `A`"),
        "{text}"
    );
    assert!(e.line_column().is_some(), "{text}");
}
