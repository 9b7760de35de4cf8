//! `cargo xtask` entry point.

fn main() {
    match xtask::run(std::env::args_os()) {
        Ok(xtask::Report::Figures(r)) => {
            eprintln!(
                "wrote {} artifacts under {}",
                r.produced.len(),
                r.out.display()
            );
        }
        Err(xtask::XtaskError::Usage(e)) => {
            // help and version are "errors" to clap; print them its way
            let code = e.exit_code();
            let _ = e.print();
            std::process::exit(code);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(e.exit_code());
        }
    }
}
