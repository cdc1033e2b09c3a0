//! Issue 11, "a service you can put on the internet": one regression test (or a few) for each
//! numbered defect, each on a real server on 127.0.0.1 (or the real binary) and each bounded in
//! time, so that the old hang fails the test instead of stalling it. Every test states what it
//! did before the fix.

use std::net::SocketAddr;
use std::sync::atomic::Ordering::Relaxed;
use std::time::{Duration, Instant};

use hpr_service::server::{serve, AppState, Settings};
use serde_json::{json, Value};
use tokio::io::{AsyncBufReadExt, AsyncReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;
use tokio::time::timeout;

/// The longest any single wait here may take: far beyond what each should need, so that only
/// a hang trips it.
const WAIT: Duration = Duration::from_secs(30);

async fn start(settings: Settings) -> (SocketAddr, AppState) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let state = AppState::new(settings).unwrap();
    tokio::spawn(serve(listener, state.clone(), std::future::pending()));
    (addr, state)
}

fn small() -> Settings {
    Settings { worker_threads: 2, ..Settings::default() }
}

/// One request on a fresh connection, HTTP/1.0 (the body ends at the close); returns the
/// status, the head and the body, within `WAIT`.
async fn request(addr: SocketAddr, method: &str, path: &str, headers: &str, body: &str) -> (u16, String, String) {
    let mut s = TcpStream::connect(addr).await.unwrap();
    let req =
        format!("{method} {path} HTTP/1.0\r\nHost: 127.0.0.1\r\n{headers}Content-Length: {}\r\n\r\n{body}", body.len());
    s.write_all(req.as_bytes()).await.unwrap();
    let mut out = Vec::new();
    timeout(WAIT, s.read_to_end(&mut out)).await.expect("the response within the wait").unwrap();
    let text = String::from_utf8_lossy(&out).to_string();
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let code = head.split_whitespace().nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
    (code, head.to_string(), body.to_string())
}

async fn post_json(addr: SocketAddr, path: &str, body: &Value) -> (u16, String, String) {
    request(addr, "POST", path, "Content-Type: application/json\r\n", &body.to_string()).await
}

fn lines(body: &str) -> Vec<Value> {
    body.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}"))).collect()
}

/// Waits (bounded) until `f` holds.
async fn eventually(what: &str, limit: Duration, f: impl Fn() -> bool) -> Duration {
    let t0 = Instant::now();
    while !f() {
        assert!(t0.elapsed() < limit, "{what}: not within {limit:?}");
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    t0.elapsed()
}

/// A flight that costs a good part of a second of a core (0.65 s measured here, alone) and
/// streams nothing but its summary: RK4 at 1e-4 s with the step cap raised to 10^6.
fn slow_flight() -> Value {
    json!({"example": "hpr54-j",
           "overrides": {"/settings/integrator": "rk4", "/settings/rk4_step_s": 1e-4, "/settings/max_steps": 1_000_000},
           "output": {"rows_every_s": 0}})
}

// ---- Defect 1: an endless rejection loop ----------------------------------------------------

/// The issue's request: a 1e-12 s burn. Before the fix its check passed, the 200 went out and
/// the flight pinned a core for ever (the step onto each knot interval was rejected and retried
/// at the same size); now the curve is refused with a 422 naming the field, in milliseconds.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_1_unresolvable_burn_is_422() {
    let (addr, _) = start(small()).await;
    let body = json!({"example": "hpr98-l", "overrides": {"/motors/0/thrust/parametric/burn_time_s": 1e-12},
                      "output": {"rows_every_s": 0}});
    let (code, _, body) = post_json(addr, "/flights", &body).await;
    assert_eq!(code, 422, "{body}");
    let v: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["error"]["path"], "flight.motors[0].thrust.parametric.burn_time_s", "{v}");
    // A curve given as points is refused by the engine's own check, at the knot.
    let pts = json!({"example": "hpr54-j",
        "overrides": {"/motors/0/thrust": {"points": [[0.0, 0.0], [1e-9, 500.0], [1.0, 500.0], [1.1, 0.0]]}}});
    let (code, _, body) = post_json(addr, "/flights", &pts).await;
    assert_eq!(code, 422, "{body}");
    assert!(body.contains("closer than the integrator resolves"), "{body}");
}

// ---- Defect 2: slow readers park the pool ---------------------------------------------------

