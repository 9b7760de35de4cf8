//! Eigenvalues of a Jacobian (with faer), sorted deterministically, and
//! the classification of an equilibrium from them.
//!
//! # Method
//! Eigenvalues by faer's real Schur decomposition (Francis double-shift QR).
//! Complex-conjugate pairs are made exactly conjugate (their tiny rounding
//! asymmetry removed), then sorted by real part, then imaginary part, so
//! printed and snapshotted lists are stable.
//!
//! Classification (Strogatz, *Nonlinear Dynamics and Chaos*, §6.3; Kuznetsov,
//! *Elements of Applied Bifurcation Theory*, §2.1), with `tol` the
//! threshold below which a real part counts as zero:
//!
//! | condition | kind |
//! |---|---|
//! | some `|λ| ≤ tol` | `singular` (zero eigenvalue: singular Jacobian) |
//! | some `|Re λ| ≤ tol` | `centre-like` (non-hyperbolic) |
//! | all `Re λ < 0`, all real | `stable node` |
//! | all `Re λ < 0`, some complex | `stable focus` |
//! | all `Re λ > 0` | `unstable node` / `unstable focus` |
//! | mixed signs, all real | `saddle` |
//! | mixed signs, some complex | `saddle-focus` |
//!
//! The *index* is the number of eigenvalues with `Re λ > tol` (the
//! dimension of the unstable manifold).

use faer::Mat;

/// A complex number `re + i·im` (kept independent of faer's types).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + i·im`.
    pub fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// Modulus.
    pub fn abs(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

impl std::fmt::Display for Complex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.im == 0.0 {
            write!(f, "{}", self.re)
        } else if self.im > 0.0 {
            write!(f, "{} + {}i", self.re, self.im)
        } else {
            write!(f, "{} - {}i", self.re, -self.im)
        }
    }
}

/// Why eigenvalues could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum EigenError {
    /// The matrix has a NaN or infinite entry at `(row, col)`.
    NonFinite {
        /// Row.
        row: usize,
        /// Column.
        col: usize,
    },
    /// The QR iteration did not converge.
    NoConvergence,
}

impl std::fmt::Display for EigenError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EigenError::NonFinite { row, col } => {
                write!(f, "Jacobian entry ({row}, {col}) is not finite")
            }
            EigenError::NoConvergence => write!(f, "eigenvalue iteration did not converge"),
        }
    }
}

impl std::error::Error for EigenError {}

/// Eigenvalues of the `N × N` matrix `a` (row-major), conjugate pairs made
/// exact, sorted by `(re, im)`.
///
/// # Errors
/// [`EigenError::NonFinite`] naming the first non-finite entry;
/// [`EigenError::NoConvergence`] if faer's iteration fails.
pub fn eigenvalues<const N: usize>(a: &[[f64; N]; N]) -> Result<Vec<Complex>, EigenError> {
    for (row, r) in a.iter().enumerate() {
        if let Some(col) = r.iter().position(|v| !v.is_finite()) {
            return Err(EigenError::NonFinite { row, col });
        }
    }
    let m = Mat::<f64>::from_fn(N, N, |i, j| a[i][j]);
    let raw = m.eigenvalues().map_err(|_| EigenError::NoConvergence)?;
    let mut ev: Vec<Complex> = raw.iter().map(|z| Complex::new(z.re, z.im)).collect();
    symmetrise_pairs(&mut ev);
    ev.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(ev)
}

/// Sort multipliers by decreasing modulus, ties (equal moduli, as in a
/// conjugate pair) by increasing argument in `(−π, π]`: the order of every
/// list of Floquet multipliers.
pub(crate) fn sort_by_modulus(ev: &mut [Complex]) {
    ev.sort_by(|a, b| {
        b.abs()
            .total_cmp(&a.abs())
            .then(a.im.atan2(a.re).total_cmp(&b.im.atan2(b.re)))
    });
}

/// Give each complex eigenvalue and its partner identical real parts and
/// opposite imaginary parts (the mean of the two), so sorting is stable.
fn symmetrise_pairs(ev: &mut [Complex]) {
    let scale = ev.iter().map(Complex::abs).fold(1.0, f64::max);
    let mut used = vec![false; ev.len()];
    for i in 0..ev.len() {
        if used[i] || ev[i].im == 0.0 {
            continue;
        }
        let partner = (0..ev.len())
            .filter(|&j| j != i && !used[j] && ev[j].im * ev[i].im < 0.0)
            .min_by(|&j, &k| {
                let d = |m: usize| (ev[m].re - ev[i].re).abs() + (ev[m].im + ev[i].im).abs();
                d(j).total_cmp(&d(k))
            });
        if let Some(j) = partner {
            let close = (ev[j].re - ev[i].re).abs() + (ev[j].im + ev[i].im).abs() <= 1e-10 * scale;
            if close {
                let re = 0.5 * (ev[i].re + ev[j].re);
                let im = 0.5 * (ev[i].im.abs() + ev[j].im.abs());
                ev[i] = Complex::new(re, im.copysign(ev[i].im));
                ev[j] = Complex::new(re, im.copysign(ev[j].im));
                used[i] = true;
                used[j] = true;
            }
        }
    }
}

