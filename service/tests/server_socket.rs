//! The server on a real socket (127.0.0.1, an ephemeral port): lines arrive as they are made,
//! a client that leaves stops its sweep, and SIGTERM ends open streams with an error line and
//! exits 0. Every wait is bounded in time.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use hpr_service::server::{serve, AppState, Settings};
use serde_json::{json, Value};
use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;
use tokio::time::timeout;

const WAIT: Duration = Duration::from_secs(60);

async fn start(settings: Settings) -> (SocketAddr, AppState) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let state = AppState::new(settings).unwrap();
    tokio::spawn(serve(listener, state.clone(), std::future::pending()));
    (addr, state)
}

/// Sends a POST as HTTP/1.0, so the body is close-delimited and each line can be read as it
/// comes; returns the status code and the reader positioned at the body.
async fn post(addr: SocketAddr, path: &str, body: &str) -> (u16, BufReader<TcpStream>) {
    let mut s = TcpStream::connect(addr).await.unwrap();
    let req = format!(
        "POST {path} HTTP/1.0\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    s.write_all(req.as_bytes()).await.unwrap();
    let mut r = BufReader::new(s);
    let mut status = String::new();
    timeout(WAIT, r.read_line(&mut status)).await.unwrap().unwrap();
    let code = status.split_whitespace().nth(1).unwrap().parse().unwrap();
    loop {
        let mut h = String::new();
        timeout(WAIT, r.read_line(&mut h)).await.unwrap().unwrap();
        if h == "\r\n" || h.is_empty() {
            break;
        }
    }
    (code, r)
}

async fn line(r: &mut BufReader<TcpStream>) -> Option<Value> {
    let mut l = String::new();
    let n = timeout(WAIT, r.read_line(&mut l)).await.expect("a line within the wait").unwrap();
    (n > 0).then(|| serde_json::from_str(&l).unwrap_or_else(|e| panic!("{e}: {l}")))
}

fn sweep_body(runs: u64) -> String {
    json!({
        "example": "hpr54-j", "runs": runs, "seed": 11,
        "overrides": {"/settings/tolerance": 1e-5},
        "dispersion": {"/rocket/components/2/mass_kg": {"normal": {"std": 0.05}, "scale": "relative"}},
        "output": {"progress_every": 1}
    })
    .to_string()
}

/// The first run line reaches the client while the sweep is still running (it is streamed,
/// not buffered): with a channel of two chunks and one run a chunk, the sweep cannot finish
/// before the client has read most of it. Then every line arrives, in order, aggregate last.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_socket_stream_arrives_line_by_line() {
    let (addr, state) =
        start(Settings { worker_threads: 1, sweep_batch: 1, channel_capacity: 2, ..Settings::default() }).await;
    let runs = 12;
    let (code, mut r) = post(addr, "/sweeps", &sweep_body(runs)).await;
    assert_eq!(code, 200);
    let first = line(&mut r).await.unwrap();
    assert_eq!(first["type"], "run");
    assert_eq!(
        state.0.metrics.sweeps_active.load(std::sync::atomic::Ordering::Relaxed),
        1,
        "the sweep is still running"
    );
    let mut lines = vec![first];
    while let Some(l) = line(&mut r).await {
        lines.push(l);
        assert!(lines.len() <= 2 * runs as usize + 1, "too many lines");
    }
    assert_eq!(lines.len(), 2 * runs as usize + 1, "run and progress lines for each run, and the aggregate");
    assert_eq!(lines.last().unwrap()["type"], "aggregate");
    let idx: Vec<u64> = lines.iter().filter(|l| l["type"] == "run").map(|l| l["index"].as_u64().unwrap()).collect();
    assert_eq!(idx, (0..runs).collect::<Vec<_>>());
}

/// A client that disconnects stops its sweep: the pool has no flight running within 100 ms of
/// the server noticing (each run checks the flag at every integrator step), and the sweep's
/// slot is free again.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_disconnect_stops_the_sweep() {
    let (addr, state) = start(Settings { worker_threads: 2, sweep_batch: 2, ..Settings::default() }).await;
    let (code, mut r) = post(addr, "/sweeps", &sweep_body(100_000)).await;
    assert_eq!(code, 200);
    assert_eq!(line(&mut r).await.unwrap()["type"], "run");
    assert!(state.pool_busy() > 0 || state.0.metrics.sweeps_active.load(std::sync::atomic::Ordering::Relaxed) == 1);
    drop(r);
    let t0 = Instant::now();
    let sweeps = || state.0.metrics.sweeps_active.load(std::sync::atomic::Ordering::Relaxed);
    while (state.pool_busy() > 0 || sweeps() > 0) && t0.elapsed() < Duration::from_secs(10) {
        tokio::time::sleep(Duration::from_millis(1)).await;
    }
    let idle_ms = t0.elapsed().as_secs_f64() * 1e3;
    eprintln!("pool idle {idle_ms:.1} ms after the client left");
    assert_eq!(state.pool_busy(), 0);
    assert_eq!(sweeps(), 0);
    // 100 ms: the bound, from the disconnect to an idle pool.
    assert!(idle_ms < 100.0, "the pool was idle only {idle_ms:.1} ms after the disconnect");
}

/// SIGTERM to `hpr serve`: the open stream ends with an error line, new connections are
/// refused, and the process exits 0 within the drain limit.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_sigterm_ends_streams_and_exits_zero() {
    use tokio::process::Command;
    let mut child = Command::new(env!("CARGO_BIN_EXE_hpr"))
        .args(["serve", "--addr", "127.0.0.1:0", "--worker-threads", "1", "--sweep-batch", "1", "--drain-s", "5"])
        .env("RUST_LOG", "warn")
        .stderr(std::process::Stdio::piped())
        .kill_on_drop(true)
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let addr: SocketAddr = loop {
        let mut l = String::new();
        let n = timeout(WAIT, err.read_line(&mut l)).await.unwrap().unwrap();
        assert!(n > 0, "the server exited before listening");
        if let Some(a) = l.trim().strip_prefix("hpr: listening on ") {
            break a.parse().unwrap();
        }
    };
    tokio::spawn(async move {
        // Keep reading the server's log so it never blocks on a full pipe.
        let mut l = String::new();
        while err.read_line(&mut l).await.map(|n| n > 0).unwrap_or(false) {
            l.clear();
        }
    });
    let (code, mut r) = post(addr, "/sweeps", &sweep_body(100_000)).await;
    assert_eq!(code, 200);
    assert_eq!(line(&mut r).await.unwrap()["type"], "run");
    let pid = child.id().unwrap();
    let t0 = Instant::now();
    assert!(std::process::Command::new("kill").args(["-TERM", &pid.to_string()]).status().unwrap().success());
    let mut last = None;
    let mut n = 0;
    while let Some(l) = line(&mut r).await {
        last = Some(l);
        n += 1;
        assert!(n < 100_000, "the stream did not end");
    }
    let last = last.expect("a last line");
    assert_eq!(last["type"], "error", "{last}");
    // The listener closes as the shutdown starts; allow it a moment after the stream's end.
    let mut refused = false;
    for _ in 0..100 {
        if TcpStream::connect(addr).await.is_err() {
            refused = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    assert!(refused, "no new connections after SIGTERM");
    let status = timeout(Duration::from_secs(10), child.wait()).await.expect("exit within the drain limit").unwrap();
    assert!(status.success(), "{status}");
    eprintln!("stream ended and process exited {:.0} ms after SIGTERM", t0.elapsed().as_secs_f64() * 1e3);
}
