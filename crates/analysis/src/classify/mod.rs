//! The class of an attractor from one run: escaped, periodic (period n),
//! quasi-periodic, chaotic, or undecided, with the evidence behind it.
//!
//! A period label alone ([`OrbitLabel`](crate::OrbitLabel)) cannot tell chaos from a torus, a
//! slowly contracting periodic orbit or a period longer than the longest
//! one looked for. [`classified_orbit`](crate::classified_orbit()) adds two independent indicators
//! measured on the *same* window as the maxima and the section: the
//! largest Lyapunov exponent λ1 (one tangent vector) with its batch-means
//! error σ, and the 0-1 test statistic K ([`crate::spectrum::zero_one`]). The class
//! follows from the evidence by one rule, [`ClassRule`](crate::ClassRule), written once:
//!
//! With `tol = max(z σ, c / T)` (`z` = [`ClassRule::sigma_factor`](crate::ClassRule::sigma_factor), `c` =
//! [`ClassRule::resolution`](crate::ClassRule::resolution), `T` the window):
//!
//! | class | forced system (section at the forcing period) | autonomous system |
//! |---|---|---|
//! | escaped | the run left the escape bound | same |
//! | periodic, period n | the section returns after n periods **and** λ1 < −z σ (negative beyond its error) | the maxima repeat **and** \|λ1\| ≤ tol |
//! | quasi-periodic | no period, \|λ1\| ≤ tol, K < K* | same |
//! | chaotic | no period, λ1 > tol **and** K ≥ K* | same |
//! | stationary | — | fewer than two maxima and λ1 < −tol |
//! | undecided | anything else: the indicators disagree or have not converged | same |
//!
//! `K*` is [`ClassRule::k_chaos`](crate::ClassRule::k_chaos). An undecided run says why
//! ([`Undecided`](crate::Undecided)); it is never counted as chaos or as order.
//!
//! # Method
//! * The orbit: [`orbit`](mod@crate::orbits::orbit) (fixed-step RK4 on a grid of whole
//!   forcing periods). The state is stepped by an [`Rk4Stepper`](crate::Rk4Stepper) through
//!   the transient, then, with one tangent vector, on the same step grid, so
//!   the maxima, section and period are bit for bit those of [`orbit`]
//!   (tested).
//! * λ1: Benettin et al. (1980) with one tangent vector, started from a
//!   seeded random unit vector [`ClassifyOptions::align`](crate::ClassifyOptions::align) time units before
//!   the window (so that it has turned into the most unstable direction),
//!   renormalised every [`ClassifyOptions::reorth_interval`](crate::ClassifyOptions::reorth_interval); the sum of
//!   `ln` growth factors over the window divided by its length. σ: the
//!   standard error of the mean of [`ClassifyOptions::batches`](crate::ClassifyOptions::batches) batch
//!   estimates, as in [`crate::spectrum::lyapunov`].
//! * K: the 0-1 test (Gottwald & Melbourne 2004, 2009), on one component
//!   sampled [`ClassifyOptions::samples_per_period`](crate::ClassifyOptions::samples_per_period) times per section
//!   period for a forced system (a regular sampling keeps a periodic orbit
//!   periodic), on the sequence of maxima for an autonomous one.
//!
//! [`orbit`]: crate::orbit()
//!
//! The family: [`rule`] (the evidence, the rule and the classes it gives)
//! and [`classified_orbit`](mod@classified_orbit) (one run measured and
//! classified). The classified orbit diagram, a sweep, is in
//! [`crate::sweeps`].
//!
//! **May use:** [`crate::base`], [`crate::system`], [`crate::integrate`],
//! [`crate::local`], [`crate::spectrum`], [`crate::orbits`],
//! [`crate::periodic`].

pub mod classified_orbit;
pub mod rule;