/// Two clients that stop reading their flights' streams (4 KB receive buffers) used to block
/// both pool threads in `blocking_send`, and every other request hung. Now each single flight
/// has its own thread: a third client's flight and a sweep finish while the two wait, and after
/// `HPR_SEND_TIMEOUT_S` (1 s here) the two stalled flights are stopped as slow clients.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_2_slow_readers_hold_back_only_themselves() {
    let (addr, state) = start(Settings { send_timeout_s: 1.0, channel_capacity: 2, ..small() }).await;
    let mut stalled = Vec::new();
    for _ in 0..2 {
        let sock = tokio::net::TcpSocket::new_v4().unwrap();
        sock.set_recv_buffer_size(4096).unwrap();
        let mut s = sock.connect(addr).await.unwrap();
        let body = json!({"example": "hpr98-l", "output": {"rows_every_s": 0.001}}).to_string();
        let req = format!(
            "POST /flights HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        );
        s.write_all(req.as_bytes()).await.unwrap();
        stalled.push(s); // never read
    }
    eventually("two stalled flights running", WAIT, || state.0.metrics.flights_active.load(Relaxed) == 2).await;
    let t0 = Instant::now();
    let (code, _, body) =
        post_json(addr, "/flights", &json!({"example": "hpr54-j", "output": {"rows_every_s": 0}})).await;
    assert_eq!(code, 200);
    assert_eq!(lines(&body).last().unwrap()["type"], "summary");
    let sweep = json!({"example": "hpr54-j", "runs": 4, "seed": 1,
                       "dispersion": {"wind.east_m_s": {"normal": {"std": 1.0}}}});
    let (code, _, body) = post_json(addr, "/sweeps", &sweep).await;
    assert_eq!(code, 200);
    assert_eq!(lines(&body).last().unwrap()["type"], "aggregate");
    println!("flight and sweep beside two stalled readers: {:.0} ms", t0.elapsed().as_secs_f64() * 1e3);
    let m = &state.0.metrics;
    eventually("the stalled flights stopped", WAIT, || m.flights_active.load(Relaxed) == 0).await;
    assert!(m.render().contains("hpr_work_stopped_total{reason=\"slow_client\"} 2"), "{}", m.render());
    drop(stalled);
}

// ---- Defect 3: connection timeouts, cap, early 413, gauge ----------------------------------

/// Half a request head used to hold its connection for ever; now it is closed after
/// `HPR_HEADER_TIMEOUT_S` (1 s here), and so is an idle kept-alive connection.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_3_header_and_idle_timeouts() {
    let (addr, state) = start(Settings { header_timeout_s: 1.0, ..small() }).await;
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(b"POST /flights HTTP/1.1\r\nHost: x\r\n").await.unwrap();
    let t0 = Instant::now();
    let mut buf = [0u8; 256];
    let n = timeout(Duration::from_secs(10), s.read(&mut buf)).await.expect("closed within 10 s").unwrap_or(0);
    let closed = t0.elapsed();
    assert!(n == 0 || String::from_utf8_lossy(&buf[..n]).contains("408"), "{:?}", String::from_utf8_lossy(&buf[..n]));
    assert!(closed >= Duration::from_millis(900) && closed < Duration::from_secs(5), "closed after {closed:?}");
    // Idle after a complete request on a kept-alive connection.
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n").await.unwrap();
    let mut r = BufReader::new(s);
    let mut status = String::new();
    r.read_line(&mut status).await.unwrap();
    assert!(status.contains("200"), "{status}");
    let t0 = Instant::now();
    let mut rest = Vec::new();
    timeout(Duration::from_secs(10), r.read_to_end(&mut rest)).await.expect("idle connection closed").ok();
    assert!(t0.elapsed() < Duration::from_secs(5), "idle kept {:?}", t0.elapsed());
    eventually("no connection open", WAIT, || state.0.metrics.connections_open.load(Relaxed) == 0).await;
}

/// A body announced at 1,000 bytes of which 10 arrive used to be waited for without end; now
/// it gets 408 after `HPR_BODY_TIMEOUT_S`. A Content-Length over the limit gets 413 at once,
/// before any of the body is sent.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_3_body_timeout_and_early_413() {
    let (addr, _) = start(Settings { body_timeout_s: 1.0, ..small() }).await;
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(b"POST /flights HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{\"example\"")
        .await
        .unwrap();
    let mut r = BufReader::new(s);
    let mut status = String::new();
    timeout(Duration::from_secs(10), r.read_line(&mut status)).await.expect("an answer within 10 s").unwrap();
    assert!(status.contains("408"), "{status}");
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(
        b"POST /flights HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000000000\r\n\r\n",
    )
    .await
    .unwrap();
    let mut r = BufReader::new(s);
    let mut status = String::new();
    timeout(Duration::from_secs(5), r.read_line(&mut status)).await.expect("413 at once").unwrap();
    assert!(status.contains("413"), "{status}");
}

/// With `HPR_MAX_CONNECTIONS` = 4 open, the fifth gets 503 and is closed, and the gauge counts
/// the four (before: no cap, 2,000 half-open connections held 2,012 descriptors).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_3_connection_cap_and_gauge() {
    let (addr, state) = start(Settings { max_connections: 4, ..small() }).await;
    let mut held = Vec::new();
    for _ in 0..4 {
        let mut s = TcpStream::connect(addr).await.unwrap();
        s.write_all(b"GET /hea").await.unwrap();
        held.push(s);
    }
    eventually("four connections open", WAIT, || state.0.metrics.connections_open.load(Relaxed) == 4).await;
    let (code, head, body) = request(addr, "GET", "/healthz", "", "").await;
    assert_eq!(code, 503, "{head}");
    assert!(head.to_ascii_lowercase().contains("retry-after: 1"), "{head}");
    assert!(body.contains("\"busy\""), "{body}");
    assert!(state.0.metrics.render().contains("hpr_connections_open 4"));
    assert!(state.0.metrics.render().contains("hpr_connections_refused_total 1"));
    drop(held);
    eventually("the held connections closed", WAIT, || state.0.metrics.connections_open.load(Relaxed) == 0).await;
    assert_eq!(request(addr, "GET", "/healthz", "", "").await.0, 200);
}

