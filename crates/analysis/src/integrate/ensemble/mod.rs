//! Ensemble stepping: `L` independent trajectories of an `N`-dimensional
//! system (different parameter values, initial states or start times)
//! advanced together by fixed-step RK4 in SIMD lanes, state only
//! ([`Ensemble`](crate::Ensemble)) or state plus one tangent vector for the largest
//! Lyapunov exponent ([`EnsembleTangent`](crate::EnsembleTangent)).
//!
//! # Method
//! The state of all lanes is a structure of arrays, [`Lanes<N, L>`](crate::Lanes) =
//! `[[f64; L]; N]`: row `i` holds component `i` of every trajectory, so
//! every operation of an RK4 stage is the same operation on `L` adjacent
//! numbers. The step loops do that arithmetic with [`lane_ops`](crate::lane_ops) (one call
//! per operation on whole lane arrays: 256-bit AVX2/FMA instructions four
//! lanes at a time under the workspace's `x86-64-v3` target, plain loops
//! elsewhere; stable Rust, no SIMD crate, the `unsafe` confined to that
//! module). A system says how to evaluate its right-hand side on all
//! lanes at once through [`LaneSystem`](crate::LaneSystem) (and its tangent map through
//! [`LaneJacobian`](crate::LaneJacobian)), best written with [`lane_ops`](crate::lane_ops) too; [`PerLane`](crate::PerLane)
//! gives both to an array of any scalar [`OdeSystem`](crate::OdeSystem)s, lane by lane (slow
//! but correct).
//!
//! **Each lane is bit for bit the scalar integration.** The arithmetic is
//! that of [`Rk4Stepper`](crate::Rk4Stepper) (state) and of the one-vector
//! tangent stepper behind [`classified_orbit`](crate::classified_orbit)
//! (state and vector), in the same order with the same fused
//! multiply-adds ([`mul_add`](crate::mul_add)): times `t0 + n h` per lane; for a system
//! with the `sin`/`cos` fast path, `(sin ωt, cos ωt)` per lane advanced by
//! the same rotation through `ωh/2` and re-synchronised with `sin_cos` at
//! the same step counts ([`PHASE_RESYNC_STEPS`](crate::PHASE_RESYNC_STEPS)). So a result never depends
//! on how trajectories were packed into lanes (tested bitwise against the
//! scalar steppers for thousands of steps; [`ScalarTangent`](crate::ScalarTangent) is the scalar
//! reference of [`EnsembleTangent`](crate::EnsembleTangent)).
//!
//! **Escapes are per lane.** After every step the norms of all lanes are
//! compared with the bound at once; a lane out of bounds is described
//! exactly as [`EscapeBound::step`](crate::EscapeBound::step) would describe it for the scalar
//! stepper (time, reason, last finite state) and frozen there, while the
//! other lanes go on. A frozen lane's numbers are still computed (lanes
//! cannot be skipped) and then discarded: its step sizes become zero, so
//! it stands where it was frozen (`x + 0·k = x`) with no select in the step
//! loop, and at the end of every run its entries are put back exactly
//! (a zero's sign, or a field that is not finite there, could move them
//! inside the run). Nor does the loop keep each step's starting states for
//! the rare escape: an escape leaves the loop for a cold path that
//! freezes the lane and runs the remaining steps, and since
//! [`EscapeBound::step`](crate::EscapeBound::step)'s description of an escape needs the states
//! before it, that path steps once more from the start of the run to get
//! them (every lane's arithmetic is its own, so they come out bit for bit
//! as they went). The loops run from one re-synchronisation of the phases
//! to the next without testing for it at every step.
//!
//! # Design and cost
//! Lane arrays with explicit packed operations ([`lane_ops`](crate::lane_ops)) were chosen
//! over a SIMD crate: no dependency, any `L` and any target (the plain
//! loops), and each lane's arithmetic stays *the scalar expression* written
//! operation by operation, which is what keeps the bitwise identity (every
//! packed operation is correctly rounded, so it is the scalar operation).
//! Before, the same arithmetic was plain per-lane loops ([`per_lane`](crate::per_lane),
//! [`per_component`](crate::per_component)) left to LLVM's vectoriser: it packed part of it into
//! 128-bit halves and shuffled and spilled the rest, and `L = 8` (two
//! registers per component) was no faster than `L = 4`. Three details
//! matter (each measured): the step loops keep the lanes in locals between
//! steps (the escape path writes them back); nothing in them holds on to
//! the states before a step or selects frozen lanes (see above: a frozen
//! lane steps by zero, an escape steps again for the states before it),
//! which at `L = 8` frees eight registers; and `run` is never inlined, so
//! its code is much the same in every binary (the criterion binary once
//! inlined an `L = 8` loop into a 19 ns one, 2026-12-17).
//!
//! Cost on the paper's model (`double-well`, every lane its own F), in ns
//! per trajectory-step with the escape check of every step, and for the
//! tangent a renormalisation every 0.1 time units (10 steps, the default
//! of [`classified_orbit`](crate::classified_orbit)), measured from 2026-12-13 to
//! 2026-12-18 (the last column on 2026-12-18) on this project's 2-core
//! machine (AMD EPYC, Zen 3, 2.45 GHz nominal, about 3.2 GHz with one core
//! busy; shared with other work) under the LTO release build of that time:
//! the minimum over five runs of the minimum of 40 repetitions of what is
//! now `cargo bench -p fuel-slosh-model --bench lane_timing`. The criterion samples of
//! `cargo bench -p fuel-slosh-model --bench ensemble` have their median a
//! few per cent above these; their mean moves with the machine's other
//! load, by up to a third.
//!
//! | engine | scalar | L = 4, loops | L = 8, loops | L = 4, [`lane_ops`](crate::lane_ops) | L = 8, [`lane_ops`](crate::lane_ops) | L = 8, frozen lanes step by zero | L = 8, escapes and re-synchronisations out of the loop |
//! |---|---|---|---|---|---|---|---|
//! | state ([`Ensemble`](crate::Ensemble)) | 25.9 | 6.24 | 6.27 | 6.63 | 4.97 | 4.65 | **4.57** |
//! | state + 1 vector ([`EnsembleTangent`](crate::EnsembleTangent)) | 37.7 | 14.0 | 13.1 | 10.7 | 10.3 | 9.55 | **9.43** |
//!
//! (Each column is an A/B run against the one before it, interleaved on
//! the same machine; the machine's floor itself moves by a few per cent
//! from one hour to the next.)
//!
//! **Use `L = 8`** ([`LANES`](crate::sweeps::plane::LANES)): two independent
//! register chains per operation, which an RK4 step (one long dependency
//! chain) needs to fill the two FMA pipes. At `L = 4` the state step is
//! latency-bound (about one scalar step for four trajectories). About
//! 0.5 ns of the tangent step is the `ln` of the growth factors, a library
//! call per lane and renormalisation that does not vectorise (batched out
//! of the loop, 16 at a time). The scalar tangent is the
//! one-vector stepper; the 4-vector `TangentStepper` of the spectrum costs
//! about 40 ns.
//!
//! The family: [`lanes`] (the structure of arrays and the capability traits
//! of a system on lanes), [`options`] (the options of both engines),
//! `clock` and `engine` (the lane phase clock and the step engine the two
//! share), [`state`] ([`Ensemble`](crate::Ensemble)), [`tangent`] ([`EnsembleTangent`](crate::EnsembleTangent)) and
//! [`scalar_tangent`] (its scalar reference, [`ScalarTangent`](crate::ScalarTangent)).

pub(crate) mod clock;
pub(crate) mod engine;
pub mod lanes;
pub mod options;
pub mod scalar_tangent;
pub mod state;
pub mod tangent;
