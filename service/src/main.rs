//! `hpr`: fly a rocket from a JSON description (or an embedded example) and print NDJSON; run
//! a Monte Carlo sweep locally; or serve both over HTTP.

use std::io::{BufWriter, Write};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use hpr_service::{examples, output, stream, wire::Flight};

#[derive(Parser)]
#[command(name = "hpr", version, about = "Six-degree-of-freedom flight simulation of high-power rockets")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum Format {
    /// One JSON object a line: events, rows, and the summary last.
    Ndjson,
    /// A CSV table of the rows and events.
    Csv,
    /// A GeoJSON FeatureCollection: pad, track, events, apogee, landing.
    Geojson,
    /// KML for Google Earth: the same, heights above sea level.
    Kml,
    /// An SVG picture of height, speed and acceleration against time.
    Svg,
    /// Only the summary, pretty-printed JSON.
    Summary,
}

impl Format {
    fn output(self) -> Option<output::Format> {
        match self {
            Format::Ndjson => Some(output::Format::Ndjson),
            Format::Csv => Some(output::Format::Csv),
            Format::Geojson => Some(output::Format::Geojson),
            Format::Kml => Some(output::Format::Kml),
            Format::Svg => Some(output::Format::Svg),
            Format::Summary => None,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Fly one flight and print its events, rows and summary as NDJSON.
    Fly {
        /// The flight description (JSON).
        file: Option<std::path::PathBuf>,
        /// Fly an embedded example instead (see `hpr examples`).
        #[arg(long, conflicts_with = "file")]
        example: Option<String>,
        /// Seconds between rows; 0 for none.
        #[arg(long, default_value_t = 0.1)]
        rows_every: f64,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Ndjson)]
        format: Format,
        /// Units of the summary and the SVG plots (the other formats stay SI).
        #[arg(long, value_enum, default_value_t = output::Units::Si)]
        units: output::Units,
        /// The most rows a flight may print.
        #[arg(long, default_value_t = 1_000_000)]
        max_rows: u64,
    },
    /// List the embedded examples.
    Examples,
    /// Print an embedded example's JSON, to start from.
    Example {
        /// Its name.
        name: String,
    },
    /// Run a Monte Carlo sweep (the body of `POST /sweeps`) and print its NDJSON.
    Sweep {
        /// The sweep description (JSON): `flight` or `example`, `runs`, `seed`, `dispersion`.
        file: std::path::PathBuf,
        /// Worker threads (0: one per core). The output is the same for any number.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Runs flown together between two writes (does not change the output).
        #[arg(long, default_value_t = 64)]
        batch: u64,
        /// No progress bar, even on a terminal.
        #[arg(long)]
        quiet: bool,
        /// Output format (default: the file's `output.format`, else ndjson).
        #[arg(long, value_enum)]
        format: Option<output::Format>,
        /// Units of the SVG picture (default: the file's `output.units`).
        #[arg(long, value_enum)]
        units: Option<output::Units>,
    },
    /// Serve the HTTP API (settings from flags or HPR_* environment variables).
    Serve {
        #[command(flatten)]
        settings: hpr_service::server::Settings,
    },
}

