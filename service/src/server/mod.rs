//! The HTTP front door (`hpr serve`): axum on tokio for the sockets; each single flight on a
//! thread of its own and sweeps on a rayon pool, so that neither a slow reader nor a sweep can
//! hold back another client's flight. Requests are checked before the 200 goes out (400 for
//! malformed JSON, 415 for a body not declared as JSON, 413 for an oversized one, 408 for one
//! that does not arrive in time, 422 with the field path for a wrong value or a sweep over its
//! budget, 503 with `Retry-After` when every slot is taken); then the work runs and its NDJSON
//! lines go through a bounded channel into the response body. The channel is the
//! backpressure: a slow reader holds its own work back, and a reader that takes nothing for
//! `HPR_SEND_TIMEOUT_S` loses its stream. A deadline, the client leaving or the shutdown stop
//! the work at its next integrator step; the stream then ends with an error line. See
//! docs/service.md for every limit and docs/decisions/0018-service-budgets-and-isolation.md.

pub mod auth;
pub mod conn;
pub mod error;
mod log;
pub mod metrics;
pub mod openapi;
pub mod work;

use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::body::{Body, Bytes};
use axum::extract::{Path, State};
use axum::http::{header, HeaderMap, HeaderValue, Method, Request, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::Serialize;
use tokio::sync::{mpsc, oneshot, OwnedSemaphorePermit, Semaphore};
use tokio_util::sync::CancellationToken;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::request_id::{MakeRequestId, PropagateRequestIdLayer, RequestId, SetRequestIdLayer};
use tower_http::trace::{DefaultOnResponse, TraceLayer};

pub use conn::serve;
pub use log::init_logging;

use crate::examples;
use crate::output::Format;
use crate::request::{clip, parse_body, FlightLimits, FlightRequest};
use crate::stream;
use crate::sweep::{run_sweep, RunHooks, SweepLimits, SweepPlan, SweepRequest, SweepStop};
use error::{ApiError, ErrorCode};
use metrics::Metrics;
use work::{contain, Lines, Stop, StopReason};

/// The server's settings, from flags or environment variables (`hpr serve --help`). Each is
/// checked at start ([`Settings::check`]); a bad one stops the server with its name and why.
#[derive(clap::Args, Clone, Debug, Serialize)]
pub struct Settings {
    /// Address to listen on.
    #[arg(long, env = "HPR_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Threads of the sweep pool (0: one per core). Single flights run on threads of their own.
    #[arg(long, env = "HPR_WORKER_THREADS", default_value_t = 0)]
    pub worker_threads: usize,
    /// Threads of the async runtime that serves the sockets.
    #[arg(long, env = "HPR_IO_THREADS", default_value_t = 2)]
    pub io_threads: usize,
    /// Largest request body, bytes.
    #[arg(long, env = "HPR_MAX_BODY_BYTES", default_value_t = 1 << 20)]
    pub max_body_bytes: usize,
    /// Most runs in one sweep.
    #[arg(long, env = "HPR_MAX_RUNS", default_value_t = 100_000)]
    pub max_runs: u64,
    /// Most rows one flight may stream.
    #[arg(long, env = "HPR_MAX_ROWS", default_value_t = 200_000)]
    pub max_rows: u64,
    /// Most integrator steps of one flight (a flight asking for more is held to this).
    #[arg(long, env = "HPR_MAX_STEPS", default_value_t = 1_000_000)]
    pub max_steps: u64,
    /// Longest simulated time of one flight, s (a flight asking for more is held to this).
    #[arg(long, env = "HPR_MAX_TIME_S", default_value_t = 3600.0)]
    pub max_time_s: f64,
    /// Single flights streaming at once; more get 503.
    #[arg(long, env = "HPR_MAX_FLIGHTS", default_value_t = 8)]
    pub max_flights: usize,
    /// Sweeps streaming at once; more get 503.
    #[arg(long, env = "HPR_MAX_SWEEPS", default_value_t = 2)]
    pub max_sweeps: usize,
    /// Runs flown together between two writes of a sweep (does not change its bytes).
    #[arg(long, env = "HPR_SWEEP_BATCH", default_value_t = 64)]
    pub sweep_batch: u64,
    /// Chunks buffered between the work and a response body.
    #[arg(long, env = "HPR_CHANNEL_CAPACITY", default_value_t = 64)]
    pub channel_capacity: usize,
    /// Seconds a client is told to wait after a 503.
    #[arg(long, env = "HPR_RETRY_AFTER_S", default_value_t = 1)]
    pub retry_after_s: u64,
    /// Seconds the drain after SIGTERM may take before the remaining connections are closed.
    #[arg(long, env = "HPR_DRAIN_S", default_value_t = 10.0)]
    pub drain_s: f64,
    /// Origins a browser may call from (comma-separated; `*` for any; none by default).
    #[arg(long, env = "HPR_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origins: Vec<String>,
    /// JSON log lines instead of text.
    #[arg(long, env = "HPR_LOG_JSON")]
    pub log_json: bool,
    /// Serve the browser client (clients/web/, embedded) at `/`.
    #[arg(long, env = "HPR_WEB_CLIENT")]
    pub web_client: bool,
    /// Most client connections open at once; one more gets 503 and is closed.
    #[arg(long, env = "HPR_MAX_CONNECTIONS", default_value_t = 1024)]
    pub max_connections: usize,
    /// Seconds a client has to send a request's head; also how long an idle kept-alive
    /// connection is kept.
    #[arg(long, env = "HPR_HEADER_TIMEOUT_S", default_value_t = 10.0)]
    pub header_timeout_s: f64,
    /// Seconds a client has to send a request's whole body (408 after).
    #[arg(long, env = "HPR_BODY_TIMEOUT_S", default_value_t = 30.0)]
    pub body_timeout_s: f64,
    /// Seconds the server waits for a client to take the next chunk of a stream before it
    /// drops the stream and stops its work.
    #[arg(long, env = "HPR_SEND_TIMEOUT_S", default_value_t = 30.0)]
    pub send_timeout_s: f64,
    /// Wall-clock deadline of one single flight, from its check to its summary, s.
    #[arg(long, env = "HPR_FLIGHT_DEADLINE_S", default_value_t = 30.0)]
    pub flight_deadline_s: f64,
    /// Wall-clock deadline of one sweep, from its check to its aggregate, s.
    #[arg(long, env = "HPR_SWEEP_DEADLINE_S", default_value_t = 600.0)]
    pub sweep_deadline_s: f64,
    /// A sweep's budget in derivative evaluations: runs × the unperturbed flight's evaluations
    /// must not exceed it (422 `over_budget` before the 200).
    #[arg(long, env = "HPR_MAX_SWEEP_EVALUATIONS", default_value_t = 2_000_000_000)]
    pub max_sweep_evaluations: u64,
    /// Seconds with jobs waiting and none finishing after which `/readyz` says 503.
    #[arg(long, env = "HPR_WEDGED_S", default_value_t = 60.0)]
    pub wedged_s: f64,
    /// Serve `/metrics` on this address instead of the main one (e.g. 127.0.0.1:9090).
    #[arg(long, env = "HPR_METRICS_ADDR")]
    pub metrics_addr: Option<SocketAddr>,
    /// API keys, comma-separated `name:sha256hex` (`hpr hash-key` prints the hash). With keys
    /// set, every route but /healthz, /readyz and the docs needs one. Never printed.
    #[arg(long, env = "HPR_API_KEYS", value_delimiter = ',', hide_env_values = true)]
    #[serde(skip)]
    pub api_keys: Vec<String>,
    /// A file of API keys, one `name sha256hex` a line (# comments).
    #[arg(long, env = "HPR_API_KEYS_FILE")]
    pub api_keys_file: Option<std::path::PathBuf>,
    /// Requests a second each key may make, sustained.
    #[arg(long, env = "HPR_KEY_RATE_PER_S", default_value_t = 20.0)]
    pub key_rate_per_s: f64,
    /// Requests each key may make in a burst.
    #[arg(long, env = "HPR_KEY_BURST", default_value_t = 40.0)]
    pub key_burst: f64,
    /// Streams (flights and sweeps) each key may have open at once: no key can take every slot.
    #[arg(long, env = "HPR_KEY_STREAMS", default_value_t = 4)]
    pub key_streams: u64,
    /// Derivative evaluations each key may use a period (the default is about an hour of a core:
    /// 0.45 µs an evaluation, measured on hpr54-j's sweep runs).
    #[arg(long, env = "HPR_KEY_QUOTA_EVALUATIONS", default_value_t = 8_000_000_000)]
    pub key_quota_evaluations: u64,
    /// Response bytes each key may receive a period.
    #[arg(long, env = "HPR_KEY_QUOTA_BYTES", default_value_t = 10 << 30)]
    pub key_quota_bytes: u64,
    /// The quotas' period, s.
    #[arg(long, env = "HPR_KEY_QUOTA_PERIOD_S", default_value_t = 3600.0)]
    pub key_quota_period_s: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            addr: SocketAddr::from(([127, 0, 0, 1], 8080)),
            worker_threads: 0,
            io_threads: 2,
            max_body_bytes: 1 << 20,
            max_runs: 100_000,
            max_rows: 200_000,
            max_steps: 1_000_000,
            max_time_s: 3600.0,
            max_flights: 8,
            max_sweeps: 2,
            sweep_batch: 64,
            channel_capacity: 64,
            retry_after_s: 1,
            drain_s: 10.0,
            cors_origins: Vec::new(),
            log_json: false,
            web_client: false,
            max_connections: 1024,
            header_timeout_s: 10.0,
            body_timeout_s: 30.0,
            send_timeout_s: 30.0,
            flight_deadline_s: 30.0,
            sweep_deadline_s: 600.0,
            max_sweep_evaluations: 2_000_000_000,
            wedged_s: 60.0,
            metrics_addr: None,
            api_keys: Vec::new(),
            api_keys_file: None,
            key_rate_per_s: 20.0,
            key_burst: 40.0,
            key_streams: 4,
            key_quota_evaluations: 8_000_000_000,
            key_quota_bytes: 10 << 30,
            key_quota_period_s: 3600.0,
        }
    }
}

