//! The n-link pendulum (issue 13): its model file, and its mechanics worked out by hand as
//! numeric oracles (mass matrix, tensions, energy), for tests/linked_particles.rs and the
//! mass-matrix form's tests.
//!
//! Bob `Pi` of mass `mi` hangs from bob `P(i-1)` (from the pin for `P1`) on a rod of length
//! `li`, in cylindrical coordinates with `i` pointing down, placed relative to the bob before
//! (`origin = "P(i-1)"`): `phii` is rod i's angle from the downward vertical, `ri = li`,
//! `zi = 0`. Rod i's tension `Ti` (an unknown) pulls `Pi` toward `P(i-1)` and `P(i-1)` toward
//! `Pi` (`Ti*e_r_Pi`). With `S_i = m_i + … + m_n`, the equations (Lagrange's, or Newton's
//! summed along the chain) are `sum_k M_jk phi_k'' = f_j` with
//! `M_jk = S_max(j,k) l_j l_k cos(phi_j - phi_k)` and
//! `f_j = -sum_k S_max(j,k) l_j l_k sin(phi_j - phi_k) phi_k'^2 - S_j g l_j sin(phi_j)`.

// each test crate uses its own subset
#![allow(dead_code)]

/// An n-link pendulum's parameter values.
#[derive(Clone, Debug)]
pub struct NLink {
    pub masses: Vec<f64>,
    pub lengths: Vec<f64>,
    pub g: f64,
}

impl NLink {
    /// `n` links with unequal masses and lengths (`mi = 1 + 0.1 i`, `li = 1 - 0.05 i`).
    pub fn new(n: usize) -> NLink {
        NLink {
            masses: (1..=n).map(|i| 1.0 + 0.1 * i as f64).collect(),
            lengths: (1..=n).map(|i| 1.0 - 0.05 * i as f64).collect(),
            g: 9.81,
        }
    }

    pub fn n(&self) -> usize {
        self.masses.len()
    }

    /// The initial angles (`phii = 0.5 - 0.1 i`, at rest): every link swings.
    pub fn initial_angles(&self) -> Vec<f64> {
        (1..=self.n()).map(|i| 0.5 - 0.1 * i as f64).collect()
    }

    /// The model file: particles `P1..Pn`, coordinates `phi1..phin` (free), parameters
    /// `m1.., l1.., g`, unknowns `T1..Tn`, started at [`NLink::initial_angles`] at rest.
    pub fn model(&self) -> String {
        let n = self.n();
        let mut s = format!(
            "name = \"{n}-link pendulum\"\nsource = \"(6.4)\"\n\n[parameters]\n\
             g = {{ value = {:?}, unit = \"m/s^2\" }}\n",
            self.g
        );
        for i in 1..=n {
            s += &format!(
                "m{i} = {{ value = {:?}, unit = \"kg\" }}\nl{i} = {{ value = {:?}, unit = \"m\" }}\n",
                self.masses[i - 1],
                self.lengths[i - 1]
            );
        }
        s += "\n[unknowns]\n";
        for i in 1..=n {
            s += &format!("T{i} = \"tension of rod {i}\"\n");
        }
        for i in 1..=n {
            let origin = if i > 1 { format!(", origin = \"P{}\"", i - 1) } else { String::new() };
            let mut forces = format!("weight = \"m{i}*g*i\", rod{i} = \"-T{i}*e_r\"");
            if i < n {
                forces += &format!(", rod{} = \"T{}*e_r_P{}\"", i + 1, i + 1, i + 1);
            }
            s += &format!(
                "\n[particles.P{i}]\nmass = \"m{i}\"\ncoordinates = {{ system = \"cylindrical\"{origin}, \
                 names = [\"r{i}\", \"phi{i}\", \"z{i}\"], fixed = {{ r{i} = \"l{i}\", z{i} = \"0\" }} }}\n\
                 forces = {{ {forces} }}\n"
            );
        }
        s += "\n[initial]\n";
        for (i, a) in self.initial_angles().iter().enumerate() {
            s += &format!("phi{} = {a:?}\n\"phi{}'\" = 0.0\n", i + 1, i + 1);
        }
        s
    }

    /// `S_i = m_i + … + m_n` (0-based `i`).
    fn below(&self, i: usize) -> f64 {
        self.masses[i..].iter().sum()
    }