fn sweep(
    file: std::path::PathBuf,
    threads: usize,
    batch: u64,
    quiet: bool,
    format: Option<output::Format>,
    units: Option<output::Units>,
) -> Result<(), String> {
    use hpr_service::request::{parse_body, FlightLimits};
    use hpr_service::sweep::{run_sweep, NoHooks, SweepLimits, SweepRequest};
    use std::io::IsTerminal;
    let text = std::fs::read(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    let req: SweepRequest = parse_body(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let plan = req
        .check(&SweepLimits { max_runs: u64::MAX, flight: FlightLimits::default() })
        .map_err(|e| format!("{}: {e}", file.display()))?;
    let plan = plan.with_format(format.unwrap_or(req.output.format), units.unwrap_or(req.output.units));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
    let bar = !quiet && std::io::stderr().is_terminal();
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let total = plan.runs;
    let t0 = std::time::Instant::now();
    let mut writer = plan.writer();
    let result = run_sweep(&plan, &pool, batch, &|| false, &NoHooks, &mut *writer, |chunk, done| {
        out.write_all(&chunk).map_err(|e| format!("output: {e}"))?;
        if bar {
            const W: u64 = 30;
            let filled = (done * W / total.max(1)) as usize;
            eprint!(
                "\r[{}{}] {done}/{total} runs, {:.1} s",
                "#".repeat(filled),
                " ".repeat(W as usize - filled),
                t0.elapsed().as_secs_f64()
            );
        }
        Ok(())
    });
    if bar {
        eprintln!();
    }
    out.flush().map_err(|e| e.to_string())?;
    result.map(|_| ()).map_err(|e| format!("sweep failed: {e}"))
}

fn serve(settings: hpr_service::server::Settings) -> Result<(), String> {
    use hpr_service::server::{init_logging, serve, AppState};
    init_logging(settings.log_json);
    let io_threads = settings.io_threads.max(1);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(io_threads)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    rt.block_on(async move {
        let state = AppState::new(settings.clone()).map_err(|e| e.to_string())?;
        let listener =
            tokio::net::TcpListener::bind(settings.addr).await.map_err(|e| format!("{}: {e}", settings.addr))?;
        let addr = listener.local_addr().map_err(|e| e.to_string())?;
        let shown = serde_json::to_string(&settings).expect("settings serialize");
        tracing::info!(settings = %shown, pool_threads = state.pool_threads(), "settings");
        eprintln!("hpr: settings {shown} (flight pool: {} threads)", state.pool_threads());
        eprintln!("hpr: listening on {addr}");
        let signal = async {
            let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
                .expect("a SIGTERM handler installs");
            tokio::select! {
                _ = term.recv() => {}
                _ = tokio::signal::ctrl_c() => {}
            }
        };
        serve(listener, state, signal).await.map_err(|e| e.to_string())?;
        tracing::info!("stopped");
        Ok(())
    })
}

fn load(file: Option<std::path::PathBuf>, example: Option<String>) -> Result<Flight, String> {
    let (text, what) = match (file, example) {
        (Some(path), None) => (
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?,
            path.display().to_string(),
        ),
        (None, Some(name)) => (
            examples::text(&name)
                .ok_or_else(|| format!("no example named {name:?}; `hpr examples` lists them"))?
                .to_string(),
            format!("example {name}"),
        ),
        _ => return Err("give a flight file or --example NAME".into()),
    };
    Flight::from_json(&text).map_err(|e| format!("{what}: invalid flight JSON: {e}"))
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Examples => {
            for (name, about, _) in examples::EXAMPLES {
                println!("{name}\t{about}");
            }
            Ok(())
        }
        Command::Example { name } => {
            let text =
                examples::text(&name).ok_or_else(|| format!("no example named {name:?}; `hpr examples` lists them"))?;
            print!("{text}");
            Ok(())
        }
        Command::Sweep { file, threads, batch, quiet, format, units } => {
            sweep(file, threads, batch, quiet, format, units)
        }
        Command::Serve { settings } => serve(settings),
        Command::Fly { file, example, rows_every, format, units, max_rows } => {
            let flight = load(file, example)?;
            let sim = flight.build().map_err(|e| format!("invalid flight: {e}"))?;
            if !(rows_every >= 0.0 && rows_every.is_finite()) {
                return Err("--rows-every: must be a finite number of seconds, 0 for none".into());
            }
            let rows = if format == Format::Summary || rows_every == 0.0 { None } else { Some(rows_every) };
            let stdout = std::io::stdout();
            let mut out = BufWriter::new(stdout.lock());
            match format.output() {
                None => {
                    let summary = stream::summary(&sim).map_err(|e| format!("flight failed: {e}"))?;
                    writeln!(out, "{}", output::units::pretty(&summary, units)).map_err(|e| e.to_string())?;
                }
                Some(f) => {
                    if units != output::Units::Si && f != output::Format::Svg {
                        return Err("--units imperial: for --format summary and svg; the data formats stay SI".into());
                    }
                    let ctx = output::FlightContext { units, ..output::FlightContext::of(&sim) };
                    let mut writer = f.flight_writer(ctx);
                    if let Err(e) = stream::fly_to(&sim, rows, max_rows, &mut *writer, &mut out) {
                        out.flush().ok();
                        return Err(format!("flight failed: {e}"));
                    }
                }
            }
            out.flush().map_err(|e| e.to_string())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("hpr: {msg}");
            ExitCode::FAILURE
        }
    }
}
