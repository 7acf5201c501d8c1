//! The coefficients of the explicit pairs: Dormand & Prince's 8(5,3) pair with its order-7
//! continuous extension (DOP853), and their 5(4) pair with Shampine's order-4 continuous
//! extension (DOPRI5).
//!
//! The values are those published with Hairer's codes `dop853.f` and `dopri5.f` (E. Hairer,
//! S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., Springer
//! 1993, Sections II.5, II.6 and II.10), rounded to the nearest `f64`; SciPy's `DOP853` and
//! `RK45` use the same ones. `tests` below checks the order conditions they must satisfy, so a
//! mistyped digit fails a test rather than costing accuracy silently.
//!
//! Stages are numbered from 0 here: stage 0 is `f(t, y)`, stage `s` (the number of stages) is
//! `f(t + h, y_new)` (the first stage of the next step), and the stages after it are the extra
//! evaluations of the dense output.

/// The nonzero coefficients of a linear combination of stages: `(stage, coefficient)`.
pub(crate) type Row = &'static [(usize, f64)];

/// How a pair estimates the local error of a step.
#[derive(Debug)]
pub(crate) enum ErrorEstimate {
    /// Hairer's DOP853 estimate: `‖e5‖² / sqrt(‖e5‖² + 0.01 ‖e3‖²)`, from the differences with
    /// an order-5 and an order-3 embedded solution (they do not use stage `s`).
    Dop853 { e5: Row, e3: Row },
    /// The difference with the embedded solution (DOPRI5's uses stage `s`).
    Single { e: Row },
}

/// An explicit Runge–Kutta pair with its dense output.
#[derive(Debug)]
pub(crate) struct Pair {
    /// Stages of a step, the derivative at its start included, `f(t + h, y_new)` excluded.
    pub(crate) stages: usize,
    /// Nodes of the stages `0..stages`.
    pub(crate) c: &'static [f64],
    /// Row `i`: the coefficients `a_ij` of stage `i` (`j < i`); row 0 is empty.
    pub(crate) a: &'static [Row],
    /// Weights of the solution.
    pub(crate) b: Row,
    pub(crate) error: ErrorEstimate,
    /// Order of the error estimate: the step-size controller's exponent is `-1 / (order + 1)`,
    /// and SciPy's initial step estimate takes it as the order.
    pub(crate) error_order: i32,
    /// Nodes and coefficients of the extra stages `stages + 1..` of the dense output, over all
    /// the stages before each.
    pub(crate) extra_c: &'static [f64],
    pub(crate) extra_a: &'static [Row],
    /// The dense output's coefficients after the three Hermite ones (see `explicit.rs`): row `r`
    /// gives `F[3 + r] = h Σ d_rj k_j`.
    pub(crate) dense: &'static [Row],
    /// Hairer's stiffness test: `h λ` beyond this bound (the stability boundary on the negative
    /// real axis) counts as stiff.
    pub(crate) stiffness_bound: f64,
}

impl Pair {
    /// Every stage a step with dense output evaluates: the step's, the first of the next, and
    /// the extra ones.
    pub(crate) fn all_stages(&self) -> usize {
        self.stages + 1 + self.extra_c.len()
    }
}

