//! The HTTP front door (`hpr serve`): axum on tokio for the sockets, a dedicated rayon pool
//! for the flights. Requests are checked before the 200 goes out (400 for malformed JSON, 422
//! with the field path for a wrong value, 413 for an oversized body, 503 with `Retry-After`
//! when every slot is taken); then the flight or sweep runs on the pool and its NDJSON lines
//! go through a bounded channel into the response body. The channel is the backpressure: a
//! slow reader holds its own flight back, not the server. A closed channel (the client left)
//! or the shutdown token stops the work; after the shutdown token every open stream ends with
//! an error line and the drain has a time limit.

pub mod error;
pub mod metrics;
pub mod openapi;

use std::convert::Infallible;
use std::future::{Future, IntoFuture};
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::body::{Body, Bytes};
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Path, State};
use axum::http::{header, HeaderValue, Method, Request, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::Serialize;
use tokio::sync::{mpsc, OwnedSemaphorePermit, Semaphore};
use tokio_util::sync::CancellationToken;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::request_id::{MakeRequestId, PropagateRequestIdLayer, RequestId, SetRequestIdLayer};
use tower_http::trace::{DefaultOnResponse, TraceLayer};

use crate::examples;
use crate::output::Format;
use crate::request::{parse_body, FlightLimits, FlightRequest};
use crate::stream;
use crate::sweep::{run_sweep, RunHooks, SweepLimits, SweepRequest, SweepStop};
use error::{ApiError, ErrorCode};
use metrics::Metrics;

/// The server's settings, from flags or environment variables (`hpr serve --help`).
#[derive(clap::Args, Clone, Debug, Serialize)]
pub struct Settings {
    /// Address to listen on.
    #[arg(long, env = "HPR_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Threads of the flight pool (0: one per core).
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
    /// Chunks buffered between the pool and a response body.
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
        }
    }
}

impl Settings {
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
    pub metrics: Metrics,
    pool: rayon::ThreadPool,
}

/// The handlers' state: one cloneable handle.
#[derive(Clone)]
pub struct AppState(pub Arc<Inner>);

impl AppState {
    /// State for these settings, with its own flight pool.
    pub fn new(settings: Settings) -> std::io::Result<Self> {
        let threads = if settings.worker_threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            settings.worker_threads
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("hpr-flight-{i}"))
            .build()
            .map_err(std::io::Error::other)?;
        Ok(Self(Arc::new(Inner {
            flights: Arc::new(Semaphore::new(settings.max_flights)),
            sweeps: Arc::new(Semaphore::new(settings.max_sweeps)),
            shutdown: CancellationToken::new(),
            metrics: Metrics::default(),
            pool,
            settings,
        })))
    }

    /// The shutdown token: cancelling it ends every stream with an error line.
    pub fn shutdown_token(&self) -> &CancellationToken {
        &self.0.shutdown
    }

    /// Threads of the flight pool.
    pub fn pool_threads(&self) -> usize {
        self.0.pool.current_num_threads()
    }

    /// Flights running on the pool now.
    pub fn pool_busy(&self) -> u64 {
        self.0.metrics.pool_busy.load(Relaxed)
    }

    fn reject(&self, e: ApiError) -> ApiError {
        self.0.metrics.rejected(e.code());
        tracing::info!(code = e.code().name(), status = e.status.as_u16(), reason = %e.body.error.reason, "request refused");
        e
    }
}

/// Gives each request an id (`x-request-id`, kept if the client sent one).
#[derive(Clone, Default)]
struct Ids(Arc<AtomicU64>);

impl MakeRequestId for Ids {
    fn make_request_id<B>(&mut self, _r: &Request<B>) -> Option<RequestId> {
        let n = self.0.fetch_add(1, Relaxed);
        HeaderValue::from_str(&format!("hpr-{:x}-{n}", std::process::id())).ok().map(RequestId::new)
    }
}