/// A count setting within [lo, hi].
fn count_in(name: &str, v: u64, lo: u64, hi: u64) -> Result<(), String> {
    if v < lo || v > hi {
        return Err(format!("{name} = {v}: must be from {lo} to {hi}"));
    }
    Ok(())
}

/// A seconds setting: finite, within (lo, hi].
fn seconds_in(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if !(v.is_finite() && v > lo && v <= hi) {
        return Err(format!("{name} = {v}: must be a number of seconds above {lo} and at most {hi}"));
    }
    Ok(())
}

impl Settings {
    /// Refuses settings that would misbehave later (a drain of `inf` panicked after
    /// `listening`, a NaN time cap turned the cap off, zero slots refused everything): the
    /// error names the variable, its value and the allowed range.
    pub fn check(&self) -> Result<(), String> {
        count_in("HPR_WORKER_THREADS", self.worker_threads as u64, 0, 1024)?;
        count_in("HPR_IO_THREADS", self.io_threads as u64, 1, 256)?;
        count_in("HPR_MAX_BODY_BYTES", self.max_body_bytes as u64, 1024, 256 << 20)?;
        count_in("HPR_MAX_RUNS", self.max_runs, 1, 100_000_000)?;
        count_in("HPR_MAX_ROWS", self.max_rows, 1, 100_000_000)?;
        count_in("HPR_MAX_STEPS", self.max_steps, 1, 1_000_000_000)?;
        seconds_in("HPR_MAX_TIME_S", self.max_time_s, 0.0, 1e7)?;
        count_in("HPR_MAX_FLIGHTS", self.max_flights as u64, 1, 4096)?;
        count_in("HPR_MAX_SWEEPS", self.max_sweeps as u64, 1, 1024)?;
        count_in("HPR_SWEEP_BATCH", self.sweep_batch, 1, 1_000_000)?;
        count_in("HPR_CHANNEL_CAPACITY", self.channel_capacity as u64, 1, 1 << 16)?;
        count_in("HPR_RETRY_AFTER_S", self.retry_after_s, 1, 3600)?;
        // A drain of zero is allowed: close everything at once.
        if !(self.drain_s.is_finite() && (0.0..=3600.0).contains(&self.drain_s)) {
            return Err(format!("HPR_DRAIN_S = {}: must be a number of seconds from 0 to 3600", self.drain_s));
        }
        count_in("HPR_MAX_CONNECTIONS", self.max_connections as u64, 1, 1 << 20)?;
        seconds_in("HPR_HEADER_TIMEOUT_S", self.header_timeout_s, 0.0, 3600.0)?;
        seconds_in("HPR_BODY_TIMEOUT_S", self.body_timeout_s, 0.0, 3600.0)?;
        seconds_in("HPR_SEND_TIMEOUT_S", self.send_timeout_s, 0.0, 3600.0)?;
        seconds_in("HPR_FLIGHT_DEADLINE_S", self.flight_deadline_s, 0.0, 86_400.0)?;
        seconds_in("HPR_SWEEP_DEADLINE_S", self.sweep_deadline_s, 0.0, 86_400.0)?;
        count_in("HPR_MAX_SWEEP_EVALUATIONS", self.max_sweep_evaluations, 1, u64::MAX)?;
        seconds_in("HPR_WEDGED_S", self.wedged_s, 0.0, 86_400.0)?;
        for o in &self.cors_origins {
            if o != "*"
                && (HeaderValue::from_str(o).is_err() || !(o.starts_with("http://") || o.starts_with("https://")))
            {
                return Err(format!(
                    "HPR_CORS_ORIGINS: {:?} is not an origin (scheme://host[:port]) or *",
                    clip(o, 100)
                ));
            }
        }
        if self.metrics_addr == Some(self.addr) {
            return Err("HPR_METRICS_ADDR: must differ from HPR_ADDR".into());
        }
        if !(self.key_rate_per_s.is_finite() && self.key_rate_per_s > 0.0) {
            return Err(format!("HPR_KEY_RATE_PER_S = {}: must be a positive number", self.key_rate_per_s));
        }
        if !(self.key_burst.is_finite() && self.key_burst >= 1.0) {
            return Err(format!("HPR_KEY_BURST = {}: must be at least 1", self.key_burst));
        }
        count_in("HPR_KEY_STREAMS", self.key_streams, 1, 1 << 20)?;
        count_in("HPR_KEY_QUOTA_EVALUATIONS", self.key_quota_evaluations, 1, u64::MAX)?;
        count_in("HPR_KEY_QUOTA_BYTES", self.key_quota_bytes, 1, u64::MAX)?;
        seconds_in("HPR_KEY_QUOTA_PERIOD_S", self.key_quota_period_s, 0.0, 366.0 * 86_400.0)?;
        self.keys()?;
        Ok(())
    }