    /// The mass matrix at angles `phi`: `M_jk = S_max(j,k) l_j l_k cos(phi_j - phi_k)`.
    pub fn mass_matrix(&self, phi: &[f64]) -> Vec<Vec<f64>> {
        let n = self.n();
        let l = &self.lengths;
        (0..n)
            .map(|j| (0..n).map(|k| self.below(j.max(k)) * l[j] * l[k] * (phi[j] - phi[k]).cos()).collect())
            .collect()
    }

    /// The forcing at angles `phi` and rates `rate`:
    /// `f_j = -sum_k S_max(j,k) l_j l_k sin(phi_j - phi_k) phi_k'^2 - S_j g l_j sin(phi_j)`.
    pub fn forcing(&self, phi: &[f64], rate: &[f64]) -> Vec<f64> {
        let n = self.n();
        let l = &self.lengths;
        (0..n)
            .map(|j| {
                let coupling: f64 = (0..n)
                    .map(|k| self.below(j.max(k)) * l[j] * l[k] * (phi[j] - phi[k]).sin() * rate[k] * rate[k])
                    .sum();
                -coupling - self.below(j) * self.g * l[j] * phi[j].sin()
            })
            .collect()
    }

    /// The accelerations `phi''` at angles `phi` and rates `rate`: `M phi'' = f` (see the
    /// module's comment) solved by Gaussian elimination with partial pivoting.
    pub fn accelerations(&self, phi: &[f64], rate: &[f64]) -> Vec<f64> {
        let n = self.n();
        let f = self.forcing(phi, rate);
        let mut a: Vec<Vec<f64>> = self
            .mass_matrix(phi)
            .into_iter()
            .zip(f)
            .map(|(mut row, f)| {
                row.push(f);
                row
            })
            .collect();
        for c in 0..n {
            let p = (c..n).max_by(|x, y| a[*x][c].abs().total_cmp(&a[*y][c].abs())).expect("a row");
            a.swap(c, p);
            let pivot = a[c].clone();
            for (r, row) in a.iter_mut().enumerate() {
                if r != c {
                    let f = row[c] / pivot[c];
                    for (x, y) in row.iter_mut().zip(&pivot).skip(c) {
                        *x -= f * y;
                    }
                }
            }
        }
        (0..n).map(|j| a[j][n] / a[j][j]).collect()
    }

    /// The tensions `T1..Tn` at a state with accelerations `acc`: bob i's law along its `e_r`,
    /// `m_i a_i · e_ri = m_i g cos(phi_i) - T_i + T_(i+1) cos(phi_(i+1) - phi_i)` with
    /// `a_i · e_ri = sum_(j<=i) l_j (phi_j'' sin(phi_i - phi_j) - phi_j'^2 cos(phi_i - phi_j))`,
    /// from the last bob back.
    pub fn tensions(&self, phi: &[f64], rate: &[f64], acc: &[f64]) -> Vec<f64> {
        let n = self.n();
        let l = &self.lengths;
        let mut t = vec![0.0; n + 1];
        for i in (0..n).rev() {
            let along: f64 = (0..=i)
                .map(|j| {
                    l[j] * (acc[j] * (phi[i] - phi[j]).sin() - rate[j] * rate[j] * (phi[i] - phi[j]).cos())
                })
                .sum();
            let next = if i + 1 < n { t[i + 1] * (phi[i + 1] - phi[i]).cos() } else { 0.0 };
            t[i] = self.masses[i] * (self.g * phi[i].cos() - along) + next;
        }
        t.truncate(n);
        t
    }

    /// The energy `sum_i m_i (|v_i|^2/2 - g x_i)`, `x_i = sum_(j<=i) l_j cos(phi_j)` (down).
    pub fn energy(&self, phi: &[f64], rate: &[f64]) -> f64 {
        let (mut x, mut vx, mut vy, mut e) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..self.n() {
            let l = self.lengths[i];
            x += l * phi[i].cos();
            vx -= l * rate[i] * phi[i].sin();
            vy += l * rate[i] * phi[i].cos();
            e += self.masses[i] * (0.5 * (vx * vx + vy * vy) - self.g * x);
        }
        e
    }
}