fn cors(origins: &[String]) -> CorsLayer {
    let layer = CorsLayer::new()
        .allow_methods([Method::GET, Method::POST])
        .allow_headers([header::CONTENT_TYPE])
        .expose_headers([header::HeaderName::from_static("x-request-id"), header::RETRY_AFTER]);
    if origins.iter().any(|o| o == "*") {
        layer.allow_origin(AllowOrigin::any())
    } else {
        layer.allow_origin(AllowOrigin::list(origins.iter().filter_map(|o| HeaderValue::from_str(o).ok())))
    }
}

/// The router with every route and layer. No compression layer: it would buffer the NDJSON
/// streams.
pub fn app(state: AppState) -> Router {
    let settings = &state.0.settings;
    let trace = TraceLayer::new_for_http()
        .make_span_with(|r: &Request<Body>| {
            let id = r.headers().get("x-request-id").and_then(|v| v.to_str().ok()).unwrap_or("-");
            tracing::info_span!("request", method = %r.method(), path = %r.uri().path(), request_id = %id)
        })
        // One line a response at info, with its status and the time to its head (a stream's body
        // goes on after it).
        .on_response(DefaultOnResponse::new().level(tracing::Level::INFO));
    let api = Router::new()
        .route("/flights", post(post_flight))
        .route("/sweeps", post(post_sweep))
        .route("/examples", get(get_examples))
        .route("/examples/{name}", get(get_example))
        .route("/healthz", get(healthz))
        .route("/readyz", get(readyz))
        .route("/metrics", get(get_metrics))
        .method_not_allowed_fallback(|| async {
            ApiError::new(
                StatusCode::METHOD_NOT_ALLOWED,
                ErrorCode::MethodNotAllowed,
                None,
                "the route has no such method; see /docs",
            )
        })
        .layer(DefaultBodyLimit::max(settings.max_body_bytes))
        .with_state(state.clone());
    let docs: Router = utoipa_swagger_ui::SwaggerUi::new("/docs").url("/openapi.json", openapi::spec()).into();
    api.merge(docs).fallback(|| async { ApiError::not_found("no such route; see /docs") }).layer(
        tower::ServiceBuilder::new()
            .layer(SetRequestIdLayer::x_request_id(Ids::default()))
            .layer(trace)
            .layer(PropagateRequestIdLayer::x_request_id())
            .layer(cors(&settings.cors_origins)),
    )
}

/// Serves `state` on `listener` until `signal` resolves or the shutdown token is cancelled,
/// then ends the open streams with an error line and drains for at most `drain_s`.
pub async fn serve(
    listener: tokio::net::TcpListener,
    state: AppState,
    signal: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let token = state.shutdown_token().clone();
    let drain = Duration::from_secs_f64(state.0.settings.drain_s.max(0.0));
    let t = token.clone();
    let server = axum::serve(listener, app(state)).with_graceful_shutdown(async move {
        tokio::select! {
            _ = signal => {}
            _ = t.cancelled() => {}
        }
        tracing::info!("shutting down: no new connections, ending open streams");
        t.cancel();
    });
    let mut task = tokio::spawn(server.into_future());
    tokio::select! {
        r = &mut task => return r.map_err(std::io::Error::other)?,
        _ = token.cancelled() => {}
    }
    match tokio::time::timeout(drain, &mut task).await {
        Ok(r) => r.map_err(std::io::Error::other)?,
        Err(_) => {
            tracing::warn!(drain_s = drain.as_secs_f64(), "the drain took too long: closing the remaining connections");
            task.abort();
            Ok(())
        }
    }
}

/// Turns the channel into a response body of `format`. An NDJSON body ends with an error line
/// on shutdown at once; the other formats end with their own error ending, which the stopped
/// work writes (an unclosed document would not parse).
fn stream_body(rx: mpsc::Receiver<Bytes>, token: CancellationToken, format: Format) -> Response {
    let ndjson = format == Format::Ndjson;
    let s = futures_util::stream::unfold((rx, token, false), move |(mut rx, token, done)| async move {
        if done {
            return None;
        }
        tokio::select! {
            biased;
            _ = token.cancelled(), if ndjson => {
                let mut line = stream::error_line("the server is shutting down").into_bytes();
                line.push(b'\n');
                Some((Ok::<_, Infallible>(Bytes::from(line)), (rx, token, true)))
            }
            m = rx.recv() => m.map(|b| (Ok(b), (rx, token, false))),
        }
    });
    let mut r = Response::new(Body::from_stream(s));
    let h = r.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(format.content_type()));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    h.insert("x-accel-buffering", HeaderValue::from_static("no"));
    r
}