    /// The API keys from `HPR_API_KEYS` and `HPR_API_KEYS_FILE` (None: no keys, no checks).
    pub fn keys(&self) -> Result<Option<auth::Keys>, String> {
        let text = match &self.api_keys_file {
            Some(p) => Some(std::fs::read_to_string(p).map_err(|e| format!("HPR_API_KEYS_FILE {}: {e}", p.display()))?),
            None => None,
        };
        let limits = auth::KeyLimits {
            rate_per_s: self.key_rate_per_s,
            burst: self.key_burst,
            streams: self.key_streams,
            quota_evaluations: self.key_quota_evaluations,
            quota_bytes: self.key_quota_bytes,
            period: Duration::from_secs_f64(self.key_quota_period_s),
        };
        auth::Keys::parse(&self.api_keys, text.as_deref(), limits)
    }

    /// The settings as one JSON object, for the start-up line.
    pub fn shown(&self) -> String {
        serde_json::to_string(self).expect("settings serialize")
    }

    /// What an operator should know at start: an unprotected public address.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if !self.addr.ip().is_loopback() && self.api_keys.is_empty() && self.api_keys_file.is_none() {
            w.push(format!(
                "listening on {} with no API keys: anyone who reaches this address can run flights and sweeps",
                self.addr
            ));
        }
        w
    }

    /// The per-flight limits.
    pub fn flight_limits(&self) -> FlightLimits {
        FlightLimits { max_rows: self.max_rows, max_steps: self.max_steps, max_time_s: self.max_time_s }
    }
    /// The sweep limits.
    pub fn sweep_limits(&self) -> SweepLimits {
        SweepLimits { max_runs: self.max_runs, flight: self.flight_limits() }
    }
}

/// Everything the handlers share.
pub struct Inner {
    /// Settings.
    pub settings: Settings,
    flights: Arc<Semaphore>,
    sweeps: Arc<Semaphore>,
    shutdown: CancellationToken,
    /// Counters.
    pub metrics: Arc<Metrics>,
    pool: rayon::ThreadPool,
    /// The API keys, when any are configured.
    pub keys: Option<auth::Keys>,
}

/// The handlers' state: one cloneable handle.
#[derive(Clone)]
pub struct AppState(pub Arc<Inner>);

impl AppState {
    /// State for these settings, with its own sweep pool.
    pub fn new(settings: Settings) -> std::io::Result<Self> {
        let threads = if settings.worker_threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            settings.worker_threads
        };
        let metrics = Arc::new(Metrics::default());
        let m = metrics.clone();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("hpr-sweep-{i}"))
            // rayon aborts the process on a panic in a spawned job by default; every job is
            // contained where it runs, and this is the last guard.
            .panic_handler(move |p| {
                m.panicked();
                tracing::error!(panic = %clip(&work::panic_message(&*p), 500), "a pool job panicked");
            })
            .build()
            .map_err(std::io::Error::other)?;
        let keys = settings.keys().map_err(std::io::Error::other)?;
        Ok(Self(Arc::new(Inner {
            keys,
            flights: Arc::new(Semaphore::new(settings.max_flights)),
            sweeps: Arc::new(Semaphore::new(settings.max_sweeps)),
            shutdown: CancellationToken::new(),
            metrics,
            pool,
            settings,
        })))
    }

    /// The shutdown token: cancelling it ends every stream with an error line.
    pub fn shutdown_token(&self) -> &CancellationToken {
        &self.0.shutdown
    }

    /// Threads of the sweep pool.
    pub fn pool_threads(&self) -> usize {
        self.0.pool.current_num_threads()
    }

    /// Flights running now (single flights and sweep runs).
    pub fn pool_busy(&self) -> u64 {
        self.0.metrics.pool_busy.load(Relaxed)
    }

    pub(crate) fn reject(&self, e: ApiError) -> ApiError {
        self.0.metrics.rejected(e.code());
        // The reason was cut and escaped when the error was made.
        tracing::info!(code = e.code().name(), status = e.status.as_u16(), reason = %e.body.error.reason, "request refused");
        e
    }
}

/// Gives each request an id (`x-request-id`, kept if the client sent a valid one).
#[derive(Clone, Default)]
struct Ids(Arc<AtomicU64>);

impl MakeRequestId for Ids {
    fn make_request_id<B>(&mut self, _r: &Request<B>) -> Option<RequestId> {
        let n = self.0.fetch_add(1, Relaxed);
        HeaderValue::from_str(&format!("hpr-{:x}-{n}", std::process::id())).ok().map(RequestId::new)
    }
}

/// The longest request id taken from a client.
pub const MAX_REQUEST_ID_CHARS: usize = 64;

