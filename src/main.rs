//! The `lcrpim` command line (see [`cli`]).

mod cli;

#[global_allocator]
static ALLOCATOR: tikv_jemallocator::Jemalloc = tikv_jemallocator::Jemalloc;

fn main() -> std::process::ExitCode {
    // Output piped into a reader that stops early (`| head`) ends the
    // process quietly, as for other Unix tools, instead of a panic on the
    // failed write.
    #[cfg(unix)]
    // SAFETY: setting the disposition of SIGPIPE to its default before any
    // thread starts has no other effect.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    cli::main()
}
