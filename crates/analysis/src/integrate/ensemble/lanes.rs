//! `L` trajectories as a structure of arrays ([`Lanes`]) and a system
//! evaluated on all lanes at once ([`LaneSystem`], [`LaneJacobian`]; the
//! [`PerLane`] adapter for any scalar systems).

use crate::system::traits::{Jacobian, OdeSystem};

/// `L` states of dimension `N` as a structure of arrays: `x[i][l]` is
/// component `i` of lane `l`.
pub type Lanes<const N: usize, const L: usize> = [[f64; L]; N];

/// `[f(0), …, f(L − 1)]`: one operation on every lane, for writing
/// [`LaneSystem`]s where [`lane_ops`](crate::lane_ops) has no packed form (a library call
/// per lane, a branch). A plain loop, always inlined, left to the
/// vectoriser (nested `std::array::from_fn` calls were left out of line in
/// the step loop, which cost a third of a step); arithmetic is faster in
/// [`lane_ops`](crate::lane_ops).
#[inline(always)]
pub fn per_lane<const L: usize>(f: impl Fn(usize) -> f64) -> [f64; L] {
    let mut out = [0.0; L];
    for (l, o) in out.iter_mut().enumerate() {
        *o = f(l);
    }
    out
}

/// `out[i][l] = f(i, l)` for every component `i` and lane `l`, as
/// [`per_lane`].
#[inline(always)]
pub fn per_component<const N: usize, const L: usize>(
    f: impl Fn(usize, usize) -> f64,
) -> Lanes<N, L> {
    let mut out = [[0.0; L]; N];
    for (i, row) in out.iter_mut().enumerate() {
        for (l, o) in row.iter_mut().enumerate() {
            *o = f(i, l);
        }
    }
    out
}

/// An `N`-dimensional ODE evaluated on `L` lanes at once, each lane with
/// its own parameters: the capability [`Ensemble`](crate::Ensemble) needs.
///
/// Implement it for a system whose parameters are lane arrays, writing
/// each lane's arithmetic exactly as the scalar
/// [`OdeSystem::rhs_at_phase`] does (same order, same [`mul_add`](crate::mul_add)s; [`lane_ops`](crate::lane_ops) has the packed operations), so
/// that lanes are bit for bit scalar runs. [`PerLane`] implements it for
/// any array of scalar systems.
pub trait LaneSystem<const N: usize, const L: usize> {
    /// `f(t_l, x_l)` for every lane `l`.
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<N, L>) -> Lanes<N, L>;

    /// `Some(ω_l)` if every lane's `f` depends on time only through
    /// `sin(ω_l t)` and `cos(ω_l t)` (the lane form of
    /// [`OdeSystem::sin_cos_omega`]). A lane of a scalar system without
    /// the fast path may report any `ω` (e.g. 0) as long as
    /// [`rhs_at_phase_lanes`](LaneSystem::rhs_at_phase_lanes) ignores its
    /// phase. Default `None`.
    #[inline]
    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        None
    }

    /// `f(t_l, x_l)` given `sin_l = sin ω_l t_l`, `cos_l = cos ω_l t_l`.
    /// Default: ignores the phases and calls
    /// [`rhs_lanes`](LaneSystem::rhs_lanes).
    #[inline]
    fn rhs_at_phase_lanes(
        &self,
        t: &[f64; L],
        sin: &[f64; L],
        cos: &[f64; L],
        x: &Lanes<N, L>,
    ) -> Lanes<N, L> {
        let _ = (sin, cos);
        self.rhs_lanes(t, x)
    }
}

/// The tangent map `J(t_l, x_l) v_l` on every lane: the capability
/// [`EnsembleTangent`](crate::EnsembleTangent) needs, bit for bit the scalar
/// [`Jacobian::tangent`] on each lane.
pub trait LaneJacobian<const N: usize, const L: usize>: LaneSystem<N, L> {
    /// `J(t_l, x_l) v_l` for every lane `l`.
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<N, L>, v: &Lanes<N, L>) -> Lanes<N, L>;
}