/// Whether a client's `x-request-id` is kept: 1 to 64 characters of letters, digits and
/// `-_.:` (a UUID, a trace id). Anything else is replaced by one of the server's, so that an
/// id is never a vehicle for a long or forged log line.
pub fn valid_request_id(v: &[u8]) -> bool {
    !v.is_empty()
        && v.len() <= MAX_REQUEST_ID_CHARS
        && v.iter().all(|b| b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.' | b':'))
}

async fn request_id_filter(mut req: Request<Body>, next: Next) -> Response {
    let bad = req.headers().get_all("x-request-id").iter().count() > 1
        || req.headers().get("x-request-id").is_some_and(|v| !valid_request_id(v.as_bytes()));
    if bad {
        req.headers_mut().remove("x-request-id");
    }
    next.run(req).await
}

/// `nosniff` on every response; a content security policy and no framing on the docs page and
/// the web client's.
async fn security_headers(req: Request<Body>, next: Next) -> Response {
    let path = req.uri().path();
    // Swagger UI is served from the binary and runs inline scripts and styles of its own.
    let csp = if path.starts_with("/docs") {
        Some("default-src 'self'; script-src 'self' 'unsafe-inline'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'")
    } else if path == "/" {
        // No framing, no base or form targets; scripts are not restricted here, because the
        // browser test evaluates its checks in the page (a script-src would refuse them).
        Some("frame-ancestors 'none'; base-uri 'none'; form-action 'none'")
    } else {
        None
    };
    let mut r = next.run(req).await;
    let h = r.headers_mut();
    h.insert("x-content-type-options", HeaderValue::from_static("nosniff"));
    if let Some(csp) = csp {
        h.insert(header::CONTENT_SECURITY_POLICY, HeaderValue::from_static(csp));
        h.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
        h.insert(header::REFERRER_POLICY, HeaderValue::from_static("no-referrer"));
    }
    r
}

fn cors(origins: &[String]) -> CorsLayer {
    let layer = CorsLayer::new()
        .allow_methods([Method::GET, Method::POST])
        .allow_headers([header::CONTENT_TYPE, header::AUTHORIZATION, header::HeaderName::from_static("x-api-key")])
        .expose_headers([header::HeaderName::from_static("x-request-id"), header::RETRY_AFTER]);
    if origins.iter().any(|o| o == "*") {
        layer.allow_origin(AllowOrigin::any())
    } else {
        layer.allow_origin(AllowOrigin::list(origins.iter().filter_map(|o| HeaderValue::from_str(o).ok())))
    }
}

/// The layers every router shares: request ids (validated), a span a request, security
/// headers, CORS.
fn layered(router: Router, settings: &Settings) -> Router {
    let trace = TraceLayer::new_for_http()
        .make_span_with(|r: &Request<Body>| {
            let id = r.headers().get("x-request-id").and_then(|v| v.to_str().ok()).unwrap_or("-");
            tracing::info_span!("request", method = %r.method(), path = %clip(r.uri().path(), 100), request_id = %id, key = tracing::field::Empty)
        })
        // One line a response at info, with its status and the time to its head (a stream's body
        // goes on after it). A 503 or 429 is load shedding, not a failure: `reject` logs it.
        .on_response(DefaultOnResponse::new().level(tracing::Level::INFO))
        .on_failure(());
    router.layer(
        tower::ServiceBuilder::new()
            .layer(axum::middleware::from_fn(request_id_filter))
            .layer(SetRequestIdLayer::x_request_id(Ids::default()))
            .layer(trace)
            .layer(PropagateRequestIdLayer::x_request_id())
            .layer(axum::middleware::from_fn(security_headers))
            .layer(cors(&settings.cors_origins)),
    )
}

fn method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        ErrorCode::MethodNotAllowed,
        None,
        "the route has no such method; see /docs",
    )
}

/// The router with every route and layer. No compression layer: it would buffer the NDJSON
/// streams. `/metrics` is here unless `HPR_METRICS_ADDR` gives it a listener of its own.
pub fn app(state: AppState) -> Router {
    // With keys configured, these need one (and count against its rate); the probes and the
    // docs do not.
    let mut keyed = Router::new()
        .route("/flights", post(post_flight))
        .route("/sweeps", post(post_sweep))
        .route("/aerodynamics", post(post_aerodynamics))
        .route("/examples", get(get_examples))
        .route("/examples/{name}", get(get_example));
    if state.0.settings.metrics_addr.is_none() {
        keyed = keyed.route("/metrics", get(get_metrics));
    }
    let keyed = keyed.route_layer(axum::middleware::from_fn_with_state(state.clone(), auth::require_key));
    let api = Router::new()
        .route("/healthz", get(healthz))
        .route("/readyz", get(readyz))
        .merge(keyed)
        .method_not_allowed_fallback(|| async { method_not_allowed() })
        .with_state(state.clone());
    let docs: Router =
        utoipa_swagger_ui::SwaggerUi::new("/docs").external_url_unchecked("/openapi.json", openapi::spec()).into();
    let mut router = api.merge(docs);
    if state.0.settings.web_client {
        router = router.merge(crate::web::router());
    }
    let router = router.fallback(|| async { ApiError::not_found("no such route; see /docs") });
    layered(router, &state.0.settings)
}

/// The router of the metrics listener (`HPR_METRICS_ADDR`): `/metrics` alone.
pub fn metrics_app(state: AppState) -> Router {
    let router = Router::new()
        .route("/metrics", get(get_metrics))
        .method_not_allowed_fallback(|| async { method_not_allowed() })
        .with_state(state.clone())
        .fallback(|| async { ApiError::not_found("only /metrics is served here") });
    layered(router, &state.0.settings)
}

/// The response for a stream of `format` from the channel, never cached or buffered by a
/// proxy. The work writes every ending itself, an error's too (a document that is not NDJSON
/// must be closed by its own writer to parse).
fn stream_body(rx: mpsc::Receiver<Bytes>, format: Format) -> Response {
    let s = tokio_stream::wrappers::ReceiverStream::new(rx).map(Ok::<_, std::convert::Infallible>);
    let mut r = Response::new(Body::from_stream(s));
    let h = r.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(format.content_type()));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    h.insert("x-accel-buffering", HeaderValue::from_static("no"));
    r
}

use tokio_stream::StreamExt as _;

fn line_bytes(mut s: String) -> Bytes {
    s.push('\n');
    Bytes::from(s)
}

/// Whether a content type is JSON: `application/json` or `application/*+json`, any parameters.
fn is_json(v: &HeaderValue) -> bool {
    let Ok(v) = v.to_str() else { return false };
    let mime = v.split(';').next().unwrap_or("").trim().to_ascii_lowercase();
    mime == "application/json" || (mime.starts_with("application/") && mime.ends_with("+json"))
}

