//! The work behind one streamed response: why it may stop (a deadline, the client gone or too
//! slow, the shutdown), the sending of its lines with a time limit, and the containment of a
//! panic to the one request that caused it.
//!
//! Each admitted single flight runs on a thread of its own and each sweep's coordinator too, so
//! a client that stops reading holds back only its own work (`send` waits for room at most
//! `HPR_SEND_TIMEOUT_S`, then gives up on that client). The tokio side watches the deadline, the
//! shutdown token and the channel's receiver, and raises the request's [`Stop`]; the work polls
//! it (one atomic load) at every integrator step and before every line.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;
use std::time::Duration;

use axum::body::Bytes;
use tokio::sync::mpsc;
use tokio_util::sync::CancellationToken;

/// Why a request's work stopped before its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum StopReason {
    /// The client closed its connection.
    ClientGone = 1,
    /// The request's wall-clock deadline passed.
    Deadline = 2,
    /// The server is shutting down.
    Shutdown = 3,
    /// The client did not take a line for `HPR_SEND_TIMEOUT_S`.
    SlowClient = 4,
    /// The work ended by itself (not a stop: it lets the watcher go).
    Finished = 5,
}

impl StopReason {
    /// All the reasons that stop work early, for the metrics.
    pub const EARLY: [StopReason; 4] =
        [StopReason::ClientGone, StopReason::Deadline, StopReason::Shutdown, StopReason::SlowClient];

    fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            1 => StopReason::ClientGone,
            2 => StopReason::Deadline,
            3 => StopReason::Shutdown,
            4 => StopReason::SlowClient,
            5 => StopReason::Finished,
            _ => return None,
        })
    }

    /// The label in `hpr_work_stopped_total{reason}`.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::ClientGone => "client_gone",
            StopReason::Deadline => "deadline",
            StopReason::Shutdown => "shutdown",
            StopReason::SlowClient => "slow_client",
            StopReason::Finished => "finished",
        }
    }
}

/// A request's stop flag: set once, by whoever sees the reason first.
pub struct Stop {
    reason: AtomicU8,
    /// Cancelled when the reason is set, for whoever waits (a blocked send, the watcher).
    woken: CancellationToken,
    /// The deadline, for the message.
    deadline: Duration,
    /// What the deadline's setting is called, for the message.
    deadline_setting: &'static str,
}

impl Stop {
    /// A flag for work with this deadline (named by its setting in messages).
    pub fn new(deadline: Duration, deadline_setting: &'static str) -> Arc<Self> {
        Arc::new(Self { reason: AtomicU8::new(0), woken: CancellationToken::new(), deadline, deadline_setting })
    }

    /// Raises the flag; the first reason wins. Returns whether this call set it.
    pub fn set(&self, r: StopReason) -> bool {
        let won = self.reason.compare_exchange(0, r as u8, Ordering::AcqRel, Ordering::Acquire).is_ok();
        if won {
            self.woken.cancel();
        }
        won
    }

    /// The reason, once set.
    #[inline]
    pub fn get(&self) -> Option<StopReason> {
        StopReason::from_u8(self.reason.load(Ordering::Acquire))
    }

    /// Whether the work should stop now (any reason but `Finished`).
    #[inline]
    pub fn stopped(&self) -> bool {
        matches!(self.get(), Some(r) if r != StopReason::Finished)
    }

    /// What the stream's last line says for a reason.
    pub fn message(&self, r: StopReason) -> String {
        match r {
            StopReason::ClientGone => "the client went away".into(),
            StopReason::Deadline => format!(
                "the request ran past its deadline of {} s ({}): ask for less, or loosen settings.tolerance",
                self.deadline.as_secs_f64(),
                self.deadline_setting
            ),
            StopReason::Shutdown => "the server is shutting down".into(),
            StopReason::SlowClient => "the client did not read the stream for too long".into(),
            StopReason::Finished => "finished".into(),
        }
    }

    /// The reason's message, when the work should stop (for `stream::fly_until`).
    pub fn check(&self) -> Option<String> {
        self.get().filter(|r| *r != StopReason::Finished).map(|r| self.message(r))
    }
}

/// Watches the deadline, the shutdown and the client for a request's work, and raises `stop`
/// on the first; ends when the work finishes. Holds a clone of the sender (to see the receiver
/// go), so the work must `finish` for the stream to end.
pub fn watch(stop: Arc<Stop>, tx: mpsc::Sender<Bytes>, shutdown: CancellationToken) {
    tokio::spawn(async move {
        tokio::select! {
            _ = tokio::time::sleep(stop.deadline) => { stop.set(StopReason::Deadline); }
            _ = shutdown.cancelled() => { stop.set(StopReason::Shutdown); }
            _ = tx.closed() => { stop.set(StopReason::ClientGone); }
            _ = stop.woken.cancelled() => {}
        }
    });
}

