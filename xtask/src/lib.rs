//! Workspace automation, invoked as `cargo xtask <command>` (an alias in
//! `.cargo/config.toml`).
//!
//! * `cargo xtask figures [--quick] [--only ids] [--variant names] [--out dir]
//!   [--threads N] [--params file.json]` — regenerate figures, data, tables
//!   and `manifest.json`, then the audit.
//! * `cargo xtask figures --check [--threads N]` — regenerate everything a
//!   plain `cargo xtask figures` writes into a scratch directory and fail,
//!   naming every file, if the committed `figures/` and audit differ
//!   ([`check`]).
//! * `cargo xtask audit [--quick] [--out dir] [--threads N] [--params file.json]`
//!   — evaluate every claim of `paper/claims.json` under every variant and
//!   write `AUDIT.md` and `audit.json` (default `paper/`).
//!
//! * `cargo xtask plane --x f:0:1:400 --y omega:0.5:2:400 [--variant v]
//!   [--shard K/N] [--out file] [--quick]` — one two-parameter plane, or one
//!   shard of it ([`plane_cmd`]); `cargo xtask merge <files…> --out file` —
//!   the shards assembled into the bytes of the unsharded run
//!   ([`merge_cmd`]).
//! * `cargo xtask curves --x f:0:1 --y omega:0.5:2 [--variant v] [--out dir]
//!   [--quick]` — the fold, period-doubling and Neimark–Sacker curves of any
//!   two parameters with their codimension-two points, as a figure and two
//!   CSV files ([`curves_cmd`]).
//! * `cargo xtask basins [--variant v] [--f F] [--n N] [--shard K/N]
//!   [--out file]` — one basin map on the (θ0, q0) slice, or one shard of
//!   it ([`basins_cmd`]); `cargo xtask merge` of its shards gives the bytes
//!   of the unsharded map.
//!
//! Only this crate decides where files go ([`paths`]).
//!
//! The modules form layers, bottom to top (ARCHITECTURE.md, "Layering"):
//! [`paths`], [`cancel`], [`cli`], [`compare`] and [`basin_file`] use
//! nothing of this crate; [`error`] and [`manifest`]; [`lock`] and
//! [`inputs`]; [`outfile`] and [`audit_step`]; then one module per command
//! ([`figures_cmd`], [`audit_cmd`], [`plane_cmd`], [`curves_cmd`],
//! [`basins_cmd`], [`merge_cmd`], [`classify_cmd`]), peers that never use each other; [`check`], built on
//! `figures`; and [`dispatch`], which parses and hands over.

pub mod audit_cmd;
pub mod audit_step;
pub mod basin_file;
pub mod basins_cmd;
pub mod cancel;
pub mod check;
pub mod classify_cmd;
pub mod cli;
pub mod compare;
pub mod contract;
pub mod curves_cmd;
pub mod dispatch;
pub mod error;
pub mod figures_cmd;
pub mod inputs;
pub mod lock;
pub mod manifest;
pub mod merge_cmd;
pub mod outfile;
pub mod paths;
pub mod plane_cmd;
pub mod resources;
pub mod stability_cmd;
pub mod stability_file;

pub use audit_step::AuditReport;
pub use basins_cmd::BasinsReport;
pub use check::CheckReport;
pub use cli::{AuditArgs, BasinsArgs, Cli, Command, FiguresArgs, MergeArgs, PlaneArgs, RunArgs};
pub use dispatch::{run, Report};
pub use error::XtaskError;
pub use figures_cmd::FiguresReport;
pub use merge_cmd::MergeReport;
pub use plane_cmd::PlaneReport;
