//! `hpr`: fly a rocket from a JSON description (or an embedded example) and print NDJSON; run
//! a Monte Carlo sweep locally; or serve both over HTTP.

use std::io::{BufWriter, Write};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use hpr_service::{examples, output, stream, wire::Flight};

/// The largest input file read by default, bytes: far above any flight or sweep description
/// (the examples are 3 KB; a 10,000-point drag table is about 300 KB), far below a memory
/// problem.
const DEFAULT_MAX_INPUT_BYTES: u64 = 16 << 20;

/// Why a command stopped.
enum Failure {
    /// stdout's reader went away (`hpr fly ... | head -1`): nothing more is wanted, so the
    /// command ends quietly and successfully.
    ClosedPipe,
    /// A message for stderr, and exit code 1.
    Message(String),
}

impl From<String> for Failure {
    fn from(m: String) -> Self {
        Failure::Message(m)
    }
}

impl From<&str> for Failure {
    fn from(m: &str) -> Self {
        Failure::Message(m.to_string())
    }
}

/// An error writing stdout: a closed pipe, or a message naming the output.
fn output_error(e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure::ClosedPipe
    } else {
        Failure::Message(format!("output: {e}"))
    }
}

/// Reads a file of at most `max` bytes, refusing a larger one before reading it.
fn read_limited(path: &std::path::Path, max: u64) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let what = path.display();
    let file = std::fs::File::open(path).map_err(|e| format!("{what}: {e}"))?;
    let mut text = Vec::new();
    // `take` bounds the read even where the length is unknown (a pipe, a growing file).
    file.take(max.saturating_add(1)).read_to_end(&mut text).map_err(|e| format!("{what}: {e}"))?;
    if text.len() as u64 > max {
        return Err(format!("{what}: larger than {max} bytes (--max-input-bytes)"));
    }
    Ok(text)
}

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

// One value, parsed once at start: the size of `Serve`'s settings costs nothing.
#[allow(clippy::large_enum_variant)]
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
        /// The site's limits (JSON: `waiver`, `ceiling`, `keep_out`, as a request's `limits`):
        /// the summary says whether the flight stayed inside.
        #[arg(long)]
        limits: Option<std::path::PathBuf>,
        /// The most rows a flight may print.
        #[arg(long, default_value_t = 1_000_000)]
        max_rows: u64,
        /// The largest flight file read, bytes.
        #[arg(long, default_value_t = DEFAULT_MAX_INPUT_BYTES)]
        max_input_bytes: u64,
    },
    /// Print the rocket's aerodynamic coefficients against Mach and angle of attack as NDJSON
    /// (the body of `POST /aerodynamics`'s answer): a stability line, any warning lines, then
    /// a coefficients line per Mach number and angle. Warnings also go to stderr.
    Aero {
        /// The flight description (JSON).
        file: Option<std::path::PathBuf>,
        /// Tabulate an embedded example instead (see `hpr examples`).
        #[arg(long, conflicts_with = "file")]
        example: Option<String>,
        /// Mach numbers, comma-separated, each in [0, 5) (default 0.05 … 3).
        #[arg(long, value_delimiter = ',')]
        mach: Vec<f64>,
        /// Angles of attack, degrees, comma-separated, each in [0, 90] (default 0 and 2).
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        alpha_deg: Vec<f64>,
        /// The largest flight file read, bytes.
        #[arg(long, default_value_t = DEFAULT_MAX_INPUT_BYTES)]
        max_input_bytes: u64,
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
        /// The largest sweep file read, bytes.
        #[arg(long, default_value_t = DEFAULT_MAX_INPUT_BYTES)]
        max_input_bytes: u64,
    },
    /// Print the SHA-256 of an API key read from stdin, for HPR_API_KEYS or HPR_API_KEYS_FILE
    /// (the server stores only hashes).
    HashKey,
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
    max_input: u64,
) -> Result<(), Failure> {
    use hpr_service::request::{parse_body, FlightLimits};
    use hpr_service::sweep::{run_sweep, NoHooks, SweepLimits, SweepRequest, SweepStop};
    use std::io::IsTerminal;
    let text = read_limited(&file, max_input)?;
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
    let mut closed = false;
    let mut writer = plan.writer();
    let result = run_sweep(&plan, &pool, batch, &|| false, &NoHooks, &mut *writer, |chunk, done| {
        out.write_all(&chunk).map_err(|e| {
            closed |= e.kind() == std::io::ErrorKind::BrokenPipe;
            e.to_string()
        })?;
        if bar {
            const W: u64 = 30;
            let filled = (done * W / total.max(1)) as usize;
            // A progress bar that cannot be drawn is no reason to stop the sweep.
            let _ = write!(
                std::io::stderr(),
                "\r[{}{}] {done}/{total} runs, {:.1} s",
                "#".repeat(filled),
                " ".repeat(W as usize - filled),
                t0.elapsed().as_secs_f64()
            );
        }
        Ok(())
    });
    if bar {
        let _ = writeln!(std::io::stderr());
    }
    // The sweep's error line (if any) was written by `run_sweep`.
    match result {
        Ok(_) => out.flush().map_err(output_error),
        Err(_) if closed => Err(Failure::ClosedPipe),
        Err(SweepStop::Sink { reason }) => Err(Failure::Message(format!("output: {reason}"))),
        Err(e) => {
            out.flush().ok();
            Err(Failure::Message(format!("sweep failed: {e}")))
        }
    }
}