pub(crate) const DOP853: Pair = Pair {
    stages: 12,
    c: &[
        0.0,
        0.05260015195876773,
        0.0789002279381516,
        0.1183503419072274,
        0.2816496580927726,
        0.3333333333333333,
        0.25,
        0.3076923076923077,
        0.6512820512820513,
        0.6,
        0.8571428571428571,
        1.0,
    ],
    a: &[
        &[],
        &[(0, 0.05260015195876773)],
        &[(0, 0.0197250569845379), (1, 0.0591751709536137)],
        &[(0, 0.02958758547680685), (2, 0.08876275643042054)],
        &[(0, 0.2413651341592667), (2, -0.8845494793282861), (3, 0.924834003261792)],
        &[(0, 0.037037037037037035), (3, 0.17082860872947386), (4, 0.12546768756682242)],
        &[(0, 0.037109375), (3, 0.17025221101954405), (4, 0.06021653898045596), (5, -0.017578125)],
        &[
            (0, 0.03709200011850479),
            (3, 0.17038392571223998),
            (4, 0.10726203044637328),
            (5, -0.015319437748624402),
            (6, 0.008273789163814023),
        ],
        &[
            (0, 0.6241109587160757),
            (3, -3.3608926294469414),
            (4, -0.868219346841726),
            (5, 27.59209969944671),
            (6, 20.154067550477894),
            (7, -43.48988418106996),
        ],
        &[
            (0, 0.47766253643826434),
            (3, -2.4881146199716677),
            (4, -0.590290826836843),
            (5, 21.230051448181193),
            (6, 15.279233632882423),
            (7, -33.28821096898486),
            (8, -0.020331201708508627),
        ],
        &[
            (0, -0.9371424300859873),
            (3, 5.186372428844064),
            (4, 1.0914373489967295),
            (5, -8.149787010746927),
            (6, -18.52006565999696),
            (7, 22.739487099350505),
            (8, 2.4936055526796523),
            (9, -3.0467644718982196),
        ],
        &[
            (0, 2.273310147516538),
            (3, -10.53449546673725),
            (4, -2.0008720582248625),
            (5, -17.9589318631188),
            (6, 27.94888452941996),
            (7, -2.8589982771350235),
            (8, -8.87285693353063),
            (9, 12.360567175794303),
            (10, 0.6433927460157636),
        ],
    ],
    b: DOP853_B,
    error: ErrorEstimate::Dop853 {
        e5: &[
            (0, 0.01312004499419488),
            (5, -1.2251564463762044),
            (6, -0.4957589496572502),
            (7, 1.6643771824549864),
            (8, -0.35032884874997366),
            (9, 0.3341791187130175),
            (10, 0.08192320648511571),
            (11, -0.022355307863886294),
        ],
        // b minus Hairer's bhh (bhh1 = 0.2440944881889764 on stage 0, bhh2 = 0.7338466882816119
        // on stage 8, bhh3 = 0.022058823529411766 on stage 11).
        e3: &[
            (0, DOP853_B[0].1 - 0.2440944881889764),
            (5, DOP853_B[1].1),
            (6, DOP853_B[2].1),
            (7, DOP853_B[3].1),
            (8, DOP853_B[4].1 - 0.7338466882816119),
            (9, DOP853_B[5].1),
            (10, DOP853_B[6].1),
            (11, DOP853_B[7].1 - 0.022058823529411766),
        ],
    },
    error_order: 7,
    extra_c: &[0.1, 0.2, 0.7777777777777778],
    extra_a: &[
        &[
            (0, 0.056167502283047954),
            (6, 0.25350021021662483),
            (7, -0.2462390374708025),
            (8, -0.12419142326381637),
            (9, 0.15329179827876568),
            (10, 0.00820105229563469),
            (11, 0.007567897660545699),
            (12, -0.008298),
        ],
        &[
            (0, 0.03183464816350214),
            (5, 0.028300909672366776),
            (6, 0.053541988307438566),
            (7, -0.05492374857139099),
            (10, -0.00010834732869724932),
            (11, 0.0003825710908356584),
            (12, -0.00034046500868740456),
            (13, 0.1413124436746325),
        ],
        &[
            (0, -0.42889630158379194),
            (5, -4.697621415361164),
            (6, 7.683421196062599),
            (7, 4.06898981839711),
            (8, 0.3567271874552811),
            (12, -0.0013990241651590145),
            (13, 2.9475147891527724),
            (14, -9.15095847217987),
        ],
    ],
    dense: &[
        &[
            (0, -8.428938276109013),
            (5, 0.5667149535193777),
            (6, -3.0689499459498917),
            (7, 2.38466765651207),
            (8, 2.117034582445028),
            (9, -0.871391583777973),
            (10, 2.2404374302607883),
            (11, 0.6315787787694688),
            (12, -0.08899033645133331),
            (13, 18.148505520854727),
            (14, -9.194632392478356),
            (15, -4.436036387594894),
        ],
        &[
            (0, 10.427508642579134),
            (5, 242.28349177525817),
            (6, 165.20045171727028),
            (7, -374.5467547226902),
            (8, -22.113666853125306),
            (9, 7.733432668472264),
            (10, -30.674084731089398),
            (11, -9.332130526430229),
            (12, 15.697238121770845),
            (13, -31.139403219565178),
            (14, -9.35292435884448),
            (15, 35.81684148639408),
        ],
        &[
            (0, 19.985053242002433),
            (5, -387.0373087493518),
            (6, -189.17813819516758),
            (7, 527.8081592054236),
            (8, -11.57390253995963),
            (9, 6.8812326946963),
            (10, -1.0006050966910838),
            (11, 0.7777137798053443),
            (12, -2.778205752353508),
            (13, -60.19669523126412),
            (14, 84.32040550667716),
            (15, 11.99229113618279),
        ],
        &[
            (0, -25.69393346270375),
            (5, -154.18974869023643),
            (6, -231.5293791760455),
            (7, 357.6391179106141),
            (8, 93.40532418362432),
            (9, -37.45832313645163),
            (10, 104.0996495089623),
            (11, 29.8402934266605),
            (12, -43.53345659001114),
            (13, 96.32455395918828),
            (14, -39.17726167561544),
            (15, -149.72683625798564),
        ],
    ],
    stiffness_bound: 6.1,
};