/// Reads a request body: 415 unless it is declared JSON (or not declared), 413 at once when its
/// `Content-Length` is over the limit and as soon as it passes it otherwise, 408 when it has
/// not all arrived within `HPR_BODY_TIMEOUT_S`.
async fn read_body(state: &AppState, headers: &HeaderMap, body: Body) -> Result<Bytes, ApiError> {
    let settings = &state.0.settings;
    if let Some(ct) = headers.get(header::CONTENT_TYPE) {
        if !is_json(ct) {
            return Err(ApiError::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                ErrorCode::UnsupportedMediaType,
                None,
                format!(
                    "the body must be JSON (content-type: application/json), not {}",
                    clip(ct.to_str().unwrap_or("?"), 100)
                ),
            ));
        }
    }
    let too_large = || {
        ApiError::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            ErrorCode::PayloadTooLarge,
            None,
            format!("the body is larger than the server's limit of {} bytes", settings.max_body_bytes),
        )
    };
    let declared =
        headers.get(header::CONTENT_LENGTH).and_then(|v| v.to_str().ok()).and_then(|v| v.parse::<u64>().ok());
    if declared.is_some_and(|n| n > settings.max_body_bytes as u64) {
        return Err(too_large());
    }
    let read = axum::body::to_bytes(body, settings.max_body_bytes);
    match tokio::time::timeout(Duration::from_secs_f64(settings.body_timeout_s), read).await {
        Err(_) => Err(ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            ErrorCode::RequestTimeout,
            None,
            format!("the body did not arrive within {} s", settings.body_timeout_s),
        )),
        Ok(Err(e)) => {
            let mut src: Option<&(dyn std::error::Error + 'static)> = Some(&e);
            while let Some(s) = src {
                if s.is::<http_body_util::LengthLimitError>() {
                    return Err(too_large());
                }
                src = s.source();
            }
            Err(ApiError::new(StatusCode::BAD_REQUEST, ErrorCode::MalformedJson, None, "the body could not be read"))
        }
        Ok(Ok(b)) => Ok(b),
    }
}

fn slot(
    state: &AppState,
    sem: &Arc<Semaphore>,
    what: &str,
    key: Option<&auth::StreamGuard>,
) -> Result<OwnedSemaphorePermit, ApiError> {
    if state.0.shutdown.is_cancelled() {
        return Err(ApiError::shutting_down());
    }
    // Fair slots between keys: the last free slot of a kind goes only to a key that holds none
    // of that kind, so that one busy key cannot lock the others out.
    let several_keys = state.0.keys.as_ref().is_some_and(|k| k.len() > 1);
    if let Some(g) = key.filter(|g| several_keys && g.others_held() > 0) {
        if sem.available_permits() <= 1 {
            let mut e = ApiError::busy(what, state.0.settings.retry_after_s);
            e.body.error.reason = format!(
                "key {}: the last free {what} slot is kept for a key that holds none; retry after {} s",
                g.key().name,
                state.0.settings.retry_after_s
            );
            return Err(e);
        }
    }
    sem.clone().try_acquire_owned().map_err(|_| ApiError::busy(what, state.0.settings.retry_after_s))
}

/// A request's stream: its channel, its stop flag watched on tokio, and its producer's end.
fn open_stream(state: &AppState, deadline_s: f64, deadline_setting: &'static str) -> (Lines, mpsc::Receiver<Bytes>) {
    let settings = &state.0.settings;
    let (tx, rx) = mpsc::channel::<Bytes>(settings.channel_capacity);
    let stop = Stop::new(Duration::from_secs_f64(deadline_s), deadline_setting);
    work::watch(stop.clone(), tx.clone(), state.0.shutdown.clone());
    let lines =
        Lines::new(tx, stop, tokio::runtime::Handle::current(), Duration::from_secs_f64(settings.send_timeout_s));
    (lines, rx)
}

/// Starts `job` on a thread of its own, and answers with its stream once it has said the
/// request is accepted (or with its error). A panic in the job costs only this request: 500
/// before the stream, an error line after, and `hpr_panics_total` either way.
async fn spawn_job(
    state: &AppState,
    name: &str,
    rx: mpsc::Receiver<Bytes>,
    format: Format,
    job: impl FnOnce(oneshot::Sender<Result<(), ApiError>>) + Send + 'static,
    what: &str,
) -> Result<Response, ApiError> {
    let (reply_tx, reply_rx) = oneshot::channel();
    let span = tracing::Span::current();
    let metrics = state.0.metrics.clone();
    let spawned = std::thread::Builder::new().name(name.into()).spawn(move || {
        let _g = span.enter();
        if let Err(panic) = contain(move || job(reply_tx)) {
            metrics.panicked();
            tracing::error!(panic = %clip(&panic, 500), "a job panicked: the request failed, the server goes on");
        }
    });
    if spawned.is_err() {
        return Err(ApiError::busy(what, state.0.settings.retry_after_s));
    }
    match reply_rx.await {
        Ok(Ok(())) => Ok(stream_body(rx, format)),
        Ok(Err(e)) => Err(e),
        // The job panicked before it answered.
        Err(_) => Err(ApiError::internal()),
    }
}

/// The rocket's aerodynamic coefficients against Mach and angle of attack, as `hpr aero`
/// prints them.
#[utoipa::path(
    post, path = "/aerodynamics", tag = "aerodynamics",
    request_body = crate::aero::AeroRequest,
    responses(
        (status = 200, description = "NDJSON: one `stability` line, a `warning` line for each design warning, then a `coefficients` line for each Mach number and angle (Mach outer, angle inner), at ISA sea level. The same bytes as `hpr aero`.", content_type = "application/x-ndjson", body = crate::aero::AeroLine),
        (status = 400, description = "Malformed JSON", body = error::ErrorBody),
        (status = 408, description = "The body did not arrive in time", body = error::ErrorBody),
        (status = 413, description = "Body too large", body = error::ErrorBody),
        (status = 415, description = "The body is not declared as JSON", body = error::ErrorBody),
        (status = 422, description = "A value is wrong; `path` names it", body = error::ErrorBody),
        (status = 401, description = "An API key is required (when the server has keys)", body = error::ErrorBody),
        (status = 429, description = "The key's rate, streams or quota are used up (see Retry-After)", body = error::ErrorBody),
        (status = 503, description = "Every flight slot is taken (see Retry-After), or shutting down", body = error::ErrorBody),
    )
)]
pub async fn post_aerodynamics(
    State(state): State<AppState>,
    key: Option<axum::Extension<Arc<auth::Key>>>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    aero_table(&state, key.map(|k| k.0), &headers, body).await.map_err(|e| state.reject(e))
}