/// Any `L` scalar systems as a [`LaneSystem`] (and [`LaneJacobian`]),
/// evaluated lane by lane through [`OdeSystem`] and [`Jacobian`]: correct
/// for every system (bit for bit its scalar runs), but without the speed
/// of a hand-written lane implementation.
///
/// Lanes may mix systems with and without the `sin`/`cos` fast path: a
/// lane without it is evaluated by [`OdeSystem::rhs`], as the scalar
/// stepper would.
#[derive(Debug, Clone)]
pub struct PerLane<S, const L: usize>(pub [S; L]);

#[inline(always)]
pub(crate) fn lane<const N: usize, const L: usize>(x: &Lanes<N, L>, l: usize) -> [f64; N] {
    std::array::from_fn(|i| x[i][l])
}

#[inline(always)]
pub(crate) fn set_lane<const N: usize, const L: usize>(
    x: &mut Lanes<N, L>,
    l: usize,
    v: &[f64; N],
) {
    for i in 0..N {
        x[i][l] = v[i];
    }
}

/// Structure of arrays from `L` states.
pub fn to_lanes<const N: usize, const L: usize>(states: &[[f64; N]; L]) -> Lanes<N, L> {
    std::array::from_fn(|i| std::array::from_fn(|l| states[l][i]))
}

/// `L` states from a structure of arrays.
pub fn from_lanes<const N: usize, const L: usize>(x: &Lanes<N, L>) -> [[f64; N]; L] {
    std::array::from_fn(|l| lane(x, l))
}

impl<S: OdeSystem<N>, const N: usize, const L: usize> LaneSystem<N, L> for PerLane<S, L> {
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<N, L>) -> Lanes<N, L> {
        let mut out = [[0.0; L]; N];
        for (l, s) in self.0.iter().enumerate() {
            set_lane(&mut out, l, &s.rhs(t[l], &lane(x, l)));
        }
        out
    }

    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        let w: [Option<f64>; L] = std::array::from_fn(|l| self.0[l].sin_cos_omega());
        w.iter()
            .any(Option::is_some)
            .then(|| std::array::from_fn(|l| w[l].unwrap_or(0.0)))
    }

    fn rhs_at_phase_lanes(
        &self,
        t: &[f64; L],
        sin: &[f64; L],
        cos: &[f64; L],
        x: &Lanes<N, L>,
    ) -> Lanes<N, L> {
        let mut out = [[0.0; L]; N];
        for (l, s) in self.0.iter().enumerate() {
            let xl = lane(x, l);
            let f = match s.sin_cos_omega() {
                Some(_) => s.rhs_at_phase(t[l], (sin[l], cos[l]), &xl),
                None => s.rhs(t[l], &xl),
            };
            set_lane(&mut out, l, &f);
        }
        out
    }
}

impl<S: Jacobian<N>, const N: usize, const L: usize> LaneJacobian<N, L> for PerLane<S, L> {
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<N, L>, v: &Lanes<N, L>) -> Lanes<N, L> {
        let mut out = [[0.0; L]; N];
        for (l, s) in self.0.iter().enumerate() {
            set_lane(&mut out, l, &s.tangent(t[l], &lane(x, l), &lane(v, l)));
        }
        out
    }
}

impl<S: LaneSystem<N, L> + ?Sized, const N: usize, const L: usize> LaneSystem<N, L> for &S {
    #[inline(always)]
    fn rhs_lanes(&self, t: &[f64; L], x: &Lanes<N, L>) -> Lanes<N, L> {
        (**self).rhs_lanes(t, x)
    }
    #[inline(always)]
    fn sin_cos_omega_lanes(&self) -> Option<[f64; L]> {
        (**self).sin_cos_omega_lanes()
    }
    #[inline(always)]
    fn rhs_at_phase_lanes(
        &self,
        t: &[f64; L],
        sin: &[f64; L],
        cos: &[f64; L],
        x: &Lanes<N, L>,
    ) -> Lanes<N, L> {
        (**self).rhs_at_phase_lanes(t, sin, cos, x)
    }
}

impl<S: LaneJacobian<N, L> + ?Sized, const N: usize, const L: usize> LaneJacobian<N, L> for &S {
    #[inline(always)]
    fn tangent_lanes(&self, t: &[f64; L], x: &Lanes<N, L>, v: &Lanes<N, L>) -> Lanes<N, L> {
        (**self).tangent_lanes(t, x, v)
    }
}