/// Spawns `hpr serve` with these extra arguments and environment, and returns the child and
/// its address once it says it listens (its stderr is kept in the returned buffer's task).
async fn spawn_server(
    args: &[&str],
    env: &[(&str, &str)],
) -> (tokio::process::Child, SocketAddr, std::sync::Arc<std::sync::Mutex<String>>) {
    let mut cmd = tokio::process::Command::new(env!("CARGO_BIN_EXE_hpr"));
    cmd.args(["serve", "--addr", "127.0.0.1:0", "--worker-threads", "1"]).args(args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.stderr(std::process::Stdio::piped()).kill_on_drop(true).spawn().unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let log = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let addr: SocketAddr = loop {
        let mut l = String::new();
        let n = timeout(WAIT, err.read_line(&mut l)).await.unwrap().unwrap();
        assert!(n > 0, "the server exited before listening: {}", log.lock().unwrap());
        log.lock().unwrap().push_str(&l);
        if let Some(a) = l.trim().strip_prefix("hpr: listening on ") {
            break a.parse().unwrap();
        }
    };
    let keep = log.clone();
    tokio::spawn(async move {
        let mut l = Vec::new();
        while err.read_until(b'\n', &mut l).await.map(|n| n > 0).unwrap_or(false) {
            keep.lock().unwrap().push_str(&String::from_utf8_lossy(&l));
            l.clear();
        }
    });
    (child, addr, log)
}

/// A connection still sending its head used to hold SIGTERM's drain for its whole limit; now
/// a connection with no request in progress is closed at once and the process exits promptly.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_3_partial_head_does_not_hold_the_drain() {
    let (mut child, addr, _) = spawn_server(&["--drain-s", "20", "--header-timeout-s", "60"], &[]).await;
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(b"POST /flights HTTP/1.1\r\nHost: x\r\n").await.unwrap();
    tokio::time::sleep(Duration::from_millis(200)).await;
    let t0 = Instant::now();
    let pid = child.id().unwrap().to_string();
    assert!(std::process::Command::new("kill").args(["-TERM", &pid]).status().unwrap().success());
    let status = timeout(Duration::from_secs(10), child.wait()).await.expect("exit well within the drain").unwrap();
    assert!(status.success(), "{status}");
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    println!("exited {ms:.0} ms after SIGTERM with a partial head open");
    assert!(ms < 3000.0, "{ms} ms");
    drop(s);
}

// ---- Defect 4: unbounded work before a slot ------------------------------------------------

/// A fin set of 10^9 fins cost 23 s of CPU in the check, before any slot; now the count is
/// bounded (1 to 64) and refused in the parse's time, and the check is counted.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_4_huge_fin_count_is_cheap_422() {
    let (addr, state) = start(small()).await;
    let t0 = Instant::now();
    let body = json!({"example": "hpr98-l", "overrides": {"/rocket/components/7/count": 1_000_000_000u64}});
    let (code, _, body) = post_json(addr, "/flights", &body).await;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    assert_eq!(code, 422, "{body}");
    let v: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["error"]["path"], "flight.rocket.components[7].count", "{v}");
    println!("refused in {ms:.1} ms");
    assert!(ms < 2000.0, "{ms} ms");
    assert!(state.0.metrics.render().contains("hpr_checks_total 1"), "{}", state.0.metrics.render());
    // Too many components: refused by count before any is checked.
    let mut flight: Value = serde_json::from_str(hpr_service::examples::text("hpr54-j").unwrap()).unwrap();
    let fin =
        flight["rocket"]["components"].as_array().unwrap().iter().find(|c| c["kind"] == "fin_set").unwrap().clone();
    flight["rocket"]["components"].as_array_mut().unwrap().extend(std::iter::repeat_n(fin, 300));
    let (code, _, body) = post_json(addr, "/flights", &json!({"flight": flight})).await;
    assert_eq!(code, 422, "{body}");
    assert!(body.contains("flight.rocket.components"), "{body}");
}

// ---- Defect 5: budgets, deadlines, cancellation, isolation ---------------------------------

/// A flight that would run for seconds is stopped at its deadline (0.5 s here) with an error
/// line that names the setting, and its thread is free at once. Before there was no deadline:
/// it ran to its end and the stream closed on a summary.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_5_flight_deadline() {
    let (addr, state) = start(Settings { flight_deadline_s: 0.5, ..small() }).await;
    let t0 = Instant::now();
    let (code, _, body) = post_json(addr, "/flights", &slow_flight()).await;
    let s = t0.elapsed().as_secs_f64();
    assert_eq!(code, 200);
    let last = lines(&body).pop().unwrap();
    assert_eq!(last["type"], "error", "{last}");
    assert!(last["message"].as_str().unwrap().contains("HPR_FLIGHT_DEADLINE_S"), "{last}");
    assert!(s < 3.0, "{s} s");
    eventually("the flight's thread done", WAIT, || state.pool_busy() == 0).await;
    assert!(state.0.metrics.render().contains("hpr_work_stopped_total{reason=\"deadline\"} 1"));
}

