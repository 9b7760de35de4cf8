//! The list of everything `cargo xtask figures` produces. The registry sits
//! on top of the figure modules: it imports them, they import only
//! [`crate::job`].

use crate::error::FigureError;
use crate::job::{Job, Produced, Scope};

/// One entry of the registry.
#[derive(Debug, Clone, Copy)]
pub struct FigureSpec {
    /// Identifier used by `--only` and in the manifest, e.g. `"fig4"`.
    pub id: &'static str,
    /// What of the paper it reproduces.
    pub reproduces: &'static str,
    /// Per variant or once.
    pub scope: Scope,
    /// Compute and write.
    pub run: fn(&Job<'_>) -> Result<Produced, FigureError>,
}

/// Everything `cargo xtask figures` makes, in order.
pub const FIGURES: &[FigureSpec] = &[
    FigureSpec {
        id: "tables",
        reproduces: crate::table_equilibria::REPRODUCES,
        scope: Scope::AllVariants,
        run: crate::table_equilibria::run,
    },
    FigureSpec {
        id: "lyapunov",
        reproduces: crate::table_lyapunov::REPRODUCES,
        scope: Scope::AllVariants,
        run: crate::table_lyapunov::run,
    },
    FigureSpec {
        id: "fig4",
        reproduces: crate::fig4_time_series::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig4_time_series::run,
    },
    FigureSpec {
        id: "fig5",
        reproduces: crate::fig5_phase_portraits::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig5_phase_portraits::run,
    },
    FigureSpec {
        id: "fig6",
        reproduces: crate::fig6_sensitivity::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig6_sensitivity::run,
    },
    FigureSpec {
        id: "fig7",
        reproduces: crate::fig7_lyapunov_sweeps::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig7_lyapunov_sweeps::run,
    },
    FigureSpec {
        id: "fig8",
        reproduces: crate::fig8_bifurcation::REPRODUCES,
        scope: Scope::PerVariant,
        run: crate::fig8_bifurcation::run,
    },
];

/// Look an entry up by id.
pub fn figure(id: &str) -> Option<&'static FigureSpec> {
    FIGURES.iter().find(|f| f.id == id)
}
