//! The Lyapunov spectrum of an ODE: the long-run exponential rates at which
//! a trajectory's tangent space stretches and contracts.
//!
//! For `ẋ = f(t, x)` with Jacobian `J = ∂f/∂x`, a tangent vector obeys the
//! variational equation `v̇ = J(t, x(t)) v`. The exponents
//! `λ1 ≥ λ2 ≥ … ≥ λn` are the growth rates of `k`-dimensional volumes in
//! tangent space: `λ1 + … + λk = lim (1/T) ln vol_k(T)`. Their sum over all
//! `n` equals the time average of the divergence `∇·f = tr J` (Liouville's
//! formula), which [`lyapunov_spectrum`](crate::lyapunov_spectrum) reports as an accuracy check.
//!
//! # Method
//! Benettin, Galgani, Giorgilli & Strelcyn (1980), *Meccanica* 15, 9–30;
//! the continuous-time QR form of Geist, Parlitz & Lauterborn (1990),
//! *Prog. Theor. Phys.* 83, 875. The state and `k` tangent vectors are
//! integrated together with classical RK4 (step `dt`), the tangent vectors
//! through the system's tangent map [`Jacobian::tangent`](crate::Jacobian::tangent) (`J v` without
//! forming `J` when the system provides it). Every `Δt` (a whole number of
//! steps) the vectors are re-orthonormalised by a QR factorisation
//! `V = Q R` (modified Gram–Schmidt on stack arrays, [`crate::base::qr`]) and
//! replaced by `Q`; then
//!
//! ```text
//! λ_j = (1 / (M Δt)) Σ_{m=1..M} ln R_jj(m)
//! ```
//!
//! over the `M` intervals of the averaging window. During the transient the
//! vectors are re-orthonormalised but nothing is accumulated, so both the
//! state (onto the attractor) and the basis (onto the Oseledets directions)
//! settle before averaging starts. Products of consecutive `R_jj` are
//! accumulated and their logarithm taken only when they leave
//! `[1e-100, 1e100]` (and at batch and history boundaries), which removes
//! most `ln` calls from the loop without changing the result beyond
//! rounding.
//!
//! Because the RK4 tangent propagator is exactly the derivative of the RK4
//! map, the exponents are those of the discrete RK4 flow: for a linear
//! system `ẋ = A x` they are `ln|R(h a_i)| / h` with `R(z) = 1 + z + z²/2 +
//! z³/6 + z⁴/24` and `a_i` the eigenvalues of `A` — `a_i + O(h⁴ a_i⁵)`.
//!
//! # Uncertainty: batch means
//! The averaging window is split into `batches` consecutive batches of equal
//! length; `uncertainty[j]` is the standard error of the mean over batches,
//! `s_j / √B` with `s_j` the sample standard deviation of the `B` batch
//! estimates. This assumes batches long compared with the correlation time
//! of the local stretching rates (for chaotic attractors a few hundred
//! characteristic times per batch suffices); it does not capture the
//! systematic `O(1/T)` bias of a finite window, nor the dependence on the
//! initial condition if several attractors coexist.
//!
//! # Forced systems and the exponent "λ ≈ 0"
//! An autonomous flow with a bounded, non-stationary trajectory has one
//! exponent exactly zero (the direction of the flow, `v = f(x)`). A
//! *forced* `n`-dimensional system `ẋ = f(t, x)` has no such guarantee:
//! its `n` exponents (computed by [`lyapunov_spectrum`](crate::lyapunov_spectrum)) are those of the
//! stroboscopic map, and none need be zero. Its **autonomous extension**,
//! `(ẋ, ṡ) = (f(s, x), 1)` with the forcing phase `s` as an extra state,
//! has `n + 1` exponents: the `n` above and one exactly zero (the `s`
//! direction). [`lyapunov_spectrum_extended`](crate::lyapunov_spectrum_extended) computes that spectrum, with
//! tangent map `(v, w) ↦ (J v + w ∂f/∂t, 0)` using
//! [`TimeDerivative::time_derivative`](crate::TimeDerivative::time_derivative). The stepping engine is
//! [`TangentStepper`](crate::TangentStepper) ([`crate::integrate::tangent`]); this module is the averaging.
//!
//! So a statement like "the second exponent is approximately zero, as
//! expected for a forced system where one exponent corresponds to the phase
//! of the drive" can only refer to the `n + 1` exponents of the extended
//! system; for the `n` exponents of the forced system itself a zero is a
//! coincidence (or a sign of quasi-periodicity), not an expectation. Both
//! spectra have the same sum, `⟨∇·f⟩`, since the phase direction adds zero
//! to the trace.
//!
//! Starting the extended system from the identity basis would put the phase
//! direction last and keep it there, so the exact zero would be placed in
//! the last slot by construction whatever its true rank. The default
//! [`InitialBasis::Random`](crate::InitialBasis::Random) (a seeded random orthonormal basis) lets
//! Gram–Schmidt order every exponent, the zero included, by its rate.
//!
//! # Ordering
//! Exponents are returned in Gram–Schmidt order, which is decreasing once
//! the basis has converged; they are not re-sorted (so that history,
//! uncertainty and batches stay aligned with them).

//!
//! The family: [`options`] (what a spectrum is asked), [`spectrum`] (what
//! it returns), `intervals` (one re-orthonormalisation interval of the RK4
//! or DOPRI5 tangent stepper) and [`benettin`] (the averaging and the entry
//! points).

pub mod benettin;
pub(crate) mod intervals;
pub mod options;
pub mod spectrum;
