//! `hpr-validate`: compare hpr's whole flights with reference results.
//!
//! `hpr-validate rocketpy --cases DIR [--json | --markdown] [--dump-flights OUT]` flies every
//! RocketPy case in DIR (reading the motor and drag files it names relative to DIR's parent)
//! and prints each metric beside RocketPy's; the exit code is 1 when a scored metric fails and
//! 2 when a case cannot be compared (a file missing, or not what RocketPy flew). With
//! `--dump-flights OUT`, each converted flight is written to OUT as
//! `<case>_<variant>.flight.json`, which `hpr fly FILE` flies. A case or variant that cannot be
//! compared is a line naming the field and the reason (on stderr), the others still fly, and the
//! exit code is then 2.
//!
//! `hpr-validate rocketpy --cases DIR --drag computed [--json]` flies every case on hpr's own
//! aerodynamics and puts its apogee beside RocketPy's on the drag the example ships, and the
//! measured one where DIR has `measured_data_summary.json` (reported, not scored); `convert
//! --drag computed` writes those flights.
//!
//! `hpr-validate real-flights --cases DIR [--json | --markdown] [--computed-drag]` puts hpr's
//! apogee beside RocketPy's and the measured one for every case with a measured apogee
//! (`docs/real-flights.md`).
//!
//! `hpr-validate convert --cases DIR --out OUT [--drag computed]` writes every flight the cases
//! in DIR describe (each drag variant, or hpr's computed aerodynamics, on each environment) to
//! OUT as `<case>_<variant>.flight.json` without flying them: RocketPy's results need not be
//! there (`side_by_side.py` flies them beside RocketPy on any folder of cases).
//!
//! `hpr-validate openrocket --cases DIR [--json | --markdown]` builds every OpenRocket design in
//! DIR/aero, puts hpr's coefficients beside OpenRocket's at every row of its table and flies its
//! calm flight (motors from DIR/motors); the exit code is 1 when a bar of issue 10 fails.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};
use hpr_validate::real::{self, DragSource};
use hpr_validate::{convert, openrocket_report, report};

#[derive(Parser)]
#[command(name = "hpr-validate", about = "Whole flights of hpr against reference codes")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The drag the RocketPy cases fly.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum DragChoice {
    /// RocketPy's own (the whole-flight comparison).
    Declared,
    /// hpr's computed aerodynamics.
    Computed,
}

#[derive(Subcommand)]
enum Command {
    /// Fly RocketPy 1.13.0's example cases and compare with its results.
    Rocketpy {
        /// The directory of `<case>_inputs.json` and `<case>_<variant>.json` files.
        #[arg(long)]
        cases: PathBuf,
        /// One JSON object a line, per case and variant.
        #[arg(long, conflicts_with = "markdown")]
        json: bool,
        /// The Markdown of docs/validation.md.
        #[arg(long)]
        markdown: bool,
        /// Also write each converted flight to this directory as `<case>_<variant>.flight.json`
        /// (the JSON `hpr fly` reads; it holds the reference data, so keep it out of the
        /// repository). Not with `--drag computed`: `convert --drag computed` writes those.
        #[arg(long, value_name = "DIR")]
        dump_flights: Option<PathBuf>,
        /// `computed`: fly every case on hpr's own aerodynamics (no declared drag, the computed
        /// normal force) and put its apogee beside RocketPy's on the shipped drag and the
        /// measured one where the folder has it (reported, not scored).
        #[arg(long, value_enum, default_value_t = DragChoice::Declared)]
        drag: DragChoice,
    },
    /// hpr's apogee against the measured one and RocketPy's, for every case with a measured apogee.
    RealFlights {
        /// The directory of `<case>_inputs.json`, RocketPy's results and `measured_data_summary.json`.
        #[arg(long)]
        cases: PathBuf,
        /// One JSON object a line, per case and drag.
        #[arg(long, conflicts_with = "markdown")]
        json: bool,
        /// The Markdown of docs/real-flights.md.
        #[arg(long)]
        markdown: bool,
        /// Also fly hpr on its own drag computed from the geometry (`"drag": "computed"` rows).
        #[arg(long)]
        computed_drag: bool,
    },
    /// Convert every case of a folder to the flights it describes and write them, without flying.
    Convert {
        /// The directory of `<case>_inputs.json` (RocketPy's results need not be beside them).
        #[arg(long)]
        cases: PathBuf,
        /// Where to write each flight as `<case>_<variant>.flight.json` (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// `declared`: every drag variant the inputs declare (`<drag>_<env>`); `computed`: hpr's
        /// own aerodynamics in place of the declared drag (`computed_<env>`).
        #[arg(long, value_enum, default_value_t = DragChoice::Declared)]
        drag: DragChoice,
    },
    /// Compare hpr with OpenRocket 23.09 on its example designs: coefficients and calm flights.
    Openrocket {
        /// The OpenRocket reference folder (holding aero/, flights/ and motors/).
        #[arg(long)]
        cases: PathBuf,
        /// One JSON object a line: per design, Mach and α, and per flight.
        #[arg(long, conflicts_with = "markdown")]
        json: bool,
        /// The Markdown of docs/validation-openrocket.md.
        #[arg(long)]
        markdown: bool,
    },
}

