//! Logging: `tracing` to stderr, filtered by `RUST_LOG` (default `info`), as JSON lines or as
//! text. Text has ANSI colours only when stderr is a terminal; what a client sent reaches a log
//! line only through `request::clip` (cut, control characters escaped), so no request can
//! forge a line or move a terminal's cursor.

use std::io::IsTerminal;

/// Sets up logging: `RUST_LOG` filters (default `info`); JSON lines on `json`.
pub fn init_logging(json: bool) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let b = tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr);
    let _ = if json {
        b.json().with_current_span(true).with_span_list(false).try_init()
    } else {
        b.with_ansi(std::io::stderr().is_terminal()).try_init()
    };
}
