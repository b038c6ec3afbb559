//! The `sleigh` command line (contract: shared/design/cli.md).

mod cli;

fn main() {
    std::process::exit(cli::main());
}