fn run(cli: Cli) -> anyhow::Result<bool> {
    match cli.command {
        Command::Rocketpy { cases, json, markdown, drag: DragChoice::Computed, dump_flights } => {
            anyhow::ensure!(
                dump_flights.is_none(),
                "--dump-flights: not with --drag computed; `hpr-validate convert --drag computed` writes those flights"
            );
            let (rows, failures) = hpr_validate::computed::run(&cases)
                .with_context(|| format!("flying the cases in {} on computed aerodynamics", cases.display()))?;
            anyhow::ensure!(!rows.is_empty() || !failures.is_empty(), "no <case>_inputs.json in {}", cases.display());
            let mut out = std::io::stdout().lock();
            if json {
                for r in &rows {
                    writeln!(out, "{}", serde_json::to_string(r)?)?;
                }
                for f in &failures {
                    eprintln!("{f}");
                }
            } else {
                let _ = markdown;
                write!(out, "{}", hpr_validate::computed::markdown(&rows, &failures))?;
            }
            out.flush()?;
            anyhow::ensure!(failures.is_empty(), "{} cases could not be flown", failures.len());
            Ok(true)
        }
        Command::Rocketpy { cases, json, markdown, dump_flights, .. } => {
            if let Some(d) = &dump_flights {
                std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
            }
            let run = hpr_validate::run_report(&cases, dump_flights.as_deref())
                .with_context(|| format!("comparing the cases in {}", cases.display()))?;
            for f in &run.failures {
                eprintln!("{f}");
            }
            let all = run.comparisons;
            anyhow::ensure!(
                !all.is_empty() || !run.failures.is_empty(),
                "no <case>_inputs.json with variants in {}",
                cases.display()
            );
            // Written through one locked handle, so that a closed pipe is an error, not a panic.
            let mut out = std::io::stdout().lock();
            if json {
                for c in &all {
                    writeln!(out, "{}", serde_json::to_string(c)?)?;
                }
            } else if markdown {
                write!(out, "{}", report::markdown(&all))?;
            } else {
                for c in &all {
                    writeln!(out, "{}", report::table(c))?;
                }
            }
            out.flush()?;
            anyhow::ensure!(run.failures.is_empty(), "{} case variants could not be compared", run.failures.len());
            Ok(all.iter().all(|c| c.passes()))
        }
        Command::RealFlights { cases, json, markdown, computed_drag } => {
            let mut drags = vec![DragSource::Shipped];
            if computed_drag {
                drags.push(DragSource::Computed);
            }
            let (rows, failures) =
                real::run(&cases, &drags).with_context(|| format!("flying the real flights in {}", cases.display()))?;
            anyhow::ensure!(
                !rows.is_empty() || !failures.is_empty(),
                "no case with a measured apogee in {}",
                cases.display()
            );
            let mut out = std::io::stdout().lock();
            if json {
                for r in &rows {
                    writeln!(out, "{}", serde_json::to_string(r)?)?;
                }
                for f in &failures {
                    eprintln!("{f}");
                }
                for s in real::summaries(&rows) {
                    eprintln!("{}", serde_json::to_string(&s)?);
                }
            } else if markdown {
                write!(out, "{}", real::markdown(&rows, &failures))?;
            } else {
                write!(out, "{}", real::plain_table(&rows, &failures))?;
            }
            out.flush()?;
            anyhow::ensure!(failures.is_empty(), "{} cases could not be flown", failures.len());
            Ok(true)
        }
        Command::Convert { cases, out, drag } => {
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            let drag = match drag {
                DragChoice::Declared => convert::Drag::Declared,
                DragChoice::Computed => convert::Drag::Computed,
            };
            let (written, failures) = convert::run(&cases, drag, &out)
                .with_context(|| format!("converting the cases in {}", cases.display()))?;
            anyhow::ensure!(
                !written.is_empty() || !failures.is_empty(),
                "no <case>_inputs.json in {}",
                cases.display()
            );
            let mut stdout = std::io::stdout().lock();
            for w in &written {
                writeln!(stdout, "{}", out.join(format!("{w}.flight.json")).display())?;
            }
            stdout.flush()?;
            for f in &failures {
                match &f.variant {
                    Some(v) => eprintln!("{} {v}: not converted: {}", f.case, f.reason),
                    None => eprintln!("{}: not converted: {}", f.case, f.reason),
                }
            }
            anyhow::ensure!(failures.is_empty(), "{} cases or variants could not be converted", failures.len());
            Ok(true)
        }
        Command::Openrocket { cases, json, markdown } => {
            let all = hpr_validate::openrocket_compare::run_dir(&cases)
                .with_context(|| format!("comparing the designs in {}", cases.display()))?;
            anyhow::ensure!(!all.is_empty(), "no geometry files in {}/aero", cases.display());
            let mut out = std::io::stdout().lock();
            if json {
                for line in openrocket_report::json_lines(&all)? {
                    writeln!(out, "{line}")?;
                }
            } else if markdown {
                write!(out, "{}", openrocket_report::markdown(&all))?;
            } else {
                write!(out, "{}", openrocket_report::table(&all))?;
            }
            out.flush()?;
            Ok(openrocket_report::bars(&all).iter().all(|b| b.holds()))
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("hpr-validate: some scored metrics are outside their tolerance");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("hpr-validate: {e:#}");
            ExitCode::from(2)
        }
    }
}
