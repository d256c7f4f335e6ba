//! The `walkedit` binary: a thin shell over the library.

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    walkedit::main_with_args(&args)
}
