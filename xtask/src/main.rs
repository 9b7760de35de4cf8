//! `cargo xtask` entry point.

fn main() {
    xtask::cancel::install_handler();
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
        Err(xtask::XtaskError::Figure {
            error: figures::FigureError::Cancelled,
            ..
        }) => {
            eprintln!("cancelled: finished files were kept; nothing partial was written");
            std::process::exit(130);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(e.exit_code());
        }
    }
}
