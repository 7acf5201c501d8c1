//! The work of deriving the n-link pendulum's mass-matrix form (issue 13, the goals of its
//! benchmarks: n = 8 at least 300x faster than SymPy's `kanes_equations`, n = 16 under 50 ms;
//! crates/motus-mechanics/src/mass_matrix.rs), counted, not timed, with counts that are the
//! same on every machine: the simplifications run (`motus::simplify::simplifications`: the
//! simplifier is most of a large derivation) and the term operations of the normal form's
//! polynomial arithmetic (`motus::expr::normal::term_work`). A change that redoes work (a
//! value simplified twice, the symmetric half of `M` simplified again, a step quadratic in
//! the size of an entry) shows up here as a larger count.

#[path = "common/n_link.rs"]
mod n_link;

use motus::expr::normal::term_work;
use motus::mechanics::{MassMatrixForm, derive_mass_matrix};
use motus::model::parse_model;
use motus::simplify::simplifications;
use n_link::NLink;

/// The mass-matrix form of the n-link pendulum, the simplifications and the term operations
/// it took.
fn derive_counted(n: usize) -> (MassMatrixForm, u64, u64) {
    let model =
        parse_model(&format!("n{n}.toml"), &NLink::new(n).model()).expect("the generated model reads");
    let (calls, work) = (simplifications(), term_work());
    let form = derive_mass_matrix(&model.problem).unwrap_or_else(|e| panic!("n = {n}: {e}"));
    (form, simplifications() - calls, term_work() - work)
}

/// The pieces the simplifier sees for the n-link pendulum (crates/motus-mechanics/src/mass_matrix/tree.rs:
/// per-particle pieces, never a whole row): one per distinct entry of the symmetric `M` (its
/// upper triangle, n (n + 1) / 2 entries: `l_j l_k cos(phi_j - phi_k)`, times `S_max(j,k)`);
/// for each `f_j`, the gravity on the links below j and one piece `w_j . a~_k` per other link
/// k (`e_phi_j . a~_j` at `q'' = 0` is zero): n pieces; for each `T_j`, the gravity along
/// `e_r_j` and one piece per link, its own included (`-l_j phi_j'^2`): n + 1 pieces. The
/// rows of the `z_j` (fixed, along `k`: nothing moves or pushes along it) have none.
fn expected_simplifications(n: usize) -> u64 {
    (n * (n + 1) / 2 + n * n + n * (n + 1)) as u64
}

/// One simplification per distinct piece: simplifying every entry of `M` (as before the memo
/// of mass_matrix.rs) would add the n (n - 1) / 2 entries below the diagonal (28 at n = 8).
/// (A piece that is a flat monomial is its own factored form, checked against the factoring
/// in debug builds only, mass_matrix/kernels.rs: the count is a debug build's.)
#[test]
#[cfg_attr(not(debug_assertions), ignore = "counts the debug builds' checks of the flat monomials")]
fn the_8_link_pendulum_simplifies_each_distinct_piece_once() {
    let n = 8;
    let (form, calls, _) = derive_counted(n);
    assert_eq!(form.mass_matrix.len(), n);
    // M is symmetric, entry by entry (the memo returns one simplified form for both)
    for j in 0..n {
        for k in 0..n {
            assert_eq!(form.mass_matrix[j][k], form.mass_matrix[k][j], "M_{j}{k}");
        }
    }
    assert_eq!(calls, expected_simplifications(n), "n = {n}: simplifications");
}

/// Measured at 8 links: 10,380 term operations in a debug build (load-independent; 26,586
/// before the pieces were built on turned bases, mass_matrix/turning.rs; 121,122 when whole
/// rows were projected and grouped by kernel). The count includes the debug builds' checks
/// of every turned piece against the dot product on `i, j, k` (mass_matrix/tree.rs), which
/// release builds skip. The budget leaves 25 % for changes of the normal form that keep the
/// complexity.
const WORK_8: u64 = 10_380;

#[test]
#[cfg_attr(not(debug_assertions), ignore = "the budget is a debug build's, its checks included")]
fn the_8_link_pendulum_derives_within_its_work_budget() {
    let (_, _, work) = derive_counted(8);
    assert!(work > WORK_8 / 2, "the count runs: {work}");
    assert!(work <= WORK_8 + WORK_8 / 4, "n = 8: {work} term operations, budget {WORK_8} + 25 %");
}

/// From 8 to 16 links the form grows as n^3 (tests/mass_matrix_n_link.rs: 8x in size); the
/// work at most as n^4 (16x): a step quadratic in the size of an entry would be more.
#[test]
#[cfg_attr(not(debug_assertions), ignore = "counts the debug builds' checks of the flat monomials")]
fn the_work_grows_at_most_as_n_to_the_4_from_8_to_16_links() {
    let (_, c8, w8) = derive_counted(8);
    let (_, c16, w16) = derive_counted(16);
    assert!(w16 <= 16 * w8, "8 to 16 links: {w8} to {w16} term operations");
    assert_eq!(c16, expected_simplifications(16), "n = 16: simplifications");
    assert!(c8 < c16);
}