/// Checks and tabulates on a thread of its own (a flight slot: building the computed model is
/// a flight's set-up), answering with the whole table at once (it is small and quick).
async fn aero_table(
    state: &AppState,
    key: Option<Arc<auth::Key>>,
    headers: &HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    let body = read_body(state, headers, body).await?;
    let req: crate::aero::AeroRequest = parse_body(&body)?;
    let key_stream = key.map(|k| k.open_stream(auth::SlotKind::Flight)).transpose()?;
    let permit = slot(state, &state.0.flights, "flight", key_stream.as_ref())?;
    let charged = key_stream.as_ref().map(|g| g.key().clone());
    let (tx, rx) = oneshot::channel();
    std::thread::Builder::new()
        .name("aero".into())
        .spawn(move || {
            let _held = (permit, key_stream);
            let _ = tx.send(contain(|| req.check().map(|t| t.ndjson())));
        })
        .map_err(|_| ApiError::busy("flight", state.0.settings.retry_after_s))?;
    match rx.await {
        Ok(Ok(Ok(text))) => {
            if let Some(k) = charged {
                k.charge_bytes(text.len() as u64);
            }
            Ok(([(header::CONTENT_TYPE, "application/x-ndjson")], text).into_response())
        }
        Ok(Ok(Err(e))) => Err(e.into()),
        Ok(Err(panic)) => {
            state.0.metrics.panicked();
            tracing::error!(panic = %clip(&panic, 500), "the table panicked");
            Err(ApiError::internal())
        }
        Err(_) => Err(ApiError::internal()),
    }
}

/// Flies one flight and streams its events, rows and summary.
#[utoipa::path(
    post, path = "/flights", tag = "flights",
    request_body = FlightRequest,
    responses(
        (status = 200, description = "The flight in `output.format`. `ndjson` (the default): `event` and `row` lines as the flight reaches them, then one `summary` line (or an `error` line), the same bytes as `hpr fly --rows-every R`. `csv`: a header, then a line per row and event (`event` empty for a row). `geojson`: a FeatureCollection (pad, track, events, apogee, landing, summary). `kml`: the same for Google Earth. `svg`: height, speed and acceleration against time. Each streams what it can; see docs/service.md.", content(
            (openapi::FlightStreamLine = "application/x-ndjson"),
            (String = "text/csv"),
            (openapi::FeatureCollection = "application/geo+json"),
            (String = "application/vnd.google-earth.kml+xml"),
            (String = "image/svg+xml"),
        )),
        (status = 400, description = "Malformed JSON", body = error::ErrorBody),
        (status = 408, description = "The body did not arrive in time", body = error::ErrorBody),
        (status = 413, description = "Body too large", body = error::ErrorBody),
        (status = 415, description = "The body is not declared as JSON", body = error::ErrorBody),
        (status = 422, description = "A value is wrong; `path` names it", body = error::ErrorBody),
        (status = 401, description = "An API key is required (when the server has keys)", body = error::ErrorBody),
        (status = 429, description = "The key's rate, streams or quota are used up (see Retry-After)", body = error::ErrorBody),
        (status = 503, description = "Every flight slot is taken (see Retry-After), or shutting down", body = error::ErrorBody),
    )
)]
pub async fn post_flight(
    State(state): State<AppState>,
    key: Option<axum::Extension<Arc<auth::Key>>>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    start_flight(&state, key.map(|k| k.0), &headers, body).await.map_err(|e| state.reject(e))
}

async fn start_flight(
    state: &AppState,
    key: Option<Arc<auth::Key>>,
    headers: &HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    let body = read_body(state, headers, body).await?;
    let req: FlightRequest = parse_body(&body)?;
    let format = req.output.format;
    let key_stream = key.map(|k| k.open_stream(auth::SlotKind::Flight)).transpose()?;
    let permit = slot(state, &state.0.flights, "flight", key_stream.as_ref())?;
    let (lines, rx) = open_stream(state, state.0.settings.flight_deadline_s, "HPR_FLIGHT_DEADLINE_S");
    let inner = state.0.clone();
    let job = move |reply: oneshot::Sender<Result<(), ApiError>>| {
        let m = &inner.metrics;
        let limits = inner.settings.flight_limits();
        m.job_started();
        let t0 = Instant::now();
        let checked = contain(|| req.check(&limits));
        m.checked(t0.elapsed());
        let checked = match checked {
            Ok(Ok(c)) => c,
            Ok(Err(e)) => {
                m.job_finished();
                let _ = reply.send(Err(e.into()));
                return;
            }
            Err(panic) => {
                m.job_finished();
                m.panicked();
                tracing::error!(panic = %clip(&panic, 500), "the check panicked");
                let _ = reply.send(Err(ApiError::internal()));
                return;
            }
        };
        if reply.send(Ok(())).is_err() {
            m.job_finished();
            return;
        }
        m.flights_active.fetch_add(1, Relaxed);
        m.pool_busy.fetch_add(1, Relaxed);
        let t0 = Instant::now();
        let stop = lines.stop().clone();
        // The summary, or the engine's error, is written by `stream` through the writer; after
        // a stop the sink takes nothing more, and the last line says why.
        let result = contain(|| {
            let mut writer = checked.format.flight_writer(checked.context());
            stream::fly(&checked.sim, checked.rows_every_s, checked.max_rows, &mut *writer, &|| stop.check(), |chunk| {
                let n = chunk.len() as u64;
                lines.send(Bytes::from(chunk)).inspect(|_| {
                    if let Some(g) = &key_stream {
                        g.key().charge_bytes(n);
                    }
                })
            })
        });
        if let (Ok(Ok(s)), Some(g)) = (&result, &key_stream) {
            g.key().charge_evaluations(s.evaluations);
        }
        let reason = stop.get().filter(|r| *r != StopReason::Finished);
        // The writer ended the stream (its summary, or its error with the stop's reason).
        let last = match &result {
            Ok(_) => None,
            Err(panic) => {
                m.panicked();
                tracing::error!(panic = %clip(panic, 500), "the flight panicked");
                Some(stream::error_line("the server failed on this flight (a bug, logged with the request id)"))
            }
        };
        if let Some(r) = reason {
            m.stopped(r);
        }
        lines.finish(last.map(line_bytes));
        m.flight_done(t0.elapsed(), false);
        m.pool_busy.fetch_sub(1, Relaxed);
        m.flights_active.fetch_sub(1, Relaxed);
        m.job_finished();
        match result {
            Ok(Ok(s)) => {
                tracing::info!(termination = %s.termination, steps = s.steps, elapsed_ms = t0.elapsed().as_secs_f64() * 1e3, "flight done")
            }
            Ok(Err(e)) => tracing::info!(error = %clip(&e.to_string(), 300), "flight ended early"),
            Err(_) => {}
        }
        drop(permit);
    };
    spawn_job(state, "hpr-flight", rx, format, job, "flight").await
}

struct Hooks<'a>(&'a Metrics);

impl RunHooks for Hooks<'_> {
    fn started(&self) {
        self.0.job_started();
        self.0.pool_busy.fetch_add(1, Relaxed);
    }
    fn finished(&self, elapsed: Duration) {
        self.0.flight_done(elapsed, true);
        self.0.pool_busy.fetch_sub(1, Relaxed);
        self.0.job_finished();
    }
}

/// A writer that writes nothing: the sweep's trial flight is flown for its cost alone.
struct Nothing;

