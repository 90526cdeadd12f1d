//! The `ekonte` command: a thin shell around [`ekonte::cli`].

/// mimalloc instead of the system allocator: checking and building make
/// many small allocations (the syntax tree, diagnostics, clips), where it
/// is measurably faster (see `benches/check_10k.sh`, `benches/build_bandai.sh`).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    ekonte::cli::main()
}
