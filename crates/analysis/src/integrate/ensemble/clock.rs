//! The lane form of the scalar phase clock: `(sin ωt, cos ωt)` per lane
//! advanced by one rotation and re-synchronised at the scalar step counts.

use crate::base::lane_ops;

/// The constants of the lane form of the scalar phase clock of
/// [`Rk4Stepper`]: `ω_l` and the rotation through
/// `ω_l h/2`, with the same arithmetic.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneClock<const L: usize> {
    pub(crate) omega: [f64; L],
    /// `cos ω_l h/2`
    pub(crate) ch: [f64; L],
    /// `sin ω_l h/2`
    pub(crate) sh: [f64; L],
}

/// `(sin ω_l t, cos ω_l t)` of every lane.
pub(crate) type Phase<const L: usize> = ([f64; L], [f64; L]);

impl<const L: usize> LaneClock<L> {
    pub(crate) fn new(omega: [f64; L], h: f64) -> Self {
        let mut k = Self {
            omega,
            ch: [0.0; L],
            sh: [0.0; L],
        };
        for (l, w) in omega.iter().enumerate() {
            (k.sh[l], k.ch[l]) = (0.5 * w * h).sin_cos();
        }
        k
    }

    #[inline(always)]
    pub(crate) fn rotate(&self, p: &Phase<L>) -> Phase<L> {
        let (s, c) = p;
        (
            lane_ops::add(&lane_ops::mul(s, &self.ch), &lane_ops::mul(c, &self.sh)),
            lane_ops::sub(&lane_ops::mul(c, &self.ch), &lane_ops::mul(s, &self.sh)),
        )
    }

    /// `sin_cos(ω_l t_l)` at `t_l = t0_l + n h` (the start, and every
    /// re-synchronisation).
    #[cold]
    #[inline(never)]
    pub(crate) fn exact(&self, n: u64, t0: &[f64; L], h: f64) -> Phase<L> {
        let mut p = ([0.0; L], [0.0; L]);
        #[allow(clippy::needless_range_loop)] // four arrays indexed by lane
        for l in 0..L {
            let t = t0[l] + n as f64 * h;
            (p.0[l], p.1[l]) = (self.omega[l] * t).sin_cos();
        }
        p
    }
}
