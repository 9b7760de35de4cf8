//! [`run`]: the command line parsed ([`crate::cli`]) and handed to its
//! command, whose report comes back as a [`Report`].

use clap::Parser;

use crate::audit_step::AuditReport;
use crate::basins_cmd::BasinsReport;
use crate::check::CheckReport;
use crate::classify_cmd::ClassifyReport;
use crate::cli::{Cli, Command};
use crate::curves_cmd::CurvesReport;
use crate::error::XtaskError;
use crate::figures_cmd::FiguresReport;
use crate::merge_cmd::MergeReport;
use crate::plane_cmd::PlaneReport;
use crate::stability_cmd::StabilityReport;
use crate::{
    audit_cmd, basins_cmd, check, classify_cmd, curves_cmd, figures_cmd, merge_cmd, plane_cmd,
    stability_cmd,
};

/// What a command did.
#[derive(Debug)]
pub enum Report {
    /// `figures`.
    Figures(FiguresReport),
    /// `audit`.
    Audit(AuditReport),
    /// `figures --check`, when everything is fresh.
    Check(CheckReport),
    /// `plane`.
    Plane(PlaneReport),
    /// `curves`.
    Curves(CurvesReport),
    /// `basins`.
    Basins(BasinsReport),
    /// `stability`.
    Stability(StabilityReport),
    /// `merge`.
    Merge(MergeReport),
    /// `classify`.
    Classify(ClassifyReport),
}

/// Parse `args` (including the program name), validate, plan and run the
/// command.
///
/// # Errors
/// [`XtaskError`], naming what is wrong.
pub fn run<I, T>(args: I) -> Result<Report, XtaskError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::try_parse_from(args).map_err(XtaskError::Usage)?;
    match cli.command {
        Command::Figures(a) if a.check => check::run(&a).map(Report::Check),
        Command::Figures(a) => figures_cmd::run(&a).map(Report::Figures),
        Command::Audit(a) => audit_cmd::run(&a).map(Report::Audit),
        Command::Plane(a) => plane_cmd::run(&a).map(Report::Plane),
        Command::Curves(a) => curves_cmd::run(&a).map(Report::Curves),
        Command::Basins(a) => basins_cmd::run(&a).map(Report::Basins),
        Command::Stability(a) => stability_cmd::run(&a).map(Report::Stability),
        Command::Merge(a) => merge_cmd::run(&a).map(Report::Merge),
        Command::Classify(a) => classify_cmd::run(&a).map(Report::Classify),
    }
}