/// The kind of an equilibrium, from its eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// All eigenvalues real and negative.
    StableNode,
    /// All real parts negative, some eigenvalues complex.
    StableFocus,
    /// All eigenvalues real and positive.
    UnstableNode,
    /// All real parts positive, some complex.
    UnstableFocus,
    /// Real eigenvalues of both signs.
    Saddle,
    /// Real parts of both signs, some complex.
    SaddleFocus,
    /// A real part within the tolerance of zero (non-hyperbolic).
    CentreLike,
    /// A zero eigenvalue (singular Jacobian).
    Singular,
}

impl Kind {
    /// Lower-case name, e.g. `"saddle-focus"`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::StableNode => "stable node",
            Kind::StableFocus => "stable focus",
            Kind::UnstableNode => "unstable node",
            Kind::UnstableFocus => "unstable focus",
            Kind::Saddle => "saddle",
            Kind::SaddleFocus => "saddle-focus",
            Kind::CentreLike => "centre-like",
            Kind::Singular => "singular",
        }
    }

    /// True for the two asymptotically stable kinds.
    pub fn is_stable(self) -> bool {
        matches!(self, Kind::StableNode | Kind::StableFocus)
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Kind and index of an equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Classification {
    /// The kind.
    pub kind: Kind,
    /// Number of eigenvalues with `Re λ > tol`.
    pub index: usize,
}

/// Default threshold under which a real part (or modulus) counts as zero.
pub const ZERO_TOL: f64 = 1e-9;

/// Classify from eigenvalues (see the module docs for the table).
pub fn classify(eigenvalues: &[Complex], tol: f64) -> Classification {
    let index = eigenvalues.iter().filter(|z| z.re > tol).count();
    let complex = eigenvalues.iter().any(|z| z.im.abs() > tol);
    let kind = if eigenvalues.iter().any(|z| z.abs() <= tol) {
        Kind::Singular
    } else if eigenvalues.iter().any(|z| z.re.abs() <= tol) {
        Kind::CentreLike
    } else if index == 0 {
        if complex {
            Kind::StableFocus
        } else {
            Kind::StableNode
        }
    } else if index == eigenvalues.len() {
        if complex {
            Kind::UnstableFocus
        } else {
            Kind::UnstableNode
        }
    } else if complex {
        Kind::SaddleFocus
    } else {
        Kind::Saddle
    };
    Classification { kind, index }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex {
        Complex::new(re, im)
    }

    #[test]
    fn triangular_matrix_has_its_diagonal() {
        let ev = eigenvalues(&[[3.0, 1.0, 2.0], [0.0, -1.0, 5.0], [0.0, 0.0, 0.5]]).unwrap();
        let re: Vec<f64> = ev.iter().map(|z| z.re).collect();
        for (a, b) in re.iter().zip([-1.0, 0.5, 3.0]) {
            assert!((a - b).abs() < 1e-12, "{re:?}");
        }
        assert!(ev.iter().all(|z| z.im == 0.0));
    }

    #[test]
    fn rotation_block_gives_an_exact_conjugate_pair() {
        let ev = eigenvalues(&[[-0.1, 2.0], [-2.0, -0.1]]).unwrap();
        assert_eq!(ev.len(), 2);
        assert_eq!(ev[0].re, ev[1].re);
        assert_eq!(ev[0].im, -ev[1].im);
        assert!(ev[0].im < 0.0, "sorted by imaginary part within a pair");
        assert!((ev[1].im - 2.0).abs() < 1e-12 && (ev[1].re + 0.1).abs() < 1e-12);
    }

    #[test]
    fn non_finite_entries_are_named() {
        assert_eq!(
            eigenvalues(&[[1.0, f64::NAN], [0.0, 1.0]]),
            Err(EigenError::NonFinite { row: 0, col: 1 })
        );
    }

    #[test]
    fn every_kind() {
        let k = |ev: &[Complex]| classify(ev, ZERO_TOL);
        assert_eq!(
            k(&[c(-1.0, 0.0), c(-2.0, 0.0)]),
            Classification {
                kind: Kind::StableNode,
                index: 0
            }
        );
        assert_eq!(k(&[c(-1.0, -1.0), c(-1.0, 1.0)]).kind, Kind::StableFocus);
        assert_eq!(
            k(&[c(1.0, 0.0), c(2.0, 0.0)]),
            Classification {
                kind: Kind::UnstableNode,
                index: 2
            }
        );
        assert_eq!(k(&[c(1.0, -1.0), c(1.0, 1.0)]).kind, Kind::UnstableFocus);
        assert_eq!(
            k(&[c(-1.0, 0.0), c(2.0, 0.0)]),
            Classification {
                kind: Kind::Saddle,
                index: 1
            }
        );
        assert_eq!(
            k(&[c(-1.0, -3.0), c(-1.0, 3.0), c(0.5, 0.0)]).kind,
            Kind::SaddleFocus
        );
        assert_eq!(k(&[c(0.0, -1.0), c(0.0, 1.0)]).kind, Kind::CentreLike);
        assert_eq!(k(&[c(0.0, 0.0), c(-1.0, 0.0)]).kind, Kind::Singular);
    }
}
