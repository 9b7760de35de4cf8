//! `cargo xtask` entry point.

use figures::FigureError;
use xtask::{Report, XtaskError};

fn main() {
    xtask::resources::start();
    xtask::cancel::install_handler();
    let result = xtask::run(std::env::args_os());
    xtask::resources::report();
    // a SIGINT or SIGTERM ends the process with 128 + the signal, even if
    // it arrived during the final writes and the run completed
    if let Some(code) = xtask::cancel::exit_code() {
        match &result {
            Err(
                XtaskError::Figure {
                    error: FigureError::Cancelled,
                    ..
                }
                | XtaskError::Audit(FigureError::Cancelled),
            )
            | Ok(_) => {}
            Err(e) => eprintln!("error: {e}"),
        }
        eprintln!(
            "cancelled: finished files were kept (and are listed in the manifest); \
             nothing partial was written"
        );
        std::process::exit(code);
    }
    match result {
        Ok(Report::Figures(r)) => {
            eprintln!(
                "wrote {} artifacts under {}",
                r.produced.len(),
                r.out.display()
            );
        }
        Ok(Report::Audit(r)) => {
            let (best, n) = r.audit.most_consistent();
            eprintln!(
                "audit written: {} (most consistent variant: {best}, {n} claims reproduced)",
                r.files[0].display()
            );
        }
        Ok(Report::Check(r)) => {
            println!(
                "fresh: {} committed files under figures/ and paper/ are what the committed \
                 code produces (manifest compared without seconds and git_revision)",
                r.compared
            );
        }
        Ok(Report::Plane(r)) => {
            eprintln!(
                "wrote shard {} ({} points) to {} in {:.1} s (manifest {})",
                r.shard,
                r.points,
                r.out.display(),
                r.seconds,
                r.manifest.display()
            );
        }
        Ok(Report::Curves(r)) => {
            eprintln!(
                "{} curve(s), {} codimension-two point(s), in {:.1} s:",
                r.curves, r.codim2, r.seconds
            );
            for f in &r.files {
                eprintln!("  {}", f.display());
            }
        }
        Ok(Report::Basins(r)) => {
            let what = match (r.shard, r.attractors) {
                (Some(s), _) => format!("shard {s}"),
                (None, Some(a)) => format!("the map ({a} attractor(s))"),
                (None, None) => "the map".to_string(),
            };
            eprintln!(
                "wrote {what}, {} points, to {} in {:.1} s",
                r.points,
                r.out.display(),
                r.seconds
            );
        }
        Ok(Report::Stability(r)) => {
            let what = match (r.shard, r.attractors) {
                (Some(s), _) => format!("shard {s}"),
                (None, Some(a)) => format!("the continuation ({a} attractor(s))"),
                (None, None) => "the continuation".to_string(),
            };
            eprintln!(
                "wrote {what}, {} values × {} draws, to {} in {:.1} s",
                r.values,
                r.draws,
                r.out.display(),
                r.seconds
            );
        }
        Ok(Report::Merge(r)) => {
            eprintln!(
                "merged {} shard(s), {} points, into {}",
                r.shards,
                r.points,
                r.out.display()
            );
            match &r.manifest {
                Ok(m) => eprintln!("manifest (shard times summed): {}", m.display()),
                Err(why) => eprintln!("{why}"),
            }
        }
        Ok(Report::Classify(r)) => println!("{}", r.text),
        Err(XtaskError::Usage(e)) => {
            // help and version are "errors" to clap; print them its way
            let code = e.exit_code();
            let _ = e.print();
            std::process::exit(code);
        }
        Err(
            XtaskError::Figure {
                error: FigureError::Cancelled,
                ..
            }
            | XtaskError::Audit(FigureError::Cancelled),
        ) => {
            eprintln!("cancelled: finished files were kept; nothing partial was written");
            std::process::exit(130);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(e.exit_code());
        }
    }
}
