//! The Lorenz system defined outside the model crate, in a few lines, and
//! run through this crate's integrators.
//!
//! `cargo run -p chaos-analysis --example lorenz`

use analysis::{dopri5, rk4, Dopri5Options, OdeSystem, Rk4Options};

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
    fn jacobian(&self, _t: f64, x: &[f64; 3]) -> [[f64; 3]; 3] {
        let [x, y, z] = *x;
        [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - z, -1.0, -x],
            [y, x, -self.beta],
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
        20.0,
        &Rk4Options {
            dt: 1e-3,
            sample_every: 1000,
            ..Default::default()
        },
    )?;
    let adaptive = dopri5(
        &lorenz,
        0.0,
        x0,
        20.0,
        &Dopri5Options {
            sample_dt: 1.0,
            ..Default::default()
        },
    )?;
    println!("{:>5} {:>12} {:>12}", "t", "x (RK4)", "x (DOPRI5)");
    for ((t, a), b) in fixed.t.iter().zip(&fixed.x).zip(&adaptive.x) {
        println!("{t:5.1} {:12.6} {:12.6}", a[0], b[0]);
    }
    println!(
        "max Jacobian error vs finite differences: {:.1e}",
        analysis::jacobian_error(&lorenz, 0.0, &x0)
    );
    Ok(())
}
