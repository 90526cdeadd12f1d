//! The `ekonte` command: a thin shell around [`ekonte::cli`].

fn main() -> std::process::ExitCode {
    ekonte::cli::main()
}
