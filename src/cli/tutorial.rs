//! `blinn-phong tutorial verbatim`: the tutorial's shaders as printed, compiled on the
//! driver, corrected one error at a time until they link.

use std::process::ExitCode;

use clap::{Args, Subcommand};

use crate::Result;
use crate::gl::{DeviceSelector, HeadlessContext};
use crate::pipeline::tutorial::verbatim::{self, CORRECTIONS};

#[derive(Args)]
pub(crate) struct TutorialArgs {
    #[command(subcommand)]
    command: TutorialCommand,
}

#[derive(Subcommand)]
enum TutorialCommand {
    /// Compile the tutorial's shaders as printed (glsl/tutorial-verbatim/), print the
    /// driver's log, apply the correction that answers each error until the program links,
    /// and print the diff. Exit code 1 when it does not link.
    Verbatim,
}

pub(crate) fn run(args: &TutorialArgs, device: &DeviceSelector) -> Result<ExitCode> {
    match args.command {
        TutorialCommand::Verbatim => run_verbatim(device),
    }
}

fn run_verbatim(device: &DeviceSelector) -> Result<ExitCode> {
    let ctx = HeadlessContext::new(device)?;
    let info = ctx.info();
    println!("driver: {} ({})", info.renderer, info.version);
    let outcome = verbatim::correct(ctx.gl());
    for (n, a) in outcome.attempts.iter().enumerate() {
        let what = match a.stage {
            Some(stage) => format!("the {stage} shader does not compile"),
            None if a.log.is_empty() => "the program links".to_owned(),
            None => "the program does not link".to_owned(),
        };
        println!("\ncompile {}: {what}", n + 1);
        for line in a.log.lines().filter(|l| !l.trim().is_empty()) {
            println!("    {line}");
        }
        if let Some(c) = a.applied {
            println!("  -> {} ({}): {}", c.id, c.kind.describe(), c.summary);
        } else if a.stage.is_some() {
            println!("  -> no correction answers this error");
        }
    }
    for c in &outcome.meaning {
        println!("\nthen {} ({}): {}", c.id, c.kind.describe(), c.summary);
    }
    println!(
        "\nthe corrected program {}",
        if outcome.linked {
            "links"
        } else {
            "does not link"
        }
    );
    for c in CORRECTIONS.iter().filter(|c| c.edits.is_empty()) {
        println!("{} ({}): {}", c.id, c.kind.describe(), c.summary);
    }
    println!();
    print!(
        "{}",
        verbatim::unified_diff("shader.vert", verbatim::VERT, &outcome.vert)
    );
    print!(
        "{}",
        verbatim::unified_diff("shader.frag", verbatim::FRAG, &outcome.frag)
    );
    Ok(if outcome.linked {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
