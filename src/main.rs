//! The `sleigh` command line (documented in docs/cli.md); the commands are `sleigh::cli`.

fn main() {
    std::process::exit(sleigh::cli::main());
}
