//! Small dense linear algebra on stack 6×6 matrices for the solvers: masked Gram matrices,
//! eigenvalue-based conditioning, a cheap near-singularity test and an `LDLᵀ` Cholesky solve.

use nalgebra::{Matrix6, Matrix6xX, Vector6};

/// Multiplies the Jacobian's rows by the mask weights, in place.
#[inline]
pub(crate) fn mask_rows(jac: &mut Matrix6xX<f64>, w: &[f64; 6]) {
    for mut col in jac.column_iter_mut() {
        for r in 0..6 {
            col[r] *= w[r];
        }
    }
}

/// `J_w J_wᵀ` (6×6) of the masked rows.
pub(crate) fn masked_gram(jac: &Matrix6xX<f64>, w: &[f64; 6]) -> Matrix6<f64> {
    let mut g = Matrix6::zeros();
    for col in jac.column_iter() {
        for r in 0..6 {
            let cr = col[r] * w[r];
            if cr == 0.0 {
                continue;
            }
            for s in 0..=r {
                g[(r, s)] += cr * col[s] * w[s];
            }
        }
    }
    for r in 0..6 {
        for s in 0..r {
            g[(s, r)] = g[(r, s)];
        }
    }
    g
}

/// Eigenvalues of a symmetric 6×6 matrix, largest first (allocation-free).
pub(crate) fn sorted_eigenvalues(g: &Matrix6<f64>) -> [f64; 6] {
    if !g.iter().all(|v| v.is_finite()) {
        return [0.0; 6];
    }
    let ev = g.symmetric_eigenvalues();
    let mut out = [0.0; 6];
    for (o, v) in out.iter_mut().zip(ev.iter()) {
        *o = *v;
    }
    out.sort_by(|a, b| b.total_cmp(a));
    out
}

/// σ_r/σ₁ from the Gram matrix `J Jᵀ`, r = `rank` (1 when rank is 0).
pub(crate) fn inverse_condition_from_gram(g: &Matrix6<f64>, rank: usize) -> f64 {
    if rank == 0 {
        return 1.0;
    }
    let ev = sorted_eigenvalues(g);
    let l1 = ev[0];
    if !(l1 > 0.0) {
        return 0.0;
    }
    let lr = ev[rank.min(6) - 1].max(0.0);
    (lr / l1).sqrt()
}