impl crate::output::FlightWriter for Nothing {
    fn event(&mut self, _: &mut Vec<u8>, _: &crate::output::EventHead, _: &crate::output::Row) {}
    fn row(&mut self, _: &mut Vec<u8>, _: &crate::output::Row) {}
    fn summary(&mut self, _: &mut Vec<u8>, _: &crate::output::Summary, _: Option<&crate::output::Verdict>) {}
    fn error(&mut self, _: &mut Vec<u8>, _: &str) {}
}

/// The sweep's cost before it is accepted: the unperturbed flight is flown once (on the
/// sweep's own thread, within its deadline) and its derivative evaluations times the runs must
/// fit `HPR_MAX_SWEEP_EVALUATIONS` (docs/decisions/0018-service-budgets-and-isolation.md).
fn sweep_cost(plan: &SweepPlan, stop: &Stop, budget: u64) -> Result<u64, ApiError> {
    let over = |reason: String| {
        ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, ErrorCode::OverBudget, Some("runs".into()), reason)
    };
    let per_run = match stream::fly(plan.base(), None, 0, &mut Nothing, &|| stop.check(), |_| Ok(())) {
        Ok(s) => s.evaluations,
        Err(_) if stop.stopped() => {
            return Err(over(format!(
                "the unperturbed flight alone did not finish within the sweep's deadline: {}",
                stop.check().unwrap_or_default()
            )))
        }
        // A flight that fails costs what its failure costs; its runs will say why.
        Err(_) => return Ok(0),
    };
    let total = per_run.saturating_mul(plan.runs);
    if total > budget {
        return Err(over(format!(
            "the sweep would cost about {total} derivative evaluations ({} runs × {per_run} for the unperturbed flight), over the server's budget of {budget} (HPR_MAX_SWEEP_EVALUATIONS): lower runs, or loosen settings.tolerance",
            plan.runs
        )));
    }
    Ok(total)
}

/// Flies a Monte Carlo sweep and streams one line per run, progress, and the aggregate.
#[utoipa::path(
    post, path = "/sweeps", tag = "sweeps",
    request_body = SweepRequest,
    responses(
        (status = 200, description = "The sweep in `output.format`, the same bytes for any number of worker threads. `ndjson` (the default): one `run` line per run in index order, a `progress` line every `output.progress_every` runs, then one `aggregate` line (or an `error` line). `csv`: a header, then one line per run. `geojson`: a FeatureCollection (pad, each run's landing and apogee, the ellipses) with the aggregate. `kml`: the same for Google Earth. `svg`: the landing scatter with its ellipses.", content(
            (openapi::SweepStreamLine = "application/x-ndjson"),
            (String = "text/csv"),
            (openapi::FeatureCollection = "application/geo+json"),
            (String = "application/vnd.google-earth.kml+xml"),
            (String = "image/svg+xml"),
        )),
        (status = 400, description = "Malformed JSON", body = error::ErrorBody),
        (status = 408, description = "The body did not arrive in time", body = error::ErrorBody),
        (status = 413, description = "Body too large", body = error::ErrorBody),
        (status = 415, description = "The body is not declared as JSON", body = error::ErrorBody),
        (status = 422, description = "A value is wrong (`invalid_value`), or the sweep is over the server's budget (`over_budget`); `path` names it", body = error::ErrorBody),
        (status = 401, description = "An API key is required (when the server has keys)", body = error::ErrorBody),
        (status = 429, description = "The key's rate, streams or quota are used up (see Retry-After)", body = error::ErrorBody),
        (status = 503, description = "Every sweep slot is taken (see Retry-After), or shutting down", body = error::ErrorBody),
    )
)]
pub async fn post_sweep(
    State(state): State<AppState>,
    key: Option<axum::Extension<Arc<auth::Key>>>,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    start_sweep(&state, key.map(|k| k.0), &headers, body).await.map_err(|e| state.reject(e))
}

async fn start_sweep(
    state: &AppState,
    key: Option<Arc<auth::Key>>,
    headers: &HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    let body = read_body(state, headers, body).await?;
    let req: SweepRequest = parse_body(&body)?;
    let format = req.output.format;
    let key_stream = key.map(|k| k.open_stream(auth::SlotKind::Sweep)).transpose()?;
    let permit = slot(state, &state.0.sweeps, "sweep", key_stream.as_ref())?;
    let (lines, rx) = open_stream(state, state.0.settings.sweep_deadline_s, "HPR_SWEEP_DEADLINE_S");
    let inner = state.0.clone();
    // The sweep's coordinator waits on the channel, so it has a thread of its own: a slow
    // reader then holds back its own sweep and no pool thread.
    let job = move |reply: oneshot::Sender<Result<(), ApiError>>| {
        let m = &inner.metrics;
        let settings = &inner.settings;
        m.job_started();
        let t0 = Instant::now();
        let checked = contain(|| {
            let plan = req.check(&settings.sweep_limits()).map_err(ApiError::from)?;
            let cost = sweep_cost(&plan, lines.stop(), settings.max_sweep_evaluations)?;
            if let Some(g) = &key_stream {
                g.key().reserve(cost)?;
            }
            Ok::<_, ApiError>((plan, cost))
        });
        m.checked(t0.elapsed());
        m.job_finished();
        let (plan, cost) = match checked {
            Ok(Ok(p)) => p,
            Ok(Err(e)) => {
                let _ = reply.send(Err(e));
                return;
            }
            Err(panic) => {
                m.panicked();
                tracing::error!(panic = %clip(&panic, 500), "the sweep's check panicked");
                let _ = reply.send(Err(ApiError::internal()));
                return;
            }
        };
        if reply.send(Ok(())).is_err() {
            return;
        }
        m.sweeps_active.fetch_add(1, Relaxed);
        m.sweep_started();
        let t0 = Instant::now();
        let stop = lines.stop().clone();
        let cancel = || stop.stopped();
        let result = contain(|| {
            let mut writer = plan.writer();
            run_sweep(&plan, &inner.pool, settings.sweep_batch, &cancel, &Hooks(m), &mut *writer, |chunk, _| {
                let n = chunk.len() as u64;
                lines.send(Bytes::from(chunk)).inspect(|_| {
                    if let Some(g) = &key_stream {
                        g.key().charge_bytes(n);
                    }
                })
            })
        });
        let reason = stop.get().filter(|r| *r != StopReason::Finished);
        if let Some(r) = reason {
            m.stopped(r);
        }
        let last = match &result {
            Ok(Ok(_)) => None,
            // `run_sweep` ended the stream with the writer's own error.
            Ok(Err(_)) => None,
            Err(panic) => {
                m.panicked();
                tracing::error!(panic = %clip(panic, 500), "the sweep panicked");
                Some(stream::error_line("the server failed on this sweep (a bug, logged with the request id)"))
            }
        };
        lines.finish(last.map(line_bytes));
        m.sweeps_active.fetch_sub(1, Relaxed);
        drop(permit);
        match result {
            Ok(Ok(a)) => tracing::info!(
                runs = a.runs,
                failed = a.failed.total,
                estimated_evaluations = cost,
                elapsed_ms = t0.elapsed().as_secs_f64() * 1e3,
                "sweep done"
            ),
            Ok(Err(SweepStop::Cancelled { done })) => {
                tracing::info!(done, reason = reason.map_or("-", StopReason::name), "sweep stopped")
            }
            Ok(Err(e)) => tracing::info!(error = %clip(&e.to_string(), 300), "sweep stopped"),
            Err(_) => {}
        }
    };
    spawn_job(state, "hpr-sweep", rx, format, job, "sweep").await
}

