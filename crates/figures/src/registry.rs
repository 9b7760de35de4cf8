//! The list of everything `cargo xtask figures` produces. The registry sits
//! on top of the figure modules: it imports them and lists each one's
//! [`Artifact`] with its id and scope; they import only [`crate::job`] and
//! [`crate::artifact`].

use crate::artifact::{run, Artifact};
use crate::error::FigureError;
use crate::fig7_convergence::Fig7Convergence;
use crate::job::{Job, Produced, Scope};
use crate::table_bifurcations::BifurcationTable;
use crate::table_convergence::ConvergenceTable;
use crate::table_equilibria::EquilibriumTables;
use crate::table_lyapunov::LyapunovTable;
use crate::{basins, branches, curves, fig7_lyapunov_sweeps, fig8_bifurcation, planes, stability};
use crate::{fig4_time_series, fig5_phase_portraits, fig6_sensitivity};

/// One entry of the registry.
#[derive(Debug, Clone, Copy)]
pub struct FigureSpec {
    /// Identifier used by `--only` and in the manifest, e.g. `"fig4"`.
    pub id: &'static str,
    /// What of the paper it reproduces.
    pub reproduces: &'static str,
    /// Per variant or once.
    pub scope: Scope,
    /// Compute and write ([`run`] of the entry's [`Artifact`]).
    pub run: fn(&Job<'_>) -> Result<Produced, FigureError>,
}

/// The entry of artifact `A`: its id, scope, description and [`run`].
const fn entry<A: Artifact>(id: &'static str, scope: Scope) -> FigureSpec {
    FigureSpec {
        id,
        reproduces: A::REPRODUCES,
        scope,
        run: run::<A>,
    }
}

/// Everything `cargo xtask figures` makes, in order.
pub const FIGURES: &[FigureSpec] = &[
    entry::<EquilibriumTables>("tables", Scope::AllVariants),
    entry::<ConvergenceTable>("convergence", Scope::AllVariants),
    entry::<LyapunovTable>("lyapunov", Scope::AllVariants),
    entry::<Fig7Convergence>("fig7_convergence", Scope::AllVariants),
    entry::<fig4_time_series::Fig4>("fig4", Scope::PerVariant),
    entry::<fig5_phase_portraits::Fig5>("fig5", Scope::PerVariant),
    entry::<fig6_sensitivity::Fig6>("fig6", Scope::PerVariant),
    entry::<fig7_lyapunov_sweeps::Fig7>("fig7", Scope::PerVariant),
    entry::<fig8_bifurcation::Fig8>("fig8", Scope::PerVariant),
    entry::<basins::Basins>("basins", Scope::AllVariants),
    entry::<branches::Branches>("branches", Scope::PerVariant),
    entry::<BifurcationTable>("bifurcations", Scope::AllVariants),
    entry::<curves::Curves>("curves", Scope::PerVariant),
    entry::<planes::Planes>("planes", Scope::PerVariant),
    entry::<stability::Stability>("stability", Scope::AllVariants),
];

/// Look an entry up by id.
pub fn figure(id: &str) -> Option<&'static FigureSpec> {
    FIGURES.iter().find(|f| f.id == id)
}
