//! The model file of a chain of particles joined by springs, for tests/chain.rs and
//! benches/simulate.rs.

/// The model file of a chain of `n` particles `P1..Pn` (cartesian, `x1, y1, z1, …`): a spring
/// of stiffness `k_s` and natural length `L` from the origin to P1 and between neighbours, and
/// gravity `-m*g*k`. It starts stretched along a line in the horizontal plane, at rest.
pub fn chain_model(n: usize) -> String {
    let mut s = format!(
        "name = \"chain of {n} particles joined by springs\"\n\n[parameters]\n\
         m = {{ value = 0.1, unit = \"kg\" }}\n\
         k_s = {{ value = 50.0, unit = \"N/m\", about = \"stiffness of every spring\" }}\n\
         L = {{ value = 0.1, unit = \"m\", about = \"natural length of every spring\" }}\n\
         g = {{ value = 9.81, unit = \"m/s^2\" }}\n\n"
    );
    let spring = |d: &str| format!("-k_s*(norm({d}) - L)*unit({d})");
    for i in 1..=n {
        let mut forces = vec![("weight".to_owned(), "-m*g*k".to_owned())];
        let left = if i == 1 { "pos_P1".to_owned() } else { format!("pos_P{i} - pos_P{}", i - 1) };
        forces.push(("left".into(), spring(&left)));
        if i < n {
            forces.push(("right".into(), spring(&format!("pos_P{i} - pos_P{}", i + 1))));
        }
        let forces: Vec<String> = forces.iter().map(|(k, v)| format!("{k} = \"{v}\"")).collect();
        s += &format!(
            "[particles.P{i}]\ncoordinates = {{ system = \"cartesian\", names = [\"x{i}\", \"y{i}\", \"z{i}\"] }}\n\
             forces = {{ {} }}\n\n",
            forces.join(", ")
        );
    }
    s += "[initial]\n";
    for i in 1..=n {
        s += &format!(
            "x{i} = {}\ny{i} = {}\nz{i} = 0.0\n\"x{i}'\" = 0.0\n\"y{i}'\" = 0.0\n\"z{i}'\" = 0.0\n",
            0.12 * i as f64,
            0.01 * i as f64
        );
    }
    s
}