/// A single flight that streams nothing (rows off) is cancelled inside the integrator when its
/// client leaves, as a sweep's runs are: the flight stops within 100 ms of the disconnect being
/// seen. Before, the flight only noticed at its next line, here its summary seconds later.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_5_single_flight_cancelled_inside_the_integrator() {
    let (addr, state) = start(small()).await;
    let mut s = TcpStream::connect(addr).await.unwrap();
    let body = slow_flight().to_string();
    let req = format!(
        "POST /flights HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    s.write_all(req.as_bytes()).await.unwrap();
    let mut r = BufReader::new(s);
    let mut status = String::new();
    timeout(WAIT, r.read_line(&mut status)).await.unwrap().unwrap();
    assert!(status.contains("200"), "{status}");
    eventually("the flight running", WAIT, || state.pool_busy() == 1).await;
    tokio::time::sleep(Duration::from_millis(100)).await;
    drop(r);
    let idle = eventually("the flight stopped", Duration::from_secs(5), || state.pool_busy() == 0).await;
    println!("single flight stopped {:.1} ms after the disconnect", idle.as_secs_f64() * 1e3);
    assert!(idle < Duration::from_millis(500), "{idle:?}");
    assert!(state.0.metrics.render().contains("hpr_work_stopped_total{reason=\"client_gone\"} 1"));
}

/// A 200-byte sweep of 100,000 runs under a canopy that floats (C_D·S = 500 m², about an hour
/// of descent each) at a fixed RK4 step of 1 ms (a million steps, the step limit: 4 million
/// evaluations a run) would take days of both cores; its cost estimate (runs × the unperturbed flight's derivative evaluations) is
/// over the budget and it is refused before the 200. Before, it was accepted. (At the adaptive
/// default that descent is no longer expensive: the stiff descent flies it in 4,291 evaluations,
/// decision 0032.)
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_5_sweep_cost_estimate_refuses_before_the_200() {
    let (addr, _) = start(small()).await;
    let body = json!({"example": "hpr98-l", "runs": 100_000, "seed": 1,
                      "overrides": {"/parachutes/0/cd_s_m2": 500.0, "/parachutes/1/cd_s_m2": 500.0,
                                    "/settings/integrator": "rk4", "/settings/rk4_step_s": 0.001},
                      "dispersion": {"wind.east_m_s": {"normal": {"std": 1.0}}}});
    let t0 = Instant::now();
    let (code, _, body) = post_json(addr, "/sweeps", &body).await;
    assert_eq!(code, 422, "{body}");
    let v: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["error"]["code"], "over_budget", "{v}");
    assert_eq!(v["error"]["path"], "runs", "{v}");
    println!("{} in {:.0} ms", v["error"]["reason"], t0.elapsed().as_secs_f64() * 1e3);
    // The same sweep with few runs fits.
    let small_sweep = json!({"example": "hpr54-j", "runs": 10, "seed": 1});
    assert_eq!(post_json(addr, "/sweeps", &small_sweep).await.0, 200);
}

/// Sweeps and single flights are isolated: with a sweep of slow runs filling the sweep pool, a
/// single flight still answers in about its own time. Before, its check queued on the same pool
/// behind the sweep's batch (41 s in the issue).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_5_sweeps_do_not_starve_single_flights() {
    let (addr, state) = start(Settings { sweep_batch: 64, ..small() }).await;
    let mut slow = slow_flight();
    slow["overrides"]["/settings/max_steps"] = json!(200_000);
    let sweep = json!({"example": "hpr54-j", "runs": 64, "seed": 1, "overrides": slow["overrides"]});
    let body = sweep.to_string();
    let mut s = TcpStream::connect(addr).await.unwrap();
    let req = format!(
        "POST /sweeps HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    s.write_all(req.as_bytes()).await.unwrap();
    eventually("the sweep's runs on the pool", WAIT, || state.pool_busy() >= 2).await;
    let t0 = Instant::now();
    let (code, _, body) =
        post_json(addr, "/flights", &json!({"example": "hpr54-j", "output": {"rows_every_s": 0}})).await;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    assert_eq!(code, 200);
    assert_eq!(lines(&body).last().unwrap()["type"], "summary");
    assert!(state.pool_busy() >= 1, "the sweep was still running");
    println!("single flight beside a running sweep: {ms:.0} ms");
    // The flight alone takes ~1-2 ms; sharing two cores with two sweep threads, a few times that.
    assert!(ms < 1000.0, "{ms} ms");
    drop(s);
}

// ---- Defect 6: echoes and logs -------------------------------------------------------------

/// A 1 MB example name came back whole in the 422; now the echo is cut. A 60 KB x-request-id
/// was echoed and logged; now it is replaced by one of the server's.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_6_echoes_are_cut() {
    let (addr, _) = start(small()).await;
    let name = "x".repeat(1_000_000);
    let (code, _, body) = post_json(addr, "/flights", &json!({"example": name})).await;
    assert_eq!(code, 422);
    assert!(body.len() < 2000, "{} bytes", body.len());
    let id = "a".repeat(60_000);
    let (code, head, _) = request(addr, "GET", "/healthz", &format!("x-request-id: {id}\r\n"), "").await;
    assert_eq!(code, 200);
    let echoed = head.lines().find(|l| l.to_ascii_lowercase().starts_with("x-request-id:")).unwrap();
    assert!(echoed.len() < 100 && echoed.contains("hpr-"), "{}", &echoed[..echoed.len().min(200)]);
    let (_, head, _) = request(addr, "GET", "/healthz", "x-request-id: trace-42.a:b\r\n", "").await;
    assert!(head.contains("trace-42.a:b"), "{head}");
}

