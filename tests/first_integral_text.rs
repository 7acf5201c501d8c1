//! Issue 15 item 1's leftovers in the report's text: the relativistic tube (Example 6.4,
//! s'' = 0 along the tube) has the first integral s'^2 = s'(0)^2 = (1e8)^2, printed as
//! `10^16` (not `10000000000000000`, the same number: the JSON keeps the exact digits), and
//! no turning point because v^2 does not depend on s (not "no turning point below the
//! initial state ... up to -100.0045976", a search range).

mod common;

use common::{example, motus};

#[test]
fn relativistic_tube_first_integral_is_readable() {
    let (code, out, err) = motus(&["analyze", &example("relativistic-tube.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("\n  s'^2 = 10^16\n"), "{out}");
    assert!(
        out.contains(
            "  period: none (v^2 does not depend on the coordinate: the speed is constant, no turning point anywhere (uniform motion, not an oscillation))"
        ),
        "{out}"
    );
    assert!(!out.contains("up to"), "{out}");
    let (code, json, _) = motus(&["analyze", &example("relativistic-tube.toml"), "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["first_integral"]["v_squared"], "10000000000000000");
    assert!(v["first_integral"]["turning_points"].is_null());
}

/// A bounded motion still has its turning points (the change above only applies when v^2 is
/// a constant): the pendulum of examples/pendulum-cylindrical.toml from phi = 0.5 at rest.
#[test]
fn a_pendulum_still_turns() {
    let (code, out, err) = motus(&["analyze", &example("pendulum-cylindrical.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("  turning points: phi = -0.5, phi = 0.5\n"), "{out}");
}
