//! Counters for `GET /metrics`, written out in the Prometheus text exposition format
//! (prometheus.io, "Exposition formats", text format 0.0.4). Atomics only: nothing here
//! takes a lock on the request path.

use std::fmt::Write;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Duration;

use super::error::ErrorCode;

/// Upper bounds of the flight duration histogram's buckets, s.
const BUCKETS_S: [f64; 10] = [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5, 1.0, 5.0];

const REASONS: [ErrorCode; 14] = [
    ErrorCode::MalformedJson,
    ErrorCode::InvalidValue,
    ErrorCode::PayloadTooLarge,
    ErrorCode::NotFound,
    ErrorCode::MethodNotAllowed,
    ErrorCode::Busy,
    ErrorCode::ShuttingDown,
    ErrorCode::UnsupportedMediaType,
    ErrorCode::RequestTimeout,
    ErrorCode::OverBudget,
    ErrorCode::Unauthorized,
    ErrorCode::RateLimited,
    ErrorCode::QuotaExceeded,
    ErrorCode::Internal,
];

/// The service's counters.
#[derive(Default)]
pub struct Metrics {
    flights_single: AtomicU64,
    flights_sweep: AtomicU64,
    buckets: [AtomicU64; 10],
    duration_count: AtomicU64,
    duration_sum_ns: AtomicU64,
    /// Sweeps streaming now.
    pub sweeps_active: AtomicU64,
    /// Flight streams open now.
    pub flights_active: AtomicU64,
    /// Flights running on the pool now.
    pub pool_busy: AtomicU64,
    sweeps_total: AtomicU64,
    rejected: [AtomicU64; 14],
    /// Connections open now.
    pub connections_open: AtomicU64,
    connections_total: AtomicU64,
    connections_refused: AtomicU64,
    stopped: [AtomicU64; 4],
    panics: AtomicU64,
    checks: AtomicU64,
    check_ns: AtomicU64,
    /// Jobs started on a worker and not finished (checks, single flights, sweep runs).
    pending: AtomicU64,
    /// Milliseconds since `epoch` at the last job's end (or at a start from idle).
    last_progress_ms: AtomicU64,
    epoch: std::sync::OnceLock<std::time::Instant>,
}

impl Metrics {
    /// A flight ended after `elapsed`; `sweep` tells a sweep's run from a single flight.
    pub fn flight_done(&self, elapsed: Duration, sweep: bool) {
        if sweep { &self.flights_sweep } else { &self.flights_single }.fetch_add(1, Relaxed);
        let s = elapsed.as_secs_f64();
        for (b, ub) in self.buckets.iter().zip(BUCKETS_S) {
            if s <= ub {
                b.fetch_add(1, Relaxed);
            }
        }
        self.duration_count.fetch_add(1, Relaxed);
        self.duration_sum_ns.fetch_add(elapsed.as_nanos() as u64, Relaxed);
    }

    /// A sweep started.
    pub fn sweep_started(&self) {
        self.sweeps_total.fetch_add(1, Relaxed);
    }

    fn now_ms(&self) -> u64 {
        self.epoch.get_or_init(std::time::Instant::now).elapsed().as_millis() as u64
    }

    /// A job starts on a worker thread.
    pub fn job_started(&self) {
        if self.pending.fetch_add(1, Relaxed) == 0 {
            // From idle: the wait for progress starts now, not at the last job's end.
            self.last_progress_ms.store(self.now_ms(), Relaxed);
        }
    }

    /// A job ended (however it ended).
    pub fn job_finished(&self) {
        self.last_progress_ms.store(self.now_ms(), Relaxed);
        self.pending.fetch_sub(1, Relaxed);
    }

    /// Whether jobs are waiting and none has finished for `limit`: the workers are wedged.
    pub fn wedged(&self, limit: Duration) -> bool {
        self.pending.load(Relaxed) > 0
            && self.now_ms().saturating_sub(self.last_progress_ms.load(Relaxed)) > limit.as_millis() as u64
    }

    /// A connection was accepted.
    pub fn connection_opened(&self) {
        self.connections_total.fetch_add(1, Relaxed);
        self.connections_open.fetch_add(1, Relaxed);
    }

    /// A connection closed.
    pub fn connection_closed(&self) {
        self.connections_open.fetch_sub(1, Relaxed);
    }

    /// A connection was refused at the cap.
    pub fn connection_refused(&self) {
        self.connections_refused.fetch_add(1, Relaxed);
    }

    /// Work stopped early for `r`.
    pub fn stopped(&self, r: super::work::StopReason) {
        if let Some(i) = super::work::StopReason::EARLY.iter().position(|x| *x == r) {
            self.stopped[i].fetch_add(1, Relaxed);
        }
    }

    /// A job panicked (and was contained).
    pub fn panicked(&self) {
        self.panics.fetch_add(1, Relaxed);
    }

    /// A request's check (building its flight) took `elapsed`.
    pub fn checked(&self, elapsed: Duration) {
        self.checks.fetch_add(1, Relaxed);
        self.check_ns.fetch_add(elapsed.as_nanos() as u64, Relaxed);
    }