/// Whether σ_r/σ₁ < `threshold` for the masked rows of `jac`, r = `rank`: allocation-free and
/// cheaper than eigenvalues in the usual full-rank case (a power iteration for λ₁ of the compact
/// Gram matrix, then a Cholesky of `G − threshold²·λ₁·I`, which exists iff λ_min exceeds it).
pub(crate) fn near_singular(
    jac: &Matrix6xX<f64>,
    w: &[f64; 6],
    rank: usize,
    threshold: f64,
) -> bool {
    if rank == 0 {
        return false;
    }
    let n = jac.ncols();
    let mut rows = [0usize; 6];
    let mut k = 0;
    for (r, _) in w.iter().enumerate().filter(|(_, &wr)| wr != 0.0) {
        rows[k] = r;
        k += 1;
    }
    let m = n.min(k);
    if rank < m {
        // Structurally rank-deficient rows: the eigenvalues tell which directions are missing.
        return inverse_condition_from_gram(&masked_gram(jac, w), rank) < threshold;
    }
    let mut g = Matrix6::zeros();
    if n <= k {
        for i in 0..n {
            for j in 0..=i {
                let v = jac.column(i).dot(&jac.column(j));
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
        }
    } else {
        for a in 0..k {
            for b in 0..=a {
                let v = jac.row(rows[a]).dot(&jac.row(rows[b]));
                g[(a, b)] = v;
                g[(b, a)] = v;
            }
        }
    }
    if !g.iter().all(|v| v.is_finite()) {
        return true;
    }
    // λ₁ by power iteration (the Rayleigh quotient converges fast and never overshoots).
    let mut v = Vector6::zeros();
    for i in 0..m {
        v[i] = 1.0 + 0.1 * i as f64;
    }
    let mut l1 = 0.0;
    for _ in 0..12 {
        let gv = g * v;
        let nv = v.norm_squared();
        if !(nv > 0.0) {
            break;
        }
        l1 = v.dot(&gv) / nv;
        let ngv = gv.norm();
        if !(ngv > 0.0) {
            break;
        }
        v = gv / ngv;
    }
    if !(l1 > 0.0) {
        return true;
    }
    let tau = threshold * threshold * l1;
    for i in 0..m {
        g[(i, i)] -= tau;
    }
    let mut b = Vector6::zeros();
    !cholesky_solve(&mut g, &mut b, m)
}

/// Number of eigenvalues above a relative threshold (σ ratio 1e-5).
pub(crate) fn numerical_rank(g: &Matrix6<f64>) -> usize {
    let ev = sorted_eigenvalues(g);
    if !(ev[0] > 0.0) {
        return 0;
    }
    ev.iter().filter(|&&l| l > 1e-10 * ev[0]).count()
}

/// Solves `A x = b` in place for the leading `m`×`m` block of a symmetric positive-definite
/// `A` (lower triangle read; overwritten by its Cholesky factor). `false` if not SPD.
#[inline]
pub(crate) fn cholesky_solve(a: &mut Matrix6<f64>, b: &mut Vector6<f64>, m: usize) -> bool {
    match m {
        0 => true,
        1 => cholesky_fixed::<1>(a, b),
        2 => cholesky_fixed::<2>(a, b),
        3 => cholesky_fixed::<3>(a, b),
        4 => cholesky_fixed::<4>(a, b),
        5 => cholesky_fixed::<5>(a, b),
        _ => cholesky_fixed::<6>(a, b),
    }
}

/// [`cholesky_solve`] for a compile-time size, as `L D Lᵀ` (no square roots, one division per
/// column); column-major storage, `a[j*6 + i]` = A(i, j).
#[inline]
fn cholesky_fixed<const M: usize>(a: &mut Matrix6<f64>, b: &mut Vector6<f64>) -> bool {
    let a = a.as_mut_slice();
    let b = b.as_mut_slice();
    let mut d = [0.0f64; M];
    let mut inv_d = [0.0f64; M];
    for j in 0..M {
        // L(j,k)·D(k) for k < j, reused along the column.
        let mut ld = [0.0f64; M];
        let mut dj = a[j * 6 + j];
        for k in 0..j {
            ld[k] = a[k * 6 + j] * d[k];
            dj -= ld[k] * a[k * 6 + j];
        }
        if !(dj > 0.0 && dj.is_finite()) {
            return false;
        }
        d[j] = dj;
        let inv = 1.0 / dj;
        inv_d[j] = inv;
        for i in j + 1..M {
            let mut s = a[j * 6 + i];
            for k in 0..j {
                s -= a[k * 6 + i] * ld[k];
            }
            a[j * 6 + i] = s * inv;
        }
    }
    // L y = b, then x = D⁻¹ y, then Lᵀ x = …
    for i in 0..M {
        let mut s = b[i];
        for k in 0..i {
            s -= a[k * 6 + i] * b[k];
        }
        b[i] = s;
    }
    for i in (0..M).rev() {
        let mut s = b[i] * inv_d[i];
        for k in i + 1..M {
            s -= a[i * 6 + k] * b[k];
        }
        b[i] = s;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn ldlt_solves_spd_systems_of_every_size_and_rejects_others() {
        let mut rng = SplitMix64::new(9);
        for m in 1..=6 {
            let mut j = Matrix6::zeros();
            for v in j.iter_mut() {
                *v = rng.uniform(-1.0, 1.0);
            }
            let mut a = j * j.transpose() + Matrix6::identity() * 0.1;
            for r in m..6 {
                for c in 0..6 {
                    a[(r, c)] = 0.0;
                    a[(c, r)] = 0.0;
                }
            }
            let x = Vector6::from_fn(|i, _| if i < m { rng.uniform(-2.0, 2.0) } else { 0.0 });
            let mut b = a * x;
            let mut f = a;
            assert!(cholesky_solve(&mut f, &mut b, m));
            assert!((b - x).norm() < 1e-10, "m = {m}");
        }
        let mut neg = Matrix6::identity();
        neg[(2, 2)] = -1.0;
        assert!(!cholesky_solve(&mut neg, &mut Vector6::zeros(), 6));
        let mut nan = Matrix6::identity() * f64::NAN;
        assert!(!cholesky_solve(&mut nan, &mut Vector6::zeros(), 3));
    }

    #[test]
    fn near_singular_agrees_with_eigenvalues() {
        let mut rng = SplitMix64::new(4);
        let w = [1.0; 6];
        for n in [3usize, 6, 7] {
            for _ in 0..200 {
                let mut jac = Matrix6xX::zeros(n);
                for v in jac.iter_mut() {
                    *v = rng.uniform(-1.0, 1.0);
                }
                // Squash one direction by a random factor around the threshold.
                let s = 10f64.powf(rng.uniform(-5.0, -1.0));
                for c in 0..n {
                    jac[(0, c)] *= s;
                }
                let rank = n.min(6);
                let ic = if n < 6 {
                    // Compact n×n Gram: σ_n/σ₁ of the n columns.
                    let g = jac.transpose() * &jac;
                    let mut full = Matrix6::zeros();
                    full.view_mut((0, 0), (n, n)).copy_from(&g);
                    inverse_condition_from_gram(&full, rank)
                } else {
                    inverse_condition_from_gram(&masked_gram(&jac, &w), rank)
                };
                let fast = near_singular(&jac, &w, rank, 1e-2);
                if (ic - 1e-2).abs() > 1e-4 {
                    assert_eq!(fast, ic < 1e-2, "n = {n}, ic = {ic}");
                }
            }
        }
    }
}