/// DOP853's weights (b1, b6 … b12; b2 … b5 are zero), also the coefficients of stage 12 (the
/// first of the next step) in the extra stages.
const DOP853_B: Row = &[
    (0, 0.054293734116568765),
    (5, 4.450312892752409),
    (6, 1.8915178993145003),
    (7, -5.801203960010585),
    (8, 0.3111643669578199),
    (9, -0.1521609496625161),
    (10, 0.20136540080403034),
    (11, 0.04471061572777259),
];

pub(crate) const DOPRI5: Pair = Pair {
    stages: 6,
    c: &[0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0],
    a: &[
        &[],
        &[(0, 1.0 / 5.0)],
        &[(0, 3.0 / 40.0), (1, 9.0 / 40.0)],
        &[(0, 44.0 / 45.0), (1, -56.0 / 15.0), (2, 32.0 / 9.0)],
        &[(0, 19372.0 / 6561.0), (1, -25360.0 / 2187.0), (2, 64448.0 / 6561.0), (3, -212.0 / 729.0)],
        &[
            (0, 9017.0 / 3168.0),
            (1, -355.0 / 33.0),
            (2, 46732.0 / 5247.0),
            (3, 49.0 / 176.0),
            (4, -5103.0 / 18656.0),
        ],
    ],
    b: &[(0, 35.0 / 384.0), (2, 500.0 / 1113.0), (3, 125.0 / 192.0), (4, -2187.0 / 6784.0), (5, 11.0 / 84.0)],
    // b minus the order-4 weights (5179/57600, 0, 7571/16695, 393/640, -92097/339200,
    // 187/2100, 1/40).
    error: ErrorEstimate::Single {
        e: &[
            (0, 71.0 / 57600.0),
            (2, -71.0 / 16695.0),
            (3, 71.0 / 1920.0),
            (4, -17253.0 / 339200.0),
            (5, 22.0 / 525.0),
            (6, -1.0 / 40.0),
        ],
    },
    error_order: 4,
    extra_c: &[],
    extra_a: &[],
    dense: &[&[
        (0, -12715105075.0 / 11282082432.0),
        (2, 87487479700.0 / 32700410799.0),
        (3, -10690763975.0 / 1880347072.0),
        (4, 701980252875.0 / 199316789632.0),
        (5, -1453857185.0 / 822651844.0),
        (6, 69997945.0 / 29380423.0),
    ]],
    stiffness_bound: 3.25,
};

#[cfg(test)]
mod tests {
    //! Order conditions. A tableau with a wrong digit in one coefficient fails one of these
    //! by far more than rounding.

    use super::*;

    fn dense_row(row: Row, n: usize) -> Vec<f64> {
        let mut v = vec![0.0; n];
        for &(j, a) in row {
            assert!(j < n, "stage {j} out of range");
            v[j] += a;
        }
        v
    }

    /// The full Butcher matrix of a pair, its extra stages included: rows `0..=stages` are the
    /// step's stages and stage `s` (whose row is `b`), the rest the extra stages.
    fn matrix(p: &Pair) -> (Vec<f64>, Vec<Vec<f64>>) {
        let n = p.all_stages();
        let mut c: Vec<f64> = p.c.to_vec();
        c.push(1.0);
        c.extend_from_slice(p.extra_c);
        let mut a: Vec<Vec<f64>> = p.a.iter().map(|r| dense_row(r, n)).collect();
        a.push(dense_row(p.b, n));
        a.extend(p.extra_a.iter().map(|r| dense_row(r, n)));
        for (i, row) in a.iter().enumerate() {
            assert!(row[i..].iter().all(|&x| x == 0.0), "stage {i} is explicit");
        }
        (c, a)
    }

    /// `Σ_j a_ij = c_i` for every stage: the stages are consistent with their times.
    fn check_row_sums(p: &Pair) {
        let (c, a) = matrix(p);
        for (i, (ci, row)) in c.iter().zip(&a).enumerate() {
            let sum: f64 = row.iter().sum();
            assert!((sum - ci).abs() < 1e-14, "stage {i}: row sum {sum} != c = {ci}");
        }
    }