    /// A request was refused.
    pub fn rejected(&self, code: ErrorCode) {
        if let Some(i) = REASONS.iter().position(|c| *c == code) {
            self.rejected[i].fetch_add(1, Relaxed);
        }
    }

    /// The text exposition.
    pub fn render(&self) -> String {
        let mut o = String::new();
        let _ = writeln!(o, "# HELP hpr_flights_total Flights flown, by kind (a single flight or a sweep's run).");
        let _ = writeln!(o, "# TYPE hpr_flights_total counter");
        let _ = writeln!(o, "hpr_flights_total{{kind=\"flight\"}} {}", self.flights_single.load(Relaxed));
        let _ = writeln!(o, "hpr_flights_total{{kind=\"sweep_run\"}} {}", self.flights_sweep.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_flight_duration_seconds Wall time of one flight on the pool.");
        let _ = writeln!(o, "# TYPE hpr_flight_duration_seconds histogram");
        for (b, ub) in self.buckets.iter().zip(BUCKETS_S) {
            let _ = writeln!(o, "hpr_flight_duration_seconds_bucket{{le=\"{ub}\"}} {}", b.load(Relaxed));
        }
        let count = self.duration_count.load(Relaxed);
        let _ = writeln!(o, "hpr_flight_duration_seconds_bucket{{le=\"+Inf\"}} {count}");
        let _ = writeln!(o, "hpr_flight_duration_seconds_sum {}", self.duration_sum_ns.load(Relaxed) as f64 * 1e-9);
        let _ = writeln!(o, "hpr_flight_duration_seconds_count {count}");
        let _ = writeln!(o, "# HELP hpr_sweeps_active Sweeps streaming now.");
        let _ = writeln!(o, "# TYPE hpr_sweeps_active gauge");
        let _ = writeln!(o, "hpr_sweeps_active {}", self.sweeps_active.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_sweeps_total Sweeps started.");
        let _ = writeln!(o, "# TYPE hpr_sweeps_total counter");
        let _ = writeln!(o, "hpr_sweeps_total {}", self.sweeps_total.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_flight_streams_active Flight streams open now.");
        let _ = writeln!(o, "# TYPE hpr_flight_streams_active gauge");
        let _ = writeln!(o, "hpr_flight_streams_active {}", self.flights_active.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_pool_busy_flights Flights running on the worker pool now.");
        let _ = writeln!(o, "# TYPE hpr_pool_busy_flights gauge");
        let _ = writeln!(o, "hpr_pool_busy_flights {}", self.pool_busy.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_requests_rejected_total Requests refused, by reason.");
        let _ = writeln!(o, "# TYPE hpr_requests_rejected_total counter");
        for (c, n) in REASONS.iter().zip(&self.rejected) {
            let _ = writeln!(o, "hpr_requests_rejected_total{{reason=\"{}\"}} {}", c.name(), n.load(Relaxed));
        }
        let _ = writeln!(o, "# HELP hpr_connections_open Client connections open now.");
        let _ = writeln!(o, "# TYPE hpr_connections_open gauge");
        let _ = writeln!(o, "hpr_connections_open {}", self.connections_open.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_connections_total Client connections accepted.");
        let _ = writeln!(o, "# TYPE hpr_connections_total counter");
        let _ = writeln!(o, "hpr_connections_total {}", self.connections_total.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_connections_refused_total Connections refused at HPR_MAX_CONNECTIONS.");
        let _ = writeln!(o, "# TYPE hpr_connections_refused_total counter");
        let _ = writeln!(o, "hpr_connections_refused_total {}", self.connections_refused.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_work_stopped_total Flights and sweeps stopped before their end, by reason.");
        let _ = writeln!(o, "# TYPE hpr_work_stopped_total counter");
        for (r, n) in super::work::StopReason::EARLY.iter().zip(&self.stopped) {
            let _ = writeln!(o, "hpr_work_stopped_total{{reason=\"{}\"}} {}", r.name(), n.load(Relaxed));
        }
        let _ = writeln!(o, "# HELP hpr_panics_total Jobs that panicked (a bug; each cost only its own request).");
        let _ = writeln!(o, "# TYPE hpr_panics_total counter");
        let _ = writeln!(o, "hpr_panics_total {}", self.panics.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_checks_total Requests checked (their flight built) on a worker.");
        let _ = writeln!(o, "# TYPE hpr_checks_total counter");
        let _ = writeln!(o, "hpr_checks_total {}", self.checks.load(Relaxed));
        let _ = writeln!(o, "# HELP hpr_check_seconds_total Time spent checking requests.");
        let _ = writeln!(o, "# TYPE hpr_check_seconds_total counter");
        let _ = writeln!(o, "hpr_check_seconds_total {}", self.check_ns.load(Relaxed) as f64 * 1e-9);
        let _ = writeln!(o, "# HELP hpr_jobs_pending Jobs started on a worker and not finished.");
        let _ = writeln!(o, "# TYPE hpr_jobs_pending gauge");
        let _ = writeln!(o, "hpr_jobs_pending {}", self.pending.load(Relaxed));
        o
    }
}