/// An embedded example's name and description.
#[derive(Serialize, utoipa::ToSchema)]
pub struct ExampleInfo {
    /// Name, for `GET /examples/{name}` and `{"example": name}`.
    pub name: &'static str,
    /// One line about it.
    pub about: &'static str,
}

/// Lists the embedded examples.
#[utoipa::path(get, path = "/examples", tag = "examples", responses((status = 200, body = Vec<ExampleInfo>)))]
pub async fn get_examples() -> Json<Vec<ExampleInfo>> {
    Json(examples::EXAMPLES.iter().map(|(name, about, _)| ExampleInfo { name, about }).collect())
}

/// An embedded example's flight, as `hpr example NAME` prints it.
#[utoipa::path(
    get, path = "/examples/{name}", tag = "examples",
    params(("name" = String, Path, description = "The example's name")),
    responses((status = 200, body = crate::wire::Flight), (status = 404, body = error::ErrorBody))
)]
pub async fn get_example(State(state): State<AppState>, Path(name): Path<String>) -> Result<Response, ApiError> {
    match examples::text(&name) {
        Some(text) => Ok(([(header::CONTENT_TYPE, "application/json")], text).into_response()),
        None => Err(state.reject(ApiError::not_found(format!(
            "no example named \"{}\"; the examples are {}",
            clip(&name, 64),
            examples::names().collect::<Vec<_>>().join(", ")
        )))),
    }
}

/// Health and readiness.
#[derive(Serialize, utoipa::ToSchema)]
pub struct Health {
    /// `ok`, `ready`.
    pub status: &'static str,
}

/// The process is up.
#[utoipa::path(get, path = "/healthz", tag = "health", responses((status = 200, body = Health)))]
pub async fn healthz() -> Json<Health> {
    Json(Health { status: "ok" })
}

/// The server takes new work: 503 once it is shutting down, or while its workers are wedged
/// (jobs waiting and none finished for `HPR_WEDGED_S`).
#[utoipa::path(get, path = "/readyz", tag = "health", responses((status = 200, body = Health), (status = 503, body = error::ErrorBody)))]
pub async fn readyz(State(state): State<AppState>) -> Result<Json<Health>, ApiError> {
    if state.0.shutdown.is_cancelled() {
        Err(ApiError::shutting_down())
    } else if state.0.metrics.wedged(Duration::from_secs_f64(state.0.settings.wedged_s)) {
        let mut e = ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            ErrorCode::Busy,
            None,
            format!("jobs are waiting and none has finished for {} s (HPR_WEDGED_S)", state.0.settings.wedged_s),
        );
        e.retry_after_s = Some(state.0.settings.retry_after_s);
        Err(e)
    } else {
        Ok(Json(Health { status: "ready" }))
    }
}

/// Counters in the Prometheus text format.
#[utoipa::path(get, path = "/metrics", tag = "health", responses((status = 200, content_type = "text/plain; version=0.0.4", body = String)))]
pub async fn get_metrics(State(state): State<AppState>) -> Response {
    ([(header::CONTENT_TYPE, "text/plain; version=0.0.4")], state.0.metrics.render()).into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 11, defect 10: a panic in a pool job aborted the whole server (rayon's default).
    /// Now a job that panics before it answers costs its request a 500, one that panics while
    /// streaming ends its stream with an error line, both count in `hpr_panics_total`, and the
    /// server goes on (the same state serves the next job).
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn regress_issue_11_10_a_panicking_job_costs_only_its_request() {
        let state = AppState::new(Settings { worker_threads: 1, ..Settings::default() }).unwrap();
        let (lines, rx) = open_stream(&state, 10.0, "HPR_FLIGHT_DEADLINE_S");
        let r = spawn_job(
            &state,
            "t",
            rx,
            Format::Ndjson,
            move |_reply| {
                let _keep = lines;
                panic!("a bug before the answer")
            },
            "flight",
        )
        .await;
        assert_eq!(r.unwrap_err().code(), ErrorCode::Internal);
        let (lines, rx) = open_stream(&state, 10.0, "HPR_FLIGHT_DEADLINE_S");
        let r = spawn_job(
            &state,
            "t",
            rx,
            Format::Ndjson,
            move |reply| {
                let _ = reply.send(Ok(()));
                let _ = lines.send(line_bytes("{\"type\":\"row\"}".into()));
                // Streaming through `contain`, as the flight's job does.
                let result = contain(|| -> u32 { panic!("a bug in the flight") });
                assert!(result.is_err());
                lines.finish(Some(line_bytes(stream::error_line("the server failed on this flight"))));
            },
            "flight",
        )
        .await
        .unwrap();
        let body = axum::body::to_bytes(r.into_body(), 1 << 20).await.unwrap();
        let text = String::from_utf8(body.to_vec()).unwrap();
        assert!(text.lines().last().unwrap().contains("\"type\":\"error\""), "{text}");
        // A panic in a job spawned on the sweep pool is caught by its handler, not an abort.
        let (tx, done) = oneshot::channel::<()>();
        state.0.pool.spawn(move || {
            let _tx = tx;
            panic!("a bug on the pool")
        });
        let _ = done.await;
        eventually(|| state.0.metrics.render().contains("hpr_panics_total 2")).await;
        // And the state still serves.
        let (lines, rx) = open_stream(&state, 10.0, "HPR_FLIGHT_DEADLINE_S");
        let r = spawn_job(
            &state,
            "t",
            rx,
            Format::Ndjson,
            move |reply| {
                let _ = reply.send(Ok(()));
                lines.finish(Some(line_bytes("{\"type\":\"summary\"}".into())));
            },
            "flight",
        )
        .await
        .unwrap();
        let body = axum::body::to_bytes(r.into_body(), 1 << 20).await.unwrap();
        assert_eq!(&body[..], b"{\"type\":\"summary\"}\n");
    }

    async fn eventually(f: impl Fn() -> bool) {
        for _ in 0..2000 {
            if f() {
                return;
            }
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        panic!("not within 10 s");
    }
}