fn body_bytes(state: &AppState, body: Result<Bytes, BytesRejection>) -> Result<Bytes, ApiError> {
    body.map_err(|r| {
        if r.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::new(
                StatusCode::PAYLOAD_TOO_LARGE,
                ErrorCode::PayloadTooLarge,
                None,
                format!("the body is larger than the server's limit of {} bytes", state.0.settings.max_body_bytes),
            )
        } else {
            ApiError::new(StatusCode::BAD_REQUEST, ErrorCode::MalformedJson, None, r.body_text())
        }
    })
}

fn slot(state: &AppState, sem: &Arc<Semaphore>, what: &str) -> Result<OwnedSemaphorePermit, ApiError> {
    if state.0.shutdown.is_cancelled() {
        return Err(ApiError::shutting_down());
    }
    sem.clone().try_acquire_owned().map_err(|_| ApiError::busy(what, state.0.settings.retry_after_s))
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
        (status = 413, description = "Body too large", body = error::ErrorBody),
        (status = 422, description = "A value is wrong; `path` names it", body = error::ErrorBody),
        (status = 503, description = "Every flight slot is taken (see Retry-After), or shutting down", body = error::ErrorBody),
    )
)]
pub async fn post_flight(
    State(state): State<AppState>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    start_flight(&state, body).await.map_err(|e| state.reject(e))
}

/// Runs `f` on the flight pool and waits for it: building a flight is CPU work (about a
/// millisecond), which stays off tokio's threads.
async fn on_pool<T: Send + 'static>(state: &AppState, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = tokio::sync::oneshot::channel();
    state.0.pool.spawn(move || {
        let _ = tx.send(f());
    });
    rx.await.expect("the pool runs every job it is given")
}

async fn start_flight(state: &AppState, body: Result<Bytes, BytesRejection>) -> Result<Response, ApiError> {
    let body = body_bytes(state, body)?;
    let req: FlightRequest = parse_body(&body)?;
    let limits = state.0.settings.flight_limits();
    let checked = on_pool(state, move || req.check(&limits)).await?;
    let format = checked.format;
    let permit = slot(state, &state.0.flights, "flight")?;
    let (tx, rx) = mpsc::channel::<Bytes>(state.0.settings.channel_capacity.max(1));
    let token = state.0.shutdown.clone();
    let inner = state.0.clone();
    let span = tracing::Span::current();
    inner.metrics.flights_active.fetch_add(1, Relaxed);
    state.0.pool.spawn(move || {
        let _g = span.enter();
        let m = &inner.metrics;
        m.pool_busy.fetch_add(1, Relaxed);
        let t0 = Instant::now();
        let mut writer = checked.format.flight_writer(checked.context());
        let cancel = || token.is_cancelled();
        let result = stream::fly(&checked.sim, checked.rows_every_s, checked.max_rows, &mut *writer, &cancel, |chunk| {
            tx.blocking_send(Bytes::from(chunk)).map_err(|_| "the client went away".to_string())
        });
        m.flight_done(t0.elapsed(), false);
        m.pool_busy.fetch_sub(1, Relaxed);
        m.flights_active.fetch_sub(1, Relaxed);
        match result {
            Ok(s) => tracing::info!(termination = %s.termination, steps = s.steps, elapsed_ms = t0.elapsed().as_secs_f64() * 1e3, "flight done"),
            Err(e) => tracing::info!(error = %e, "flight ended early"),
        }
        drop(permit);
    });
    Ok(stream_body(rx, state.0.shutdown.clone(), format))
}

struct Hooks<'a>(&'a Metrics);

