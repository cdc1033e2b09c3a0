//! The socket side of `hpr serve`: the accept loop, with a cap on open connections, a time
//! limit on each request's head (which is also the idle limit of a kept-alive connection), a
//! gauge of open connections, and the shutdown: stop accepting, close the connections that
//! have no request in progress at once, let the others finish their streams (which end with an
//! error line), and wait for them at most `HPR_DRAIN_S`.
//!
//! axum's own `serve` sets no timer on a connection, so a client that sends half a request head
//! kept its connection (and a file descriptor) for ever; hyper's HTTP/1 connection with a timer
//! closes it after `HPR_HEADER_TIMEOUT_S`. The body's time limit is the handlers' (they read it).

use std::convert::Infallible;
use std::future::Future;
use std::pin::Pin;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

use axum::body::{Body, Bytes};
use axum::Router;
use hyper_util::rt::{TokioIo, TokioTimer};
use tokio::io::AsyncWriteExt;
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::Semaphore;
use tokio_util::sync::CancellationToken;
use tokio_util::task::TaskTracker;
use tower::ServiceExt;

use super::AppState;

/// The largest request head hyper buffers, bytes (its minimum is 8 KiB). A longer head is
/// refused by hyper with 431.
const MAX_HEAD_BYTES: usize = 64 << 10;

/// What a connection over the cap gets before it is closed.
const REFUSED: &[u8] = b"HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/json\r\nretry-after: 1\r\nconnection: close\r\ncontent-length: 101\r\n\r\n{\"error\":{\"code\":\"busy\",\"reason\":\"the server has as many connections open as it takes: retry later\"}}";

/// Serves `state` on `listener` until `signal` resolves or the shutdown token is cancelled,
/// then ends the open streams with an error line and drains for at most `HPR_DRAIN_S`.
pub async fn serve(
    listener: TcpListener,
    state: AppState,
    signal: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let token = state.shutdown_token().clone();
    let settings = &state.0.settings;
    let drain = Duration::from_secs_f64(settings.drain_s);
    let t = token.clone();
    tokio::spawn(async move {
        tokio::select! {
            _ = signal => {
                tracing::info!("shutting down: no new connections, ending open streams");
                t.cancel();
            }
            _ = t.cancelled() => {}
        }
    });
    let tracker = TaskTracker::new();
    let conns = Arc::new(Semaphore::new(settings.max_connections));
    if let Some(addr) = settings.metrics_addr {
        let metrics_listener = TcpListener::bind(addr).await?;
        tracing::info!(addr = %addr, "metrics on their own listener");
        // A few connections are enough for scrapers.
        let cap = Arc::new(Semaphore::new(16));
        let router = super::metrics_app(state.clone());
        tracker.spawn(accept(metrics_listener, router, state.clone(), cap, tracker.clone(), token.clone()));
    }
    accept(listener, super::app(state.clone()), state.clone(), conns, tracker.clone(), token.clone()).await;
    tracker.close();
    if tokio::time::timeout(drain, tracker.wait()).await.is_err() {
        tracing::warn!(
            drain_s = drain.as_secs_f64(),
            open = state.0.metrics.connections_open.load(Ordering::Relaxed),
            "the drain took too long: closing the remaining connections"
        );
    }
    Ok(())
}

async fn accept(
    listener: TcpListener,
    router: Router,
    state: AppState,
    cap: Arc<Semaphore>,
    tracker: TaskTracker,
    token: CancellationToken,
) {
    loop {
        let (sock, _peer) = tokio::select! {
            _ = token.cancelled() => return,
            r = listener.accept() => match r {
                Ok(x) => x,
                Err(e) => {
                    // Out of descriptors or a connection reset before its accept: wait a
                    // moment rather than spin.
                    tracing::warn!(error = %e, "accept failed");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
        };
        let Ok(permit) = cap.clone().try_acquire_owned() else {
            state.0.metrics.connection_refused();
            tracker.spawn(refuse(sock));
            continue;
        };
        let _ = sock.set_nodelay(true);
        state.0.metrics.connection_opened();
        let (router, state, token) = (router.clone(), state.clone(), token.clone());
        tracker.spawn(async move {
            connection(sock, router, &state, token).await;
            state.0.metrics.connection_closed();
            drop(permit);
        });
    }
}

/// Answers a connection over the cap with a 503 (if it takes it within a second) and closes it.
async fn refuse(mut sock: TcpStream) {
    let _ = tokio::time::timeout(Duration::from_secs(1), async {
        let _ = sock.write_all(REFUSED).await;
        let _ = sock.shutdown().await;
    })
    .await;
}

async fn connection(sock: TcpStream, router: Router, state: &AppState, token: CancellationToken) {
    let active = Arc::new(AtomicUsize::new(0));
    let a = active.clone();
    let svc = hyper::service::service_fn(move |req: hyper::Request<hyper::body::Incoming>| {
        let guard = Active::new(a.clone());
        let router = router.clone();
        async move {
            let resp = router.oneshot(req.map(Body::new)).await.unwrap_or_else(|e: Infallible| match e {});
            Ok::<_, Infallible>(resp.map(|b| Guarded { inner: b, _guard: guard }))
        }
    });
    let settings = &state.0.settings;
    let mut builder = hyper::server::conn::http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(Duration::from_secs_f64(settings.header_timeout_s))
        .max_buf_size(MAX_HEAD_BYTES)
        .keep_alive(true);
    let conn = builder.serve_connection(TokioIo::new(sock), svc);
    tokio::pin!(conn);
    tokio::select! {
        r = conn.as_mut() => {
            if let Err(e) = r {
                tracing::debug!(error = %e, "connection ended with an error");
            }
        }
        _ = token.cancelled() => {
            if active.load(Ordering::Acquire) == 0 {
                // Idle, or still sending its head: nothing is owed to it.
                return;
            }
            conn.as_mut().graceful_shutdown();
            let _ = conn.await;
        }
    }
}

/// Counts a request as in progress from its head until its response body ends.
struct Active(Arc<AtomicUsize>);

impl Active {
    fn new(n: Arc<AtomicUsize>) -> Self {
        n.fetch_add(1, Ordering::AcqRel);
        Self(n)
    }
}

impl Drop for Active {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

/// A response body that keeps its request counted as in progress until it is dropped.
struct Guarded {
    inner: Body,
    _guard: Active,
}

impl http_body::Body for Guarded {
    type Data = Bytes;
    type Error = axum::Error;

    fn poll_frame(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<http_body::Frame<Self::Data>, Self::Error>>> {
        Pin::new(&mut self.get_mut().inner).poll_frame(cx)
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> http_body::SizeHint {
        self.inner.size_hint()
    }
}