/// An unknown field named "x\n<forged log line>\u001b[2J" wrote a forged line and a terminal
/// escape into the default text log, whose level names also carried ANSI colours on a pipe.
/// Now the log has neither: no line starts with the forged text and no escape byte appears.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_6_no_forged_log_lines_or_escapes() {
    let (child, addr, log) = spawn_server(&[], &[("RUST_LOG", "info")]).await;
    let body = "{\"example\":\"hpr54-j\",\"x\\n<forged log line>\\u001b[2J\":1}";
    let (code, _, _) = request(addr, "POST", "/flights", "Content-Type: application/json\r\n", body).await;
    assert_eq!(code, 422);
    tokio::time::sleep(Duration::from_millis(200)).await;
    let log = log.lock().unwrap().clone();
    assert!(log.contains("request refused"), "{log}");
    assert!(!log.lines().any(|l| l.starts_with("<forged log line>")), "{log}");
    assert!(!log.contains('\u{1b}'), "an escape byte in the log: {log:?}");
    drop(child);
}

// ---- Defect 7: the contract ----------------------------------------------------------------

/// A positional array was taken as a body (serde fills a struct's fields by position); a
/// text/plain body was taken as JSON; a pointer given twice kept its last value silently; a
/// missing field was reported at its parent; reasons named Rust types. Each is now refused
/// with the envelope and a path.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_7_contract() {
    let (addr, _) = start(small()).await;
    let json_ct = "Content-Type: application/json\r\n";
    let (code, _, body) = request(addr, "POST", "/flights", json_ct, r#"[null,"hpr54-j",{},{"rows_every_s":0}]"#).await;
    assert_eq!(code, 422, "{body}");
    let (code, _, body) =
        request(addr, "POST", "/flights", json_ct, r#"{"example":"hpr54-j","output":[0.5,null]}"#).await;
    assert_eq!(code, 422, "{body}");
    assert!(body.contains("\"path\":\"output\""), "{body}");
    let (code, _, body) =
        request(addr, "POST", "/flights", "Content-Type: text/plain\r\n", r#"{"example":"hpr54-j"}"#).await;
    assert_eq!(code, 415, "{body}");
    assert!(body.contains("unsupported_media_type"), "{body}");
    let dup = r#"{"example":"hpr54-j","overrides":{"/launch/inclination_deg":80,"/launch/inclination_deg":85}}"#;
    let (code, _, body) = request(addr, "POST", "/flights", json_ct, dup).await;
    assert_eq!(code, 422, "{body}");
    assert!(body.contains("given twice"), "{body}");
    let mut flight: Value = serde_json::from_str(hpr_service::examples::text("hpr54-j").unwrap()).unwrap();
    flight.as_object_mut().unwrap().remove("motors");
    let (code, _, body) = post_json(addr, "/flights", &json!({"flight": flight})).await;
    assert_eq!(code, 422, "{body}");
    assert!(body.contains("\"path\":\"flight.motors\""), "{body}");
    let (code, _, body) = post_json(addr, "/sweeps", &json!({"example": "hpr54-j", "runs": "x", "seed": 1})).await;
    assert_eq!(code, 422, "{body}");
    for rust in ["u64", "u32", "f64", "struct ", "enum "] {
        assert!(!body.contains(rust), "{rust} in {body}");
    }
}

// ---- Defect 8: settings --------------------------------------------------------------------

/// `HPR_DRAIN_S=inf` panicked after `listening`, `HPR_MAX_TIME_S=NaN` turned the time cap off,
/// `HPR_MAX_FLIGHTS=0` was accepted: each is now refused at start, before listening, with the
/// variable's name.
#[test]
fn regress_issue_11_8_bad_settings_refused_at_start() {
    for (var, value) in
        [("HPR_DRAIN_S", "inf"), ("HPR_MAX_TIME_S", "NaN"), ("HPR_MAX_FLIGHTS", "0"), ("HPR_HEADER_TIMEOUT_S", "-1")]
    {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
            .args(["serve", "--addr", "127.0.0.1:0"])
            .env(var, value)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{var}={value}: {err}");
        assert!(err.contains(var), "{var}={value}: {err}");
        assert!(!err.contains("listening") && !err.contains("panicked"), "{var}={value}: {err}");
    }
}

/// Each 503 was an ERROR log line; load shedding is now an info line.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_8_busy_is_not_an_error_log() {
    let (child, addr, log) = spawn_server(&["--max-sweeps", "1"], &[("RUST_LOG", "info")]).await;
    let mut held = TcpStream::connect(addr).await.unwrap();
    let body = json!({"example": "hpr54-j", "runs": 100_000, "seed": 1}).to_string();
    let req = format!(
        "POST /sweeps HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    held.write_all(req.as_bytes()).await.unwrap();
    let mut first = [0u8; 12];
    timeout(WAIT, held.read_exact(&mut first)).await.unwrap().unwrap();
    let (code, _, _) = post_json(addr, "/sweeps", &json!({"example": "hpr54-j", "runs": 2, "seed": 1})).await;
    assert_eq!(code, 503);
    tokio::time::sleep(Duration::from_millis(200)).await;
    let log = log.lock().unwrap().clone();
    assert!(log.contains("request refused"), "{log}");
    assert!(!log.contains("ERROR"), "{log}");
    drop(child);
}

// ---- Defect 9: the CLI ---------------------------------------------------------------------

fn hpr_sh(script: &str) -> std::process::Output {
    std::process::Command::new("bash").args(["-c", script]).env("HPR", env!("CARGO_BIN_EXE_hpr")).output().unwrap()
}

/// `hpr examples` and `hpr example` panicked (exit 101) on a closed pipe or a full disk; `hpr
/// fly | head -1` reported a failed flight; `hpr sweep` said `output: output:`. Now a closed
/// pipe ends quietly with 0 and a full disk is one message and exit 1.
#[test]
fn regress_issue_11_9_closed_pipe_and_full_disk() {
    for cmd in ["\"$HPR\" examples", "\"$HPR\" example hpr98-l", "\"$HPR\" fly --example hpr98-l --rows-every 0.01"] {
        let out = hpr_sh(&format!("set -o pipefail; {cmd} | head -c 1 >/dev/null"));
        assert_eq!(out.status.code(), Some(0), "{cmd}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stderr.is_empty(), "{cmd}: {}", String::from_utf8_lossy(&out.stderr));
        let out = hpr_sh(&format!("{cmd} > /dev/full"));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{cmd}: {err}");
        assert!(err.contains("output: No space left on device") && !err.contains("panicked"), "{cmd}: {err}");
    }
    let dir = std::env::temp_dir().join(format!("hpr-issue11-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = dir.join("sweep.json");
    std::fs::write(&sweep, json!({"example": "hpr54-j", "runs": 300, "seed": 1}).to_string()).unwrap();
    let s = sweep.display();
    let out = hpr_sh(&format!("set -o pipefail; \"$HPR\" sweep {s} --batch 1 | head -c 1 >/dev/null"));
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = hpr_sh(&format!("\"$HPR\" sweep {s} > /dev/full"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.matches("output:").count(), 1, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A 1 GB input file was read whole before parsing; now an input over `--max-input-bytes`
/// (16 MiB by default) is refused before it is read.
#[test]
fn regress_issue_11_9_input_size_is_bounded() {
    let dir = std::env::temp_dir().join(format!("hpr-issue11-in-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.json");
    std::fs::write(&big, vec![b' '; 4096]).unwrap();
    for sub in ["fly", "sweep"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
            .args([sub, big.to_str().unwrap(), "--max-input-bytes", "1000"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{sub}: {err}");
        assert!(err.contains("larger than 1000 bytes"), "{sub}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

// ---- Exposure: API keys, limits, metrics, headers, readiness --------------------------------

fn keyed(extra: Settings) -> Settings {
    let key = hpr_service::server::auth::hash_hex("ci-key-0123456789abcdef");
    let other = hpr_service::server::auth::hash_hex("other-key-0123456789abcdef");
    Settings { api_keys: vec![format!("ci:{key}"), format!("other:{other}")], ..extra }
}

/// With keys configured: no key (or a wrong one) is a 401 with `WWW-Authenticate`, on every
/// route but the probes and the docs, /metrics included; either header carries a key.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_exposure_keys_required() {
    let (addr, _) = start(keyed(small())).await;
    for (method, path) in [("GET", "/examples"), ("GET", "/metrics"), ("POST", "/flights")] {
        let (code, head, body) = request(addr, method, path, "Content-Type: application/json\r\n", "{}").await;
        assert_eq!(code, 401, "{path}: {head}");
        assert!(head.to_ascii_lowercase().contains("www-authenticate: bearer"), "{head}");
        assert!(body.contains("\"unauthorized\""), "{body}");
        let (code, _, _) =
            request(addr, method, path, "Content-Type: application/json\r\nx-api-key: not-a-key\r\n", "{}").await;
        assert_eq!(code, 401, "{path}");
    }
    for h in ["x-api-key: ci-key-0123456789abcdef\r\n", "Authorization: Bearer ci-key-0123456789abcdef\r\n"] {
        let (code, _, _) = request(addr, "GET", "/examples", h, "").await;
        assert_eq!(code, 200, "{h}");
    }
    assert_eq!(request(addr, "GET", "/healthz", "", "").await.0, 200);
    assert_eq!(request(addr, "GET", "/readyz", "", "").await.0, 200);
    // The document is open and declares both headers, so that /docs "Authorize" can send a key.
    let (code, _, doc) = request(addr, "GET", "/openapi.json", "", "").await;
    assert_eq!(code, 200);
    let doc: Value = serde_json::from_str(&doc).unwrap();
    assert_eq!(doc["components"]["securitySchemes"]["api_key"]["name"], "x-api-key");
    assert_eq!(doc["components"]["securitySchemes"]["bearer"]["scheme"], "bearer");
    let (code, head, _) = request(addr, "GET", "/docs/", "", "").await;
    assert_eq!(code, 200);
    let h = head.to_ascii_lowercase();
    assert!(h.contains("x-content-type-options: nosniff"), "{head}");
    assert!(h.contains("content-security-policy: default-src 'self'") && h.contains("x-frame-options: deny"), "{head}");
    // The web client's page is not framed either.
    let (addr_web, _) = start(Settings { web_client: true, ..small() }).await;
    let (code, head, _) = request(addr_web, "GET", "/", "", "").await;
    assert_eq!(code, 200);
    let h = head.to_ascii_lowercase();
    assert!(h.contains("content-security-policy: frame-ancestors 'none'"), "{head}");
    assert!(h.contains("x-frame-options: deny") && h.contains("x-content-type-options: nosniff"), "{head}");
    // The same keys from a file of hashes (HPR_API_KEYS_FILE), its hash printed by `hpr hash-key`.
    let mut hk = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
        .arg("hash-key")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    {
        use std::io::Write;
        hk.stdin.take().unwrap().write_all(b"file-key-0123456789abcdef\n").unwrap();
    }
    let out = hk.wait_with_output().unwrap();
    assert!(out.status.success());
    let hash = String::from_utf8(out.stdout).unwrap();
    assert_eq!(hash.trim(), hpr_service::server::auth::hash_hex("file-key-0123456789abcdef"));
    let file = std::env::temp_dir().join(format!("hpr-keys-{}", std::process::id()));
    std::fs::write(&file, format!("# name sha256\nfromfile {}\n", hash.trim())).unwrap();
    let (addr, _) = start(Settings { api_keys_file: Some(file.clone()), ..small() }).await;
    assert_eq!(request(addr, "GET", "/examples", "", "").await.0, 401);
    assert_eq!(request(addr, "GET", "/examples", "x-api-key: file-key-0123456789abcdef\r\n", "").await.0, 200);
    std::fs::remove_file(&file).ok();
}

/// A key over its rate gets 429 `rate_limited` with Retry-After, and the other key is not held
/// back; a key with as many streams open as it may gets 429 `quota_exceeded`, so one key cannot
/// take every slot; a key whose evaluation quota is used up is refused a sweep.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_exposure_rate_streams_and_quota() {
    let (addr, _) = start(keyed(Settings { key_rate_per_s: 1.0, key_burst: 3.0, key_streams: 1, ..small() })).await;
    let ci = "x-api-key: ci-key-0123456789abcdef\r\n";
    let other = "x-api-key: other-key-0123456789abcdef\r\n";
    let codes: Vec<u16> = {
        let mut v = Vec::new();
        for _ in 0..5 {
            v.push(request(addr, "GET", "/examples", ci, "").await.0);
        }
        v
    };
    assert_eq!(&codes[..3], &[200, 200, 200], "{codes:?}");
    assert_eq!(codes[4], 429, "{codes:?}");
    let (_, head, body) = request(addr, "GET", "/examples", ci, "").await;
    assert!(body.contains("rate_limited") && head.to_ascii_lowercase().contains("retry-after:"), "{head}{body}");
    assert_eq!(request(addr, "GET", "/examples", other, "").await.0, 200);
    // One stream at a time for `other`: hold one open and ask for another.
    let mut held = TcpStream::connect(addr).await.unwrap();
    let body = slower_flight().to_string();
    let req = format!(
        "POST /flights HTTP/1.1\r\nHost: x\r\n{other}Content-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    held.write_all(req.as_bytes()).await.unwrap();
    let mut first = [0u8; 12];
    timeout(WAIT, held.read_exact(&mut first)).await.unwrap().unwrap();
    let (code, _, body) = request(
        addr,
        "POST",
        "/flights",
        &format!("{other}Content-Type: application/json\r\n"),
        &slower_flight().to_string(),
    )
    .await;
    assert_eq!(code, 429, "{body}");
    assert!(body.contains("quota_exceeded") && body.contains("streams"), "{body}");
    drop(held);
    // The quota of evaluations: a key with a budget of 10^5 is refused a 100-run sweep.
    let (addr, _) = start(keyed(Settings { key_quota_evaluations: 100_000, ..small() })).await;
    let sweep = json!({"example": "hpr54-j", "runs": 100, "seed": 1}).to_string();
    let (code, _, body) =
        request(addr, "POST", "/sweeps", &format!("{ci}Content-Type: application/json\r\n"), &sweep).await;
    assert_eq!(code, 429, "{body}");
    assert!(body.contains("quota_exceeded") && body.contains("evaluations"), "{body}");
}

/// `/metrics` on its own listener (`HPR_METRICS_ADDR`) and not on the main one.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_exposure_metrics_listener() {
    let probe = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let maddr = probe.local_addr().unwrap();
    drop(probe);
    let (addr, _) = start(Settings { metrics_addr: Some(maddr), ..small() }).await;
    assert_eq!(request(addr, "GET", "/metrics", "", "").await.0, 404);
    let mut ok = false;
    for _ in 0..100 {
        if let Ok(mut s) = TcpStream::connect(maddr).await {
            s.write_all(b"GET /metrics HTTP/1.0\r\nHost: x\r\n\r\n").await.unwrap();
            let mut out = String::new();
            s.read_to_string(&mut out).await.unwrap();
            ok = out.contains("hpr_connections_open");
            break;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    assert!(ok, "metrics on {maddr}");
}

/// A flight of several seconds of a core (RK4 at 1e-5 s, 5·10^6 steps allowed; about 1 s a
/// million steps here), for the tests that need work still running after a wait.
fn slower_flight() -> Value {
    json!({"example": "hpr54-j",
           "overrides": {"/settings/integrator": "rk4", "/settings/rk4_step_s": 1e-5, "/settings/max_steps": 5_000_000},
           "output": {"rows_every_s": 0}})
}

/// `/readyz` says 503 while jobs wait and none has finished for `HPR_WEDGED_S` (0.5 s here: a
/// flight of seconds alone on the workers), and 200 again once it ends.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_exposure_readyz_when_wedged() {
    let (addr, state) = start(Settings { wedged_s: 0.5, max_steps: 5_000_000, ..small() }).await;
    assert_eq!(request(addr, "GET", "/readyz", "", "").await.0, 200);
    let flight = tokio::spawn(async move { post_json(addr, "/flights", &slower_flight()).await });
    eventually("the flight running", WAIT, || state.pool_busy() == 1).await;
    tokio::time::sleep(Duration::from_millis(900)).await;
    let (code, _, body) = request(addr, "GET", "/readyz", "", "").await;
    assert_eq!(code, 503, "{body}");
    assert!(body.contains("HPR_WEDGED_S"), "{body}");
    let (code, _, _) = flight.await.unwrap();
    assert_eq!(code, 200);
    // The flight's thread marks its job finished just after its last byte went out.
    eventually("the job finished", WAIT, || state.0.metrics.render().contains("hpr_jobs_pending 0")).await;
    assert_eq!(request(addr, "GET", "/readyz", "", "").await.0, 200);
}

/// Fair slots: with several keys, the last free slot of a kind goes only to a key that holds
/// none of that kind. Two flight slots: `ci` holds one and is refused the last (503 naming the
/// rule, with Retry-After), which `other` then gets.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_issue_11_exposure_fair_slots_between_keys() {
    let (addr, state) = start(keyed(Settings { max_flights: 2, max_steps: 5_000_000, ..small() })).await;
    let ci = "x-api-key: ci-key-0123456789abcdef\r\nContent-Type: application/json\r\n";
    let other = "x-api-key: other-key-0123456789abcdef\r\nContent-Type: application/json\r\n";
    let body = slower_flight().to_string();
    let mut held = TcpStream::connect(addr).await.unwrap();
    let req = format!("POST /flights HTTP/1.1\r\nHost: x\r\n{ci}Content-Length: {}\r\n\r\n{body}", body.len());
    held.write_all(req.as_bytes()).await.unwrap();
    let mut first = [0u8; 12];
    timeout(WAIT, held.read_exact(&mut first)).await.unwrap().unwrap();
    assert_eq!(&first, b"HTTP/1.1 200");
    let (code, head, reason) = request(addr, "POST", "/flights", ci, &body).await;
    assert_eq!(code, 503, "{reason}");
    assert!(reason.contains("kept for a key that holds none"), "{reason}");
    assert!(head.to_ascii_lowercase().contains("retry-after:"), "{head}");
    let quick = json!({"example": "hpr54-j", "output": {"rows_every_s": 0}}).to_string();
    let (code, _, out) = request(addr, "POST", "/flights", other, &quick).await;
    assert_eq!(code, 200, "{out}");
    assert_eq!(lines(&out).last().unwrap()["type"], "summary");
    drop(held);
    eventually("the held flight stopped", WAIT, || state.pool_busy() == 0).await;
}

/// The start-up lines: bound to a public address with no keys, the server says that anyone
/// who reaches it can run work; with keys it names them instead (never their hashes). On
/// loopback with no keys it says neither.
#[test]
fn regress_issue_11_exposure_start_up_message() {
    use std::io::BufRead;
    let hash = hpr_service::server::auth::hash_hex("ci-key-0123456789abcdef");
    let cases: [(&str, Option<String>, &str, &str); 3] = [
        ("0.0.0.0:0", None, "with no API keys", "API keys required"),
        (
            "0.0.0.0:0",
            Some(format!("ci:{hash}")),
            "API keys required on every route but /healthz, /readyz and the docs: ci",
            "with no API keys",
        ),
        ("127.0.0.1:0", None, "listening on 127.0.0.1", "API keys"),
    ];
    for (addr, keys, wanted, unwanted) in cases {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"));
        cmd.args(["serve", "--addr", addr]).env("RUST_LOG", "warn").stderr(std::process::Stdio::piped());
        cmd.env_remove("HPR_API_KEYS").env_remove("HPR_API_KEYS_FILE");
        if let Some(k) = &keys {
            cmd.env("HPR_API_KEYS", k);
        }
        let mut child = cmd.spawn().unwrap();
        let mut text = String::new();
        let mut err = std::io::BufReader::new(child.stderr.take().unwrap());
        let t0 = Instant::now();
        while !text.contains("hpr: listening on ") && t0.elapsed() < WAIT {
            let mut line = String::new();
            if err.read_line(&mut line).unwrap() == 0 {
                break;
            }
            text.push_str(&line);
        }
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(text.contains(wanted), "{addr} {keys:?}: {text}");
        assert!(!text.contains(unwanted), "{addr} {keys:?}: {text}");
        assert!(!text.contains(&hash), "the hash is never printed: {text}");
    }
}