    /// `Σ b_i c_i^(k-1) = 1/k` for `k = 1..=order` (the quadrature conditions), and
    /// `Σ b_i a_ij c_j^(k-2) = 1/(k(k-1))` (the next family), for the weights `b`.
    fn check_quadrature(p: &Pair, b: &[f64], order: i32, what: &str) {
        let (c, a) = matrix(p);
        for k in 1..=order {
            let sum: f64 = b.iter().zip(&c).map(|(bi, ci)| bi * ci.powi(k - 1)).sum();
            assert!((sum - 1.0 / k as f64).abs() < 1e-13, "{what}: Σ b c^{} = {sum}", k - 1);
        }
        for k in 2..=order {
            let sum: f64 = (0..b.len())
                .map(|i| b[i] * (0..a[i].len()).map(|j| a[i][j] * c[j].powi(k - 2)).sum::<f64>())
                .sum();
            let expected = 1.0 / (k * (k - 1)) as f64;
            assert!((sum - expected).abs() < 1e-13, "{what}: Σ b a c^{} = {sum} != {expected}", k - 2);
        }
    }

    #[test]
    fn dop853_satisfies_its_order_conditions() {
        let p = &DOP853;
        check_row_sums(p);
        let n = p.all_stages();
        let b = dense_row(p.b, n);
        check_quadrature(p, &b, 8, "b");
        // The embedded solutions b - e5 (order 5) and b - e3 (order 3).
        let ErrorEstimate::Dop853 { e5, e3 } = &p.error else { panic!() };
        let sub = |e: Row| b.iter().zip(dense_row(e, n)).map(|(x, y)| x - y).collect::<Vec<_>>();
        check_quadrature(p, &sub(e5), 5, "b - e5");
        check_quadrature(p, &sub(e3), 3, "b - e3");
        // … and no better: the estimates are not zero.
        let (c, _) = matrix(p);
        let moment = |w: &[f64], k: i32| w.iter().zip(&c).map(|(x, ci)| x * ci.powi(k)).sum::<f64>();
        assert!((moment(&sub(e5), 5) - 1.0 / 6.0).abs() > 1e-6);
        assert!((moment(&sub(e3), 3) - 1.0 / 4.0).abs() > 1e-6);
    }

    #[test]
    fn dopri5_satisfies_its_order_conditions() {
        let p = &DOPRI5;
        check_row_sums(p);
        let n = p.all_stages();
        let b = dense_row(p.b, n);
        check_quadrature(p, &b, 5, "b");
        let ErrorEstimate::Single { e } = &p.error else { panic!() };
        let bhat: Vec<f64> = b.iter().zip(dense_row(e, n)).map(|(x, y)| x - y).collect();
        check_quadrature(p, &bhat, 4, "b - e");
    }

    /// The dense output `y0 + h Σ b_i(s) k_i` has weights `b_i(s)` that must satisfy the
    /// quadrature conditions `Σ b_i(s) c_i^(k-1) = s^k / k` up to its order, for every `s`.
    /// (Evaluated as the stepper evaluates it, on the stages as unit vectors.)
    #[test]
    fn dense_outputs_satisfy_their_order_conditions() {
        for (p, order) in [(&DOP853, 7), (&DOPRI5, 4)] {
            let n = p.all_stages();
            let (c, _) = matrix(p);
            let b = dense_row(p.b, n);
            for s in [0.13, 0.5, 0.71, 1.0] {
                let mut weights = vec![0.0; n];
                for (i, w) in weights.iter_mut().enumerate() {
                    // the stage k_i = e_i with h = 1: ydiff = b_i, f0 = δ_i0, f1 = δ_is
                    let ydiff = b[i];
                    let f0 = if i == 0 { 1.0 } else { 0.0 };
                    let f1 = if i == p.stages { 1.0 } else { 0.0 };
                    let mut f = vec![ydiff, f0 - ydiff];
                    f.push(ydiff - f1 - f[1]);
                    f.extend(p.dense.iter().map(|r| dense_row(r, n)[i]));
                    *w = crate::explicit::dense_increment(&f, s);
                }
                for k in 1..=order {
                    let sum: f64 = weights.iter().zip(&c).map(|(w, ci)| w * ci.powi(k - 1)).sum();
                    let expected = s.powi(k) / k as f64;
                    assert!(
                        (sum - expected).abs() < 1e-12,
                        "order {order}, s = {s}: Σ b(s) c^{} = {sum} != {expected}",
                        k - 1
                    );
                }
            }
        }
    }
}
