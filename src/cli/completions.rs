//! `motus completions bash|zsh|fish` and `motus man`: generated from the command line's own
//! definition (clap), so they cannot fall out of step with it.

use clap::{Args, CommandFactory, ValueEnum};
use std::io::Write;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Shell {
    Bash,
    Zsh,
    Fish,
}

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for (the script is printed on standard output).
    #[arg(value_enum)]
    shell: Shell,
}

#[derive(Debug, Args)]
pub struct ManArgs {}

pub fn completions(args: &CompletionsArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let mut command = super::Cli::command();
    let shell = match args.shell {
        Shell::Bash => clap_complete::Shell::Bash,
        Shell::Zsh => clap_complete::Shell::Zsh,
        Shell::Fish => clap_complete::Shell::Fish,
    };
    let mut text = Vec::new();
    clap_complete::generate(shell, &mut command, "motus", &mut text);
    out.write_all(&text)?;
    Ok(0)
}

/// The man page (roff) of motus and its subcommands, one after the other.
pub fn man(_args: &ManArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let command = super::Cli::command();
    let mut text = Vec::new();
    clap_mangen::Man::new(command.clone()).render(&mut text)?;
    for sub in command.get_subcommands().filter(|s| s.get_name() != "help") {
        let name = format!("motus-{}", sub.get_name());
        clap_mangen::Man::new(sub.clone().bin_name(name.clone())).title(name).render(&mut text)?;
    }
    out.write_all(&text)?;
    Ok(0)
}