fn serve(settings: hpr_service::server::Settings) -> Result<(), Failure> {
    use hpr_service::server::{init_logging, serve, AppState};
    // Bad settings are refused before anything starts, each with its variable and the reason.
    settings.check().map_err(|e| format!("settings: {e}"))?;
    init_logging(settings.log_json);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(settings.io_threads)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    let r: Result<(), String> = rt.block_on(async move {
        let listener =
            tokio::net::TcpListener::bind(settings.addr).await.map_err(|e| format!("{}: {e}", settings.addr))?;
        let addr = listener.local_addr().map_err(|e| e.to_string())?;
        let state = AppState::new(settings.clone()).map_err(|e| e.to_string())?;
        let shown = settings.shown();
        tracing::info!(settings = %shown, pool_threads = state.pool_threads(), "settings");
        let mut err = std::io::stderr();
        let _ = writeln!(err, "hpr: settings {shown} (sweep pool: {} threads)", state.pool_threads());
        if let Some(keys) = &state.0.keys {
            let _ = writeln!(
                err,
                "hpr: API keys required on every route but /healthz, /readyz and the docs: {}",
                keys.names().join(", ")
            );
        }
        for warning in settings.warnings() {
            tracing::warn!("{warning}");
            let _ = writeln!(err, "hpr: warning: {warning}");
        }
        let _ = writeln!(err, "hpr: listening on {addr}");
        let signal = async {
            match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
                Ok(mut term) => {
                    tokio::select! {
                        _ = term.recv() => {}
                        _ = tokio::signal::ctrl_c() => {}
                    }
                }
                Err(_) => {
                    let _ = tokio::signal::ctrl_c().await;
                }
            }
        };
        serve(listener, state, signal).await.map_err(|e| e.to_string())?;
        tracing::info!("stopped");
        Ok(())
    });
    // The drain has its own limit; whatever is left is not waited for.
    rt.shutdown_timeout(std::time::Duration::from_secs(1));
    r.map_err(Failure::Message)
}