impl RunHooks for Hooks<'_> {
    fn started(&self) {
        self.0.pool_busy.fetch_add(1, Relaxed);
    }
    fn finished(&self, elapsed: Duration) {
        self.0.flight_done(elapsed, true);
        self.0.pool_busy.fetch_sub(1, Relaxed);
    }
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
        (status = 413, description = "Body too large", body = error::ErrorBody),
        (status = 422, description = "A value is wrong; `path` names it", body = error::ErrorBody),
        (status = 503, description = "Every sweep slot is taken (see Retry-After), or shutting down", body = error::ErrorBody),
    )
)]
pub async fn post_sweep(
    State(state): State<AppState>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    start_sweep(&state, body).await.map_err(|e| state.reject(e))
}

async fn start_sweep(state: &AppState, body: Result<Bytes, BytesRejection>) -> Result<Response, ApiError> {
    let body = body_bytes(state, body)?;
    let req: SweepRequest = parse_body(&body)?;
    let limits = state.0.settings.sweep_limits();
    let plan = on_pool(state, move || req.check(&limits)).await?;
    let format = plan.format();
    let permit = slot(state, &state.0.sweeps, "sweep")?;
    let (tx, rx) = mpsc::channel::<Bytes>(state.0.settings.channel_capacity.max(1));
    let token = state.0.shutdown.clone();
    let inner = state.0.clone();
    let span = tracing::Span::current();
    inner.metrics.sweeps_active.fetch_add(1, Relaxed);
    inner.metrics.sweep_started();
    // The sweep's coordinator waits on the channel, so it has a thread of its own: a slow
    // reader then holds back its own sweep and no pool thread.
    let spawned = std::thread::Builder::new().name("hpr-sweep".into()).spawn(move || {
        let _g = span.enter();
        let t0 = Instant::now();
        let cancel = || token.is_cancelled() || tx.is_closed();
        let mut writer = plan.writer();
        let result = run_sweep(
            &plan,
            &inner.pool,
            inner.settings.sweep_batch,
            &cancel,
            &Hooks(&inner.metrics),
            &mut *writer,
            |chunk, _| tx.blocking_send(Bytes::from(chunk)).map_err(|_| "the client went away".to_string()),
        );
        inner.metrics.sweeps_active.fetch_sub(1, Relaxed);
        drop(permit);
        match result {
            Ok(a) => tracing::info!(
                runs = a.runs,
                failed = a.failed.total,
                elapsed_ms = t0.elapsed().as_secs_f64() * 1e3,
                "sweep done"
            ),
            Err(SweepStop::Cancelled { done }) => tracing::info!(done, "sweep stopped: client gone or shutdown"),
            Err(e) => tracing::info!(error = %e, "sweep stopped"),
        }
    });
    if spawned.is_err() {
        state.0.metrics.sweeps_active.fetch_sub(1, Relaxed);
        return Err(ApiError::busy("sweep", state.0.settings.retry_after_s));
    }
    Ok(stream_body(rx, state.0.shutdown.clone(), format))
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
            "no example named {name:?}; the examples are {}",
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

/// The server takes new work (503 once it is shutting down).
#[utoipa::path(get, path = "/readyz", tag = "health", responses((status = 200, body = Health), (status = 503, body = error::ErrorBody)))]
pub async fn readyz(State(state): State<AppState>) -> Result<Json<Health>, ApiError> {
    if state.0.shutdown.is_cancelled() {
        Err(ApiError::shutting_down())
    } else {
        Ok(Json(Health { status: "ready" }))
    }
}

/// Counters in the Prometheus text format.
#[utoipa::path(get, path = "/metrics", tag = "health", responses((status = 200, content_type = "text/plain; version=0.0.4", body = String)))]
pub async fn get_metrics(State(state): State<AppState>) -> Response {
    ([(header::CONTENT_TYPE, "text/plain; version=0.0.4")], state.0.metrics.render()).into_response()
}

/// Sets up logging: `RUST_LOG` filters (default `info`); JSON lines on `json`.
pub fn init_logging(json: bool) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let b = tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr);
    let _ = if json { b.json().with_current_span(true).with_span_list(false).try_init() } else { b.try_init() };
}
