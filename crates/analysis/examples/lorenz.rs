//! The Lorenz system defined outside the workspace's model crate in a few
//! lines, with only its right-hand side, and run through this crate:
//! both integrators, then the Lyapunov spectrum through the
//! finite-difference adapter (no Jacobian written).
//!
//! `cargo run --release -p chaos-analysis --example lorenz`

use analysis::{
    Dopri5Options, FiniteDifference, LyapunovOptions, OdeSystem, Rk4Options, dopri5,
    kaplan_yorke_dimension, lyapunov_spectrum, rk4,
};

struct Lorenz {
    sigma: f64,
    rho: f64,
    beta: f64,
}

impl OdeSystem<3> for Lorenz {
    fn rhs(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
        let [x, y, z] = *x;
        [
            self.sigma * (y - x),
            x * (self.rho - z) - y,
            x * y - self.beta * z,
        ]
    }
}

fn main() -> Result<(), analysis::AnalysisError> {
    let lorenz = Lorenz {
        sigma: 10.0,
        rho: 28.0,
        beta: 8.0 / 3.0,
    };
    let x0 = [1.0, 1.0, 1.0];
    let fixed = rk4(
        &lorenz,
        0.0,
        x0,
        &Rk4Options {
            duration: 20.0,
            dt: 1e-3,
            sample_dt: 1.0,
            ..Default::default()
        },
    )?;
    let adaptive = dopri5(
        &lorenz,
        0.0,
        x0,
        &Dopri5Options {
            duration: 20.0,
            sample_dt: 1.0,
            ..Default::default()
        },
    )?;
    println!("{:>5} {:>12} {:>12}", "t", "x (RK4)", "x (DOPRI5)");
    for ((t, a), b) in fixed.t.iter().zip(&fixed.x).zip(&adaptive.x) {
        println!("{t:5.1} {:12.6} {:12.6}", a[0], b[0]);
    }

    let opts = LyapunovOptions {
        averaging: 5000.0,
        ..Default::default()
    };
    let run = lyapunov_spectrum(&FiniteDifference::new(lorenz), 0.0, x0, &opts)?;
    let s = run.spectrum().expect("Lorenz stays bounded");
    println!(
        "Lyapunov spectrum (finite-difference Jacobian, T = {}):",
        s.averaging_time
    );
    for (l, u) in s.exponents.iter().zip(&s.uncertainty) {
        println!("  {l:9.4} ± {u:.4}");
    }
    println!(
        "Kaplan–Yorke dimension {:.4}",
        kaplan_yorke_dimension(&s.exponents)?
    );
    Ok(())
}
