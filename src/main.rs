//! The `sleigh` command line (documented in docs/cli.md).

mod cli;

fn main() {
    std::process::exit(cli::main());
}
