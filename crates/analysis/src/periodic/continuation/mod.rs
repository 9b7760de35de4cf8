//! Pseudo-arclength continuation of a periodic orbit of a forced system in
//! one scalar parameter: the branch of fixed points of `P^k` as the
//! parameter moves, with its multipliers, stability and bifurcation points
//! ([`crate::periodic::bifurcation_points`]).
//!
//! # Method
//! Pseudo-arclength continuation (Keller, "Numerical solution of
//! bifurcation and nonlinear eigenvalue problems", in *Applications of
//! Bifurcation Theory*, 1977; Kuznetsov, *Elements of Applied Bifurcation
//! Theory*, §10.2) of `G(x, p) = P^k_p(x) − x = 0` in the unknowns
//! `z = (x, p) ∈ ℝ^{N+1}` with the Euclidean norm:
//!
//! * **predictor** `z_pred = z_i + ds τ_i` along the unit tangent `τ_i`
//!   (the null vector of `[M − I | G_p]`, oriented as the previous one);
//! * **corrector** Newton's method on the bordered system
//!   `G(z) = 0`, `τ_i · (z − z_pred) = 0`, with Jacobian
//!   `[[M − I, G_p], [τ_iᵀ]]`: `M` the monodromy matrix of the RK4 map
//!   ([`crate::periodic::strobe`]), `G_p` the central difference
//!   `D(δ) = (P^k_{p+δ}(x) − P^k_{p−δ}(x)) / 2δ`, checked (below);
//! * **step control**: `ds` grows ×1.5 after a corrector of at most 3
//!   iterations, halves after one of 6 or more, and halves on a failed
//!   corrector until `ds_min`.
//!
//! **The parameter derivative.** The family is a closure `p ↦ system`, so
//! `G_p` is a difference quotient, and its truncation error `δ² |∂³_p P^k|
//! / 6` grows with the period: along an unstable period-`k` orbit the
//! derivatives of `P^k` in `p` grow like powers of `‖M‖`. On the period-32
//! orbit of a cascade of a forced 4-D system (‖M‖ ≈ 1.7·10³) `D(10⁻⁶)` was
//! 40 % off `D(10⁻⁸)`, and a bordered Jacobian that wrong makes the
//! corrector stagnate (the residual fell by 2 % per iteration), so every
//! step down to `ds_min` failed. The quotient is therefore checked against
//! the one of a quarter step, `|D(δ) − D(δ/4)| ≤ fd_rtol · max(|D(δ/4)|,
//! 1 + ‖M‖_F)` (the second term is the size of the other columns of the
//! bordered Jacobian, for a `G_p` near zero; for a
//! central difference `D(δ) − D(δ/4) ≈ (15/16) c δ²`, so the difference
//! bounds the error of `D(δ)`), starting at `δ_0 = fd_step · max(1, |p|)`
//! and quartering `δ` until it holds (at most [`FD_REFINEMENTS`](crate::FD_REFINEMENTS) times; if
//! it never holds, rounding dominates before truncation is small, and the
//! `D(δ)` of the pair that agrees best is used; the differences are not
//! monotone before the asymptotic regime, so all quarterings are tried). Where `D(δ_0)` passes, as on every low-period branch,
//! the quotient is the unchecked one bit for bit, at the cost of two more
//! evaluations of the state-only map. The check is made on the RK4 map
//! only: the DOPRI5 map ([`StrobeIntegrator::Dopri5`](crate::StrobeIntegrator::Dopri5)) is a smooth function
//! of `p` only to its tolerance (its step sequence depends on `p`), so a
//! shorter step would amplify that noise, and `D(δ_0)` is used as it is.
//! (Dennis & Schnabel 1983, §5.4, for the error balance of a difference
//! quotient.)
//!
//! Each step keeps the number of steps per period `M` fixed (taken at the
//! predictor, `⌈T / dt⌉`), so that within a step the map is a smooth
//! function of `p` even when `T` depends on it (a continuation in the
//! forcing frequency); between steps `M` may change, which moves the branch
//! by the RK4 error (`O(h⁴)`).
//!
//! The continuation stops at the end of the parameter range (the last point
//! is then solved at the range end, `p` fixed), at an escape or a corrector
//! failure at `ds_min`, at `max_steps`, or, if asked, at the first
//! bifurcation of a given kind.
//!
//! The family: [`options`] (what a continuation is asked), [`branch`] (what
//! it returns), `corrector` (the bordered Newton corrector and the
//! checked parameter derivative), `locate` (a bifurcation located
//! between two branch points), [`continue_orbit`](mod@continue_orbit) (the
//! predictor-corrector loop) and [`relocate`] (a located point found again
//! under other options). It uses the periodic orbits and test functions of
//! [`crate::periodic`] and what lies below them.

pub mod branch;
pub mod continue_orbit;
pub(crate) mod corrector;
pub(crate) mod locate;
pub mod options;
pub mod relocate;