fn load(file: Option<std::path::PathBuf>, example: Option<String>, max_input: u64) -> Result<Flight, String> {
    let (text, what) = match (file, example) {
        (Some(path), None) => (
            String::from_utf8(read_limited(&path, max_input)?)
                .map_err(|_| format!("{}: not UTF-8 text", path.display()))?,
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

fn run(cli: Cli) -> Result<(), Failure> {
    let stdout = std::io::stdout();
    match cli.command {
        Command::Examples => {
            let mut out = BufWriter::new(stdout.lock());
            for (name, about, _) in examples::EXAMPLES {
                writeln!(out, "{name}\t{about}").map_err(output_error)?;
            }
            out.flush().map_err(output_error)
        }
        Command::Example { name } => {
            let text = examples::text(&name).ok_or_else(|| {
                format!("no example named {:?}; `hpr examples` lists them", hpr_service::request::clip(&name, 64))
            })?;
            let mut out = stdout.lock();
            out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(output_error)
        }
        Command::Sweep { file, threads, batch, quiet, format, units, max_input_bytes } => {
            sweep(file, threads, batch, quiet, format, units, max_input_bytes)
        }
        Command::Serve { settings } => serve(settings),
        Command::Aero { file, example, mach, alpha_deg, max_input_bytes } => {
            let flight = load(file, example, max_input_bytes)?;
            let or_default = |v: Vec<f64>, d: &[f64]| if v.is_empty() { d.to_vec() } else { v };
            let table = hpr_service::aero::AeroTable::new(
                &flight,
                or_default(mach, &hpr_service::aero::DEFAULT_MACH),
                or_default(alpha_deg, &hpr_service::aero::DEFAULT_ALPHA_DEG),
            )
            .map_err(|e| format!("invalid flight or table: {e}"))?;
            for w in table.warnings() {
                eprintln!("hpr: warning: {}", w.message);
            }
            let mut out = BufWriter::new(stdout.lock());
            out.write_all(table.ndjson().as_bytes()).map_err(output_error)?;
            out.flush().map_err(output_error)
        }
        Command::HashKey => {
            let mut key = String::new();
            std::io::stdin().read_line(&mut key).map_err(|e| format!("stdin: {e}"))?;
            let key = key.trim_end_matches(['\n', '\r']);
            if key.len() < 16 {
                return Err("a key of at least 16 characters, on stdin".into());
            }
            let mut out = stdout.lock();
            writeln!(out, "{}", hpr_service::server::auth::hash_hex(key)).map_err(output_error)
        }
        Command::Fly { file, example, rows_every, format, units, limits, max_rows, max_input_bytes } => {
            let flight = load(file, example, max_input_bytes)?;
            let sim = flight.build().map_err(|e| format!("invalid flight: {e}"))?;
            // The design's warnings also on stderr (the stream carries them as lines).
            for w in sim.design_warnings() {
                eprintln!("hpr: warning: {}", w.message);
            }
            let zones = match limits {
                None => None,
                Some(path) => {
                    let text = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                    let spec: hpr_service::limits::LimitsSpec =
                        hpr_service::request::parse_body(&text).map_err(|e| format!("{}: {e}", path.display()))?;
                    Some(spec.check("limits", &sim.env.earth).map_err(|e| format!("{}: {e}", path.display()))?)
                }
            };
            if !(rows_every == 0.0 || (rows_every >= hpr_engine::sim::MIN_ROW_INTERVAL_S && rows_every.is_finite())) {
                return Err("--rows-every: must be 0 (no rows) or a finite number of seconds, at least 1e-6".into());
            }
            let rows = if format == Format::Summary || rows_every == 0.0 { None } else { Some(rows_every) };
            let mut out = BufWriter::new(stdout.lock());
            match format.output() {
                None => {
                    let summary = stream::summary(&sim).map_err(|e| format!("flight failed: {e}"))?;
                    writeln!(out, "{}", output::units::pretty(&summary, units)).map_err(output_error)?;
                    if let Some(z) = &zones {
                        let v = serde_json::to_string_pretty(&z.verdict(&summary)).expect("a verdict serializes");
                        writeln!(out, "{v}").map_err(output_error)?;
                    }
                }
                Some(f) => {
                    if units != output::Units::Si && f != output::Format::Svg {
                        return Err("--units imperial: for --format summary and svg; the data formats stay SI".into());
                    }
                    let ctx = output::FlightContext { units, zones, ..output::FlightContext::of(&sim) };
                    let mut writer = f.flight_writer(ctx);
                    // The sink keeps the write's error, so that a closed pipe is told from a
                    // flight that failed.
                    let mut write_error = None;
                    let result = stream::fly(&sim, rows, max_rows, &mut *writer, &|| None, |chunk| {
                        if write_error.is_some() {
                            return Err("output failed".into());
                        }
                        out.write_all(&chunk).map_err(|e| {
                            let msg = e.to_string();
                            write_error = Some(e);
                            msg
                        })
                    });
                    if let Some(e) = write_error {
                        return Err(output_error(e));
                    }
                    if let Err(e) = result {
                        out.flush().ok();
                        return Err(Failure::Message(format!("flight failed: {e}")));
                    }
                }
            }
            out.flush().map_err(output_error)
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Message(msg)) => {
            // stderr may be closed too; there is nowhere left to say so.
            let _ = writeln!(std::io::stderr(), "hpr: {msg}");
            ExitCode::FAILURE
        }
    }
}
