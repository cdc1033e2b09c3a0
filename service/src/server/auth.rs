//! Optional API keys, and what each key may use: a request rate, concurrent streams, and a
//! quota per period of derivative evaluations and of bytes sent, and a fair share of the slots
//! (decision 0033).
//!
//! The server keeps only the SHA-256 of each key (`hpr hash-key` prints it), as `name:hex` in
//! `HPR_API_KEYS` or one `name hex` a line in `HPR_API_KEYS_FILE`. A client sends its key as
//! `Authorization: Bearer KEY` or `x-api-key: KEY`; the server hashes it and compares the hash
//! with every stored one in constant time, so neither the timing nor the logs (which carry the
//! key's name only) say anything about a key. With no keys configured nothing is checked.

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::body::Body;
use axum::extract::State;
use axum::http::{header, HeaderValue, Request, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

use super::error::{ApiError, ErrorCode};
use super::AppState;
use crate::request::clip;

/// One key's limits, from the settings.
#[derive(Clone, Copy, Debug)]
pub struct KeyLimits {
    /// Requests a second, sustained (a token bucket).
    pub rate_per_s: f64,
    /// Requests in a burst.
    pub burst: f64,
    /// Streams (single flights and sweeps) open at once.
    pub streams: u64,
    /// Derivative evaluations a period (a sweep counts its estimate when it is accepted, a
    /// flight what it used).
    pub quota_evaluations: u64,
    /// Response bytes a period.
    pub quota_bytes: u64,
    /// The quota's period.
    pub period: Duration,
}

/// A key: its name, its hash, and what it has used.
pub struct Key {
    /// The name logs and errors use.
    pub name: String,
    hash: [u8; 32],
    limits: KeyLimits,
    state: Mutex<Usage>,
    /// Streams open now.
    streams: AtomicU64,
    /// Slots held now, by kind ([`SlotKind`]).
    held: [AtomicU64; 2],
    /// Bytes sent in the current period (also kept in `Usage`, here for the hot path).
    bytes: AtomicU64,
}

struct Usage {
    tokens: f64,
    refilled: Instant,
    period_start: Instant,
    evaluations: u64,
}

/// The two kinds of slot a stream takes: a flight's (single flights, aerodynamic tables) or a
/// sweep's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlotKind {
    /// `HPR_MAX_FLIGHTS`.
    Flight,
    /// `HPR_MAX_SWEEPS`.
    Sweep,
}

/// The configured keys.
pub struct Keys {
    keys: Vec<Arc<Key>>,
}

/// SHA-256 of a key, hex: what the settings store.
pub fn hash_hex(key: &str) -> String {
    Sha256::digest(key.as_bytes()).iter().map(|b| format!("{b:02x}")).collect()
}

fn parse_hex(s: &str) -> Option<[u8; 32]> {
    if s.len() != 64 {
        return None;
    }
    let mut out = [0u8; 32];
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(s.get(2 * i..2 * i + 2)?, 16).ok()?;
    }
    Some(out)
}

/// Equal in time that depends only on the length (32 bytes): no early exit on a difference.
fn same(a: &[u8; 32], b: &[u8; 32]) -> bool {
    let mut d = 0u8;
    for (x, y) in a.iter().zip(b) {
        d |= x ^ y;
    }
    // Through black_box, so that the compiler cannot turn the loop back into an early exit.
    std::hint::black_box(d) == 0
}

impl Keys {
    /// Keys from `name:hex` entries and the lines `name hex` of a file's text; an error names
    /// the entry (by position and name, never by its hash).
    pub fn parse(entries: &[String], file_text: Option<&str>, limits: KeyLimits) -> Result<Option<Self>, String> {
        let mut pairs: Vec<(String, String)> = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            let (name, hex) =
                e.split_once(':').ok_or(format!("HPR_API_KEYS entry {}: must be name:sha256hex", i + 1))?;
            pairs.push((name.trim().to_string(), hex.trim().to_string()));
        }
        if let Some(text) = file_text {
            for (i, line) in text.lines().enumerate() {
                let line = line.trim();
                if line.is_empty() || line.starts_with('#') {
                    continue;
                }
                let mut it = line.split_whitespace();
                match (it.next(), it.next(), it.next()) {
                    (Some(n), Some(h), None) => pairs.push((n.to_string(), h.to_string())),
                    _ => return Err(format!("HPR_API_KEYS_FILE line {}: must be `name sha256hex`", i + 1)),
                }
            }
        }
        if pairs.is_empty() {
            return Ok(None);
        }
        let now = Instant::now();
        let mut keys = Vec::new();
        for (name, hex) in pairs {
            if name.is_empty()
                || name.len() > 64
                || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            {
                return Err(format!("API key name {:?}: 1-64 of A-Za-z0-9-_.", clip(&name, 64)));
            }
            let hash = parse_hex(&hex.to_ascii_lowercase())
                .ok_or(format!("API key {name}: the hash must be 64 hex digits (`hpr hash-key` prints it)"))?;
            if keys.iter().any(|k: &Arc<Key>| k.name == name) {
                return Err(format!("API key {name}: named twice"));
            }
            keys.push(Arc::new(Key {
                name,
                hash,
                limits,
                state: Mutex::new(Usage { tokens: limits.burst, refilled: now, period_start: now, evaluations: 0 }),
                streams: AtomicU64::new(0),
                held: [AtomicU64::new(0), AtomicU64::new(0)],
                bytes: AtomicU64::new(0),
            }));
        }
        Ok(Some(Self { keys }))
    }

    /// How many keys there are.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Never: a configuration with no keys is `None`.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The names, for the start-up line.
    pub fn names(&self) -> Vec<&str> {
        self.keys.iter().map(|k| k.name.as_str()).collect()
    }

    /// The key whose hash is the presented key's, looked at in full for every key.
    fn find(&self, presented: &str) -> Option<Arc<Key>> {
        let h: [u8; 32] = Sha256::digest(presented.as_bytes()).into();
        let mut found = None;
        for k in &self.keys {
            if same(&k.hash, &h) {
                found = Some(k.clone());
            }
        }
        found
    }
}

