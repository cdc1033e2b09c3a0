//! The cost of `hpr fly` on the embedded `hpr98-l` example (a 98 mm rocket on an L-class motor,
//! drogue at apogee, main at 300 m), pad to ground at the default settings:
//!
//! - `hpr98-l/engine`: the engine alone, `Simulation::run` with a recorder that keeps nothing;
//! - `hpr98-l/summary`: `stream::fly` with no rows, the events encoded and dropped, and the
//!   summary computed (what `hpr fly --format summary` does, less the printing);
//! - `hpr98-l/ndjson_rows_0.1s`: the whole NDJSON stream, rows every 0.1 s, into a `Vec<u8>`.
//!
//! - `aero/computed`, `aero/declared_drag`, `aero/declared_rocketpy`: the engine alone on the
//!   same rocket with its computed drag and normal force, with a declared drag table (the
//!   computed drag sampled at sea level) and the computed normal force, and with that table and
//!   RocketPy's normal force (the model a flight had before the drag was computed): what the
//!   computed aerodynamics cost (docs/perf.md).
//!
//! Short samples, as in the engine's benchmark: `cargo bench -p hpr-service` takes about
//! fifteen seconds after the build.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use hpr_engine::recorder::Discard;
use hpr_engine::sim::Simulation;
use hpr_service::output::{FlightContext, FlightWriter, Format};
use hpr_service::{examples, stream};

fn ndjson(sim: &Simulation) -> Box<dyn FlightWriter> {
    Format::Ndjson.flight_writer(FlightContext::of(sim))
}

fn bench_fly(c: &mut Criterion) {
    let sim = examples::flight("hpr98-l").expect("the example exists").build().expect("the example builds");
    // One flight first, so that a broken example fails here rather than inside the timing, and
    // to size the buffer of the NDJSON case.
    let mut first = Vec::new();
    stream::fly_to(&sim, Some(0.1), u64::MAX, &mut *ndjson(&sim), &mut first).expect("the example flies");

    let mut g = c.benchmark_group("hpr98-l");
    g.bench_function("engine", |b| b.iter(|| sim.run(&mut Discard).unwrap()));
    g.bench_function("summary", |b| {
        b.iter(|| {
            stream::fly(&sim, None, u64::MAX, &mut *ndjson(&sim), &|| None, |line| {
                black_box(line);
                Ok(())
            })
            .unwrap()
        })
    });
    g.bench_function("ndjson_rows_0.1s", |b| {
        b.iter(|| {
            let mut out = Vec::with_capacity(first.len());
            stream::fly_to(&sim, Some(0.1), u64::MAX, &mut *ndjson(&sim), &mut out).unwrap();
            out
        })
    });
    g.finish();

    // The same rocket on a declared table: its computed C_D sampled every 0.01 in Mach at sea
    // level, power on the same as off, so the flights are near the same.
    let computed = sim.clone();
    let air = hpr_engine::aero::report::ReportAir::default();
    let aero = &computed.vehicle.aero;
    let mach: Vec<f64> = (0..=300).map(|i| f64::from(i) / 100.0).collect();
    let cd: Vec<f64> = mach.iter().map(|&m| aero.coefficients(m, 0.0, 1.0, &air).cd_total).collect();
    let table = hpr_engine::aero::MachTable::new("cd", mach, cd).expect("a table");
    let mut declared = computed.clone();
    declared.vehicle.aero.drag = hpr_engine::aero::Drag::declared(table);
    let mut flight = examples::flight("hpr98-l").unwrap();
    flight.rocket.aerodynamics.normal_force = hpr_service::wire::NormalForceSpec::Rocketpy;
    let mut rocketpy = flight.build().unwrap();
    rocketpy.vehicle.aero.drag = declared.vehicle.aero.drag.clone();
    let mut g = c.benchmark_group("aero");
    g.bench_function("computed", |b| b.iter(|| computed.run(&mut Discard).unwrap()));
    g.bench_function("declared_drag", |b| b.iter(|| declared.run(&mut Discard).unwrap()));
    g.bench_function("declared_rocketpy", |b| b.iter(|| rocketpy.run(&mut Discard).unwrap()));
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_fly
}
criterion_main!(benches);
