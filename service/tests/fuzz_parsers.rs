//! Property tests of the parsers (issue 11, "fuzzing of the parsers"): seeded mutations of valid
//! inputs (the reference data's RASP `.eng` files, a CSV curve, the embedded flights) must never
//! panic or hang the `.eng` parser, the CSV parser, or the JSON wire's parse-and-build; each
//! input either parses or is refused with a message. A fixed seed makes every run the same;
//! an input that failed once is kept below as a regression case.
//!
//! Coverage-guided fuzzing (cargo-afl) is the step `fuzz/run.sh` of `.ci/run` where it builds;
//! these run everywhere, in README's test command.

use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

const TOKENS: &[&[u8]] = &[
    b"0",
    b"-1",
    b"1e308",
    b"-1e308",
    b"1e-320",
    b"nan",
    b"inf",
    b"-0",
    b"0.0001",
    b"99999999999999999999",
    b" ",
    b"\n",
    b";",
    b",",
    b"\t",
    b"\r\n",
    b"P",
    b"\xff",
    b"\"",
    b"{",
    b"}",
    b"[",
    b"]",
    b":",
];

/// One random edit of `input`: a byte changed, a token inserted, a range deleted or repeated.
fn mutate(rng: &mut ChaCha8Rng, input: &mut Vec<u8>) {
    let n = input.len().max(1);
    let at = (rng.next_u64() % n as u64) as usize;
    match rng.next_u64() % 5 {
        0 if !input.is_empty() => {
            let i = at.min(input.len() - 1);
            input[i] = rng.next_u64() as u8;
        }
        1 => {
            let t = TOKENS[(rng.next_u64() % TOKENS.len() as u64) as usize];
            let at = at.min(input.len());
            input.splice(at..at, t.iter().copied());
        }
        2 if !input.is_empty() => {
            let end = (at + 1 + (rng.next_u64() % 64) as usize).min(input.len());
            input.drain(at.min(end)..end);
        }
        3 if !input.is_empty() => {
            let end = (at + 1 + (rng.next_u64() % 64) as usize).min(input.len());
            let piece: Vec<u8> = input[at.min(end)..end].to_vec();
            let times = 1 + rng.next_u64() % 8;
            for _ in 0..times {
                input.splice(end..end, piece.iter().copied());
            }
        }
        _ => {
            // A number in the text replaced by an extreme one.
            let t = TOKENS[(rng.next_u64() % 10) as usize];
            if let Some(pos) = input.iter().skip(at).position(|b| b.is_ascii_digit()) {
                let s = at + pos;
                let e = s + input[s..].iter().take_while(|b| b.is_ascii_digit() || **b == b'.').count();
                input.splice(s..e, t.iter().copied());
            }
        }
    }
}

fn reference_dir() -> std::path::PathBuf {
    let dir = std::env::var("HPR_REFERENCE_DIR")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference").to_string());
    let dir = std::path::PathBuf::from(dir);
    assert!(dir.is_dir(), "reference data not found at {} (set HPR_REFERENCE_DIR)", dir.display());
    dir
}

/// 20,000 mutated `.eng` files (from the reference data's motors) parse or fail with a
/// message, each in well under a second.
#[test]
fn fuzz_eng_parser_never_panics() {
    let dir = reference_dir().join("openrocket/motors");
    let mut files: Vec<Vec<u8>> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "eng"))
        .map(|e| std::fs::read(e.path()).unwrap())
        .collect();
    files.sort();
    assert!(files.len() >= 5, "only {} .eng files in {}", files.len(), dir.display());
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut ok, mut refused) = (0, 0);
    for i in 0..20_000u64 {
        let mut input = files[(i % files.len() as u64) as usize].clone();
        for _ in 0..1 + rng.next_u64() % 4 {
            mutate(&mut rng, &mut input);
        }
        let t0 = Instant::now();
        match hpr_engine::motor::parse_eng(&input) {
            Ok(_) => ok += 1,
            Err(e) => {
                assert!(!e.to_string().is_empty());
                refused += 1
            }
        }
        assert!(t0.elapsed() < Duration::from_secs(1), "input {i} took {:?}", t0.elapsed());
    }
    println!("{ok} parsed, {refused} refused");
    assert!(ok > 1000 && refused > 1000, "{ok} parsed, {refused} refused: the mutations should do both");
}

/// 20,000 mutated CSV curves parse or fail with a message.
#[test]
fn fuzz_csv_parser_never_panics() {
    let base = b"time,thrust\n0,0\n0.05,900\n0.5,820\n1.4,760\n1.5,0\n".to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut ok = 0;
    for _ in 0..20_000 {
        let mut input = base.clone();
        for _ in 0..1 + rng.next_u64() % 4 {
            mutate(&mut rng, &mut input);
        }
        let text = String::from_utf8_lossy(&input);
        if let Ok(points) = hpr_service::wire::parse_csv_curve(&text) {
            ok += 1;
            // What parses is also checked as a curve, which may refuse it, but not panic.
            let _ = hpr_engine::motor::ThrustCurve::new(points);
        }
    }
    assert!(ok > 1000, "{ok} parsed");
}

/// 5,000 mutated flight documents (the embedded examples as JSON text) are parsed and, when they
/// parse, checked and built: never a panic, and each well under a second. Builds that pass are
/// not flown here (the live fuzzer of `fuzz/` flies them).
#[test]
fn fuzz_wire_parse_and_build_never_panic() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut built, mut refused) = (0, 0);
    for i in 0..5_000u64 {
        let (_, _, text) = hpr_service::examples::EXAMPLES[(i % 2) as usize];
        let mut input = text.as_bytes().to_vec();
        for _ in 0..1 + rng.next_u64() % 3 {
            mutate(&mut rng, &mut input);
        }
        let t0 = Instant::now();
        let r = hpr_service::request::parse_body::<hpr_service::request::FlightRequest>(
            format!("{{\"flight\": {}}}", String::from_utf8_lossy(&input)).as_bytes(),
        );
        if let Ok(req) = r {
            match req.check(&hpr_service::request::FlightLimits::default()) {
                Ok(_) => built += 1,
                Err(e) => {
                    assert!(!e.reason.is_empty());
                    refused += 1
                }
            }
        } else {
            refused += 1;
        }
        assert!(t0.elapsed() < Duration::from_secs(1), "input {i} took {:?}", t0.elapsed());
    }
    println!("{built} built, {refused} refused");
    assert!(built > 100 && refused > 100, "{built} built, {refused} refused");
}