impl Key {
    fn with_usage<T>(&self, f: impl FnOnce(&mut Usage) -> T) -> T {
        let mut u = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let now = Instant::now();
        if now.duration_since(u.period_start) >= self.limits.period {
            u.period_start = now;
            u.evaluations = 0;
            self.bytes.store(0, Relaxed);
        }
        f(&mut u)
    }

    fn until_period_end_s(&self, u: &Usage) -> u64 {
        self.limits.period.saturating_sub(u.period_start.elapsed()).as_secs().max(1)
    }

    /// Takes a token for one request, or says how long to wait for one.
    fn admit(&self) -> Result<(), u64> {
        self.with_usage(|u| {
            let now = Instant::now();
            let l = &self.limits;
            u.tokens = (u.tokens + now.duration_since(u.refilled).as_secs_f64() * l.rate_per_s).min(l.burst);
            u.refilled = now;
            if u.tokens >= 1.0 {
                u.tokens -= 1.0;
                Ok(())
            } else {
                Err(((1.0 - u.tokens) / l.rate_per_s).ceil().max(1.0) as u64)
            }
        })
    }

    /// A refusal when `more` evaluations would pass the key's quota for the period.
    fn over_quota(&self, u: &Usage, more: u64) -> Result<(), ApiError> {
        let quota = self.limits.quota_evaluations;
        if u.evaluations.saturating_add(more) <= quota {
            return Ok(());
        }
        Err(ApiError::limited(
            ErrorCode::QuotaExceeded,
            format!(
                "key {}: {} of its {quota} derivative evaluations this period are used; this request needs about {more} more",
                self.name, u.evaluations
            ),
            self.until_period_end_s(u),
        ))
    }

    /// Opens a stream of `kind` for this key, if it may have one more and its quotas are not
    /// used up; the guard closes it.
    pub fn open_stream(self: &Arc<Self>, kind: SlotKind) -> Result<StreamGuard, ApiError> {
        let l = self.limits;
        self.with_usage(|u| {
            self.over_quota(u, 0)?;
            if self.bytes.load(Relaxed) >= l.quota_bytes {
                return Err(ApiError::limited(
                    ErrorCode::QuotaExceeded,
                    format!("key {}: its {} bytes this period are sent", self.name, l.quota_bytes),
                    self.until_period_end_s(u),
                ));
            }
            if self.streams.fetch_add(1, Relaxed) >= l.streams {
                self.streams.fetch_sub(1, Relaxed);
                return Err(ApiError::limited(
                    ErrorCode::QuotaExceeded,
                    format!("key {}: {} streams open, as many as a key may have at once", self.name, l.streams),
                    1,
                ));
            }
            self.held[kind as usize].fetch_add(1, Relaxed);
            Ok(StreamGuard(self.clone(), kind))
        })
    }

    /// Charges a sweep's estimated evaluations when it is accepted, or refuses it when they
    /// would pass the key's quota.
    pub fn reserve(&self, evaluations: u64) -> Result<(), ApiError> {
        self.with_usage(|u| {
            self.over_quota(u, evaluations)?;
            u.evaluations += evaluations;
            Ok(())
        })
    }

    /// Charges evaluations used (a single flight's, at its end).
    pub fn charge_evaluations(&self, n: u64) {
        self.with_usage(|u| u.evaluations = u.evaluations.saturating_add(n));
    }

    /// Charges bytes sent.
    pub fn charge_bytes(&self, n: u64) {
        self.bytes.fetch_add(n, Relaxed);
    }
}

/// An open stream of a key; dropping it closes it.
pub struct StreamGuard(Arc<Key>, SlotKind);

impl StreamGuard {
    /// The key.
    pub fn key(&self) -> &Arc<Key> {
        &self.0
    }