/// The producer's end of a stream: lines go out through a bounded channel, waiting for room at
/// most `send_timeout`, and not at all once the request is stopped.
pub struct Lines {
    tx: Option<mpsc::Sender<Bytes>>,
    stop: Arc<Stop>,
    rt: tokio::runtime::Handle,
    send_timeout: Duration,
}

impl Lines {
    /// Lines for `tx`, on runtime `rt` (the sending thread is not one of its threads).
    pub fn new(tx: mpsc::Sender<Bytes>, stop: Arc<Stop>, rt: tokio::runtime::Handle, send_timeout: Duration) -> Self {
        Self { tx: Some(tx), stop, rt, send_timeout }
    }

    /// The request's stop flag.
    pub fn stop(&self) -> &Arc<Stop> {
        &self.stop
    }

    /// Sends a chunk; an error (the reason's message) once the request is stopped, the client
    /// is gone, or the client took no chunk for `send_timeout`.
    pub fn send(&self, b: Bytes) -> Result<(), String> {
        // After a deadline or the shutdown the work still writes its ending, which the client
        // should get; a client gone or too slow gets nothing more.
        if let Some(r @ (StopReason::ClientGone | StopReason::SlowClient)) = self.stop.get() {
            return Err(self.stop.message(r));
        }
        self.push(b)
    }

    /// Ends the stream, with a last line of the server's own (the error that says why it
    /// stopped) when given, even after a deadline or the shutdown: only a client that is gone
    /// or too slow does not get it.
    pub fn finish(mut self, last: Option<Bytes>) {
        if let Some(b) = last {
            if !matches!(self.stop.get(), Some(StopReason::ClientGone | StopReason::SlowClient)) {
                let _ = self.push(b);
            }
        }
        self.tx = None;
        self.stop.set(StopReason::Finished);
    }

    fn push(&self, b: Bytes) -> Result<(), String> {
        let Some(tx) = &self.tx else { return Err(self.stop.message(StopReason::ClientGone)) };
        match tx.try_send(b) {
            Ok(()) => Ok(()),
            Err(mpsc::error::TrySendError::Closed(_)) => {
                self.stop.set(StopReason::ClientGone);
                Err(self.stop.message(StopReason::ClientGone))
            }
            Err(mpsc::error::TrySendError::Full(b)) => {
                // The client reads slower than the work writes: wait for room, but not for ever,
                // and not past a stop.
                let woken = self.stop.woken.clone();
                let r = self.rt.block_on(async {
                    tokio::select! {
                        r = tokio::time::timeout(self.send_timeout, tx.send(b)) => match r {
                            Ok(Ok(())) => Ok(()),
                            Ok(Err(_)) => Err(StopReason::ClientGone),
                            Err(_) => Err(StopReason::SlowClient),
                        },
                        _ = woken.cancelled() => Err(StopReason::Finished),
                    }
                });
                match r {
                    Ok(()) => Ok(()),
                    Err(StopReason::Finished) => {
                        // Woken by a stop raised elsewhere; after a deadline or the shutdown
                        // the last line still gets its chance in `finish`.
                        Err(self.stop.check().unwrap_or_else(|| self.stop.message(StopReason::ClientGone)))
                    }
                    Err(reason) => {
                        self.stop.set(reason);
                        Err(self.stop.message(reason))
                    }
                }
            }
        }
    }
}

impl Drop for Lines {
    fn drop(&mut self) {
        // Work that ends without `finish` (a panic) still lets the watcher and the stream go.
        self.stop.set(StopReason::Finished);
    }
}

/// The text of a panic's payload.
pub fn panic_message(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Runs `f`, turning a panic into an error with its message: one bad input costs its own
/// request, not the process.
pub fn contain<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(&*p))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A panic comes back as its message, and the next call works.
    #[test]
    fn regress_contain_returns_the_panic_message() {
        let r: Result<(), String> = contain(|| panic!("bad input {}", 7));
        assert_eq!(r, Err("bad input 7".to_string()));
        assert_eq!(contain(|| 2 + 2), Ok(4));
    }

    /// The first reason wins; `Finished` is not a stop.
    #[test]
    fn regress_stop_first_reason_wins() {
        let s = Stop::new(Duration::from_secs(1), "HPR_FLIGHT_DEADLINE_S");
        assert!(!s.stopped());
        assert!(s.set(StopReason::Deadline));
        assert!(!s.set(StopReason::ClientGone));
        assert_eq!(s.get(), Some(StopReason::Deadline));
        assert!(s.check().unwrap().contains("HPR_FLIGHT_DEADLINE_S"));
        let f = Stop::new(Duration::from_secs(1), "x");
        f.set(StopReason::Finished);
        assert!(!f.stopped() && f.check().is_none());
    }
}
