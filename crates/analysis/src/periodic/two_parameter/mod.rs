//! Two-parameter continuation of codimension-one points of periodic
//! orbits: curves of folds, period doublings and Neimark–Sacker points in
//! a parameter plane `(a, b)`, and the codimension-two points on them.
//!
//! # Method
//! A curve is the solution set of the minimally augmented system
//! (Govaerts, *Numerical Methods for Bifurcations of Dynamical
//! Equilibria*, SIAM 2000, §4.3; Kuznetsov, Govaerts, Doedel & Dhooge,
//! SIAM J. Numer. Anal. 43 (2005) 1407–1435, for periodic orbits)
//!
//! ```text
//! F(X, a, b) = ( G(X, a, b), g(X, a, b) ) = 0,   X ∈ ℝ^{nN}, g ∈ ℝ,
//! ```
//!
//! `G` the shooting residual of [`crate::periodic::shooting`] (single or
//! multiple) and `g` the bordered test function of the bifurcation's
//! singular matrix (`defining`): one scalar equation more than the
//! orbit's, so the solution set is a curve in `(X, a, b)`, followed by the
//! pseudo-arclength continuation of [`crate::periodic::continuation`]
//! (same predictor, corrector, step control and weighted arclength, the
//! two parameters weighing `1` each). `G_a`, `G_b` are the checked
//! difference quotients of the one-parameter corrector; `g`'s gradient is
//! `−wᵀ J_z v` (fold, doubling: one directional second derivative of each
//! segment map, by central differences of its matrix) or a central
//! difference of `g` (Neimark–Sacker) (`evaluate`). The bordering vectors
//! are renewed at every accepted point from its null vectors, so `g` stays
//! well scaled. A curve stops at the edge of the parameter box (its last
//! point solved on the edge), when it closes, at a corrector failure at
//! `ds_min`, or at `max_steps`. On a Neimark–Sacker curve the same system
//! continues through a 1:1 or 1:2 resonance onto neutral saddles (a real
//! pair `μ, 1/μ`), marked as such on each point. Codimension-two points
//! are detected and placed by their test functions ([`codim2`]).
//!
//! The family: [`options`] (what is asked), `defining` (the singular
//! matrices and the bordered test function), `evaluate` (one evaluation
//! of `F` and its Jacobian), `corrector` (Newton with the arclength
//! condition, the tangent), [`curve`] (the loop, what it returns),
//! [`codim2`] (the kinds and their tests) and `locate` (a codimension-two
//! point refined inside its step). It uses [`crate::periodic::continuation`]'s corrector and
//! the shooting and monodromy of [`crate::periodic`].

pub mod codim2;
pub(crate) mod corrector;
pub mod curve;
pub mod curve_point;
pub(crate) mod defining;
pub(crate) mod evaluate;
pub mod locate;
pub mod options;