    /// Slots of this stream's kind the key held before this one.
    pub fn others_held(&self) -> u64 {
        self.0.held[self.1 as usize].load(Relaxed).saturating_sub(1)
    }
}

impl Drop for StreamGuard {
    fn drop(&mut self) {
        self.0.held[self.1 as usize].fetch_sub(1, Relaxed);
        self.0.streams.fetch_sub(1, Relaxed);
    }
}

fn presented(req: &Request<Body>) -> Option<&str> {
    let h = req.headers();
    if let Some(v) = h.get("x-api-key").and_then(|v| v.to_str().ok()) {
        return Some(v.trim());
    }
    h.get(header::AUTHORIZATION).and_then(|v| v.to_str().ok()).and_then(|v| v.strip_prefix("Bearer ")).map(str::trim)
}

/// The middleware: with keys configured, a request without a known key gets 401, and one over
/// its key's rate gets 429 with `Retry-After`; the key rides on in the request's extensions.
pub async fn require_key(State(state): State<AppState>, mut req: Request<Body>, next: Next) -> Response {
    let Some(keys) = &state.0.keys else { return next.run(req).await };
    let Some(key) = presented(&req).and_then(|p| keys.find(p)) else {
        let e = state.reject(ApiError::new(
            StatusCode::UNAUTHORIZED,
            ErrorCode::Unauthorized,
            None,
            "an API key is required: Authorization: Bearer KEY, or x-api-key: KEY",
        ));
        let mut r = e.into_response();
        r.headers_mut().insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
        return r;
    };
    if let Err(wait_s) = key.admit() {
        return state
            .reject(ApiError::limited(
                ErrorCode::RateLimited,
                format!("key {}: over its rate of {} requests a second", key.name, key.limits.rate_per_s),
                wait_s,
            ))
            .into_response();
    }
    tracing::Span::current().record("key", key.name.as_str());
    req.extensions_mut().insert(key);
    next.run(req).await
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> KeyLimits {
        KeyLimits {
            rate_per_s: 1.0,
            burst: 2.0,
            streams: 1,
            quota_evaluations: 100,
            quota_bytes: 1000,
            period: Duration::from_secs(3600),
        }
    }

    /// A key is found by its hash alone; a wrong key, a prefix, or the hash itself is not.
    #[test]
    fn regress_keys_match_by_hash_only() {
        let keys = Keys::parse(&[format!("ci:{}", hash_hex("s3cret-key"))], None, limits()).unwrap().unwrap();
        assert_eq!(keys.find("s3cret-key").unwrap().name, "ci");
        for wrong in ["s3cret-ke", "s3cret-key ", "", &hash_hex("s3cret-key")] {
            assert!(keys.find(wrong).is_none(), "{wrong:?}");
        }
        assert!(Keys::parse(&["ci:abc".into()], None, limits()).is_err());
        assert!(Keys::parse(&[], Some("# none\n\n"), limits()).unwrap().is_none());
        let file = format!("a {}\nb {}\n", hash_hex("1"), hash_hex("2"));
        assert_eq!(Keys::parse(&[], Some(&file), limits()).unwrap().unwrap().names(), ["a", "b"]);
    }

    /// The bucket gives its burst, then refuses with a wait; the stream cap and the quota hold.
    #[test]
    fn regress_rate_streams_and_quota() {
        let keys = Keys::parse(&[format!("k:{}", hash_hex("x"))], None, limits()).unwrap().unwrap();
        let k = keys.find("x").unwrap();
        assert!(k.admit().is_ok() && k.admit().is_ok());
        assert_eq!(k.admit(), Err(1));
        let g = k.open_stream(SlotKind::Flight).unwrap();
        assert_eq!(g.others_held(), 0);
        let refused = |r: Result<StreamGuard, ApiError>| r.err().map(|e| e.code());
        assert_eq!(refused(k.open_stream(SlotKind::Sweep)), Some(ErrorCode::QuotaExceeded), "one stream at a time");
        drop(g);
        k.reserve(60).unwrap();
        assert_eq!(k.reserve(50).err().map(|e| e.code()), Some(ErrorCode::QuotaExceeded), "60 + 50 > 100");
        k.reserve(40).unwrap();
        let g = k.open_stream(SlotKind::Sweep).unwrap();
        drop(g);
        k.charge_evaluations(1);
        assert_eq!(refused(k.open_stream(SlotKind::Flight)), Some(ErrorCode::QuotaExceeded), "101 of 100 used");
        // A fresh key: the bytes alone.
        let keys = Keys::parse(&[format!("b:{}", hash_hex("y"))], None, limits()).unwrap().unwrap();
        let k = keys.find("y").unwrap();
        k.charge_bytes(999);
        drop(k.open_stream(SlotKind::Flight).unwrap());
        k.charge_bytes(1);
        assert_eq!(refused(k.open_stream(SlotKind::Flight)), Some(ErrorCode::QuotaExceeded), "1000 bytes sent");
    }
}
