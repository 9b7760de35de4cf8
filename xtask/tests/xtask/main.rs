//! The xtask as a user runs it, one test binary (each file in `tests/`
//! would be a binary of its own, compiled and linked apart): planes and
//! basin maps in shards merged to the bytes of the unsharded run, every
//! bad shard set and bad input refused naming what is wrong, and a run
//! stopped by a signal.

mod basin_shards;
mod bounds;
mod classify;
mod curves;
mod hostile;
mod plane_shards;
mod property;
mod shards;
mod signals;
mod stability_shards;
