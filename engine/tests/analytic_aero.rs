//! The computed aerodynamics against closed forms and its own invariants: slender-body theory's
//! nose, symmetry (no side force without sideslip), fins in axial flow from either end, the
//! canted-fin spin-up against the balance of forcing and damping, and the roll damping against
//! slender-wing theory (Barrowman 1967; Niskanen 2013; Ribner 1947; Jones 1946).

use hpr_engine::aero::report::ReportAir;
use hpr_engine::aero::{computed, Aerodynamics, BuildOptions, Drag, Flow, MachTable};
use hpr_engine::atmosphere::Wind;
use hpr_engine::fixtures::{self, flat_env, uniform_air};
use hpr_engine::frames::{Attitude, Body, Vec3};
use hpr_engine::recorder::Memory;
use hpr_engine::rocket::{BodyTube, Component, FinSet, NoseCone, NoseShape, PartMass, Placed, Surface};
use hpr_engine::sim::{FreeStart, Simulation};
use hpr_engine::vehicle::Vehicle;

const R: f64 = 0.05;

fn mass() -> PartMass {
    PartMass::Given { mass_kg: 0.0, cg_from_fore_m: None }
}

/// A nose, a tube and a fin set of `count` fins at `roll` with `cant`.
fn rocket(shape: NoseShape, count: u32, roll: f64, cant: f64) -> Vec<Placed> {
    let mut fins = FinSet::trapezoidal(count, 0.2, 0.1, 0.1, 0.1, 0.004, cant, R, None, mass());
    fins.roll_rad = roll;
    vec![
        Placed {
            station_m: 0.0,
            component: Component::NoseCone(NoseCone {
                shape,
                length_m: 0.4,
                base_radius_m: R,
                surface: Surface::default(),
                mass: mass(),
            }),
        },
        Placed {
            station_m: 0.4,
            component: Component::BodyTube(BodyTube {
                length_m: 1.6,
                radius_m: R,
                surface: Surface::default(),
                mass: mass(),
            }),
        },
        Placed { station_m: 1.8, component: Component::FinSet(fins) },
    ]
}

fn flow(v: Vec3<Body>, omega: Vec3<Body>) -> Flow {
    Flow {
        v_o_air: v,
        v_cm_air: v,
        omega,
        speed_m_s: v.norm(),
        mach: v.norm() / 340.294,
        rho_kg_m3: 1.225,
        viscosity_pa_s: 1.7894e-5,
        powered: false,
        exit_area_m2: 0.0,
    }
}

/// Slender-body theory: a pointed body's normal-force slope is 2 on its base area whatever its
/// shape and Mach number (Munk 1924; Barrowman 1967, ch. 3). A nose alone, body lift off, at
/// α = 10⁻⁴ rad meets q A_base 2 sin α through the loads call to 1e-12 (rounding), at Mach 0.3
/// and 2, for every shape.
#[test]
fn analytic_slender_nose_lifts_two_per_base_area() {
    for shape in [
        NoseShape::Conical,
        NoseShape::Ogive,
        NoseShape::VonKarman,
        NoseShape::Haack { c: 1.0 / 3.0 },
        NoseShape::Parabolic { k: 0.75 },
        NoseShape::PowerSeries { n: 0.5 },
        NoseShape::Elliptical,
        NoseShape::OgiveSeries { k: 0.5 },
    ] {
        let nose = rocket(shape, 3, 0.0, 0.0).remove(0);
        let mut opts = BuildOptions::new(2.0 * R);
        opts.body_lift = false;
        let aero = computed(&[nose], &opts);
        for mach in [0.3, 2.0] {
            let a = 1e-4f64;
            let v = mach * 340.294;
            let l = aero.loads(&flow(Vec3::new(v * a.sin(), 0.0, v * a.cos()), Vec3::zeros()));
            let q_a = 0.5 * 1.225 * v * v * core::f64::consts::PI * R * R;
            let cn = -l.force.x() / q_a;
            assert!((cn / (2.0 * a.sin()) - 1.0).abs() < 1e-12, "{shape:?} M {mach}: C_N/sin α = {}", cn / a.sin());
        }
    }
}

/// A rocket with three or more evenly spaced fins has no side force and no yawing moment at
/// any angle of attack in the x–z plane, at any roll position of its fins, pitching or not:
/// exactly zero, the components' forces lying in the plane of their crossflow.
#[test]
fn analytic_no_side_force_without_sideslip() {
    for (count, roll) in [(3, 0.0), (3, 0.7), (4, 0.3), (6, 1.1)] {
        let aero = computed(&rocket(NoseShape::Ogive, count, roll, 0.0), &BuildOptions::new(2.0 * R));
        for alpha in [0.01f64, 0.2, 1.0, 2.5] {
            let v = 150.0;
            let l = aero.loads(&flow(Vec3::new(v * alpha.sin(), 0.0, v * alpha.cos()), Vec3::new(0.0, 0.3, 0.0)));
            assert_eq!(l.force.y(), 0.0, "{count} fins at {roll}, α {alpha}");
            assert_eq!(l.moment.x(), 0.0, "{count} fins at {roll}, α {alpha}");
            assert!(l.force.x() < 0.0, "the normal force opposes the crossflow");
        }
    }
}

/// A fin set's (and every component's) normal force follows the crossflow V sin α: it
/// vanishes for axial flow from the nose and from the tail, for one, two and four fins
/// (spec: Fins at any angle of attack), and tail first it has the sign that restores the
/// crossflow, as nose first.
#[test]
fn analytic_fin_force_vanishes_in_axial_flow_from_either_end() {
    for count in [1, 2, 4] {
        let aero = computed(&rocket(NoseShape::Ogive, count, 0.4, 0.0), &BuildOptions::new(2.0 * R));
        for vz in [200.0, -200.0] {
            let l = aero.loads(&flow(Vec3::new(0.0, 0.0, vz), Vec3::zeros()));
            assert_eq!((l.force.x(), l.force.y()), (0.0, 0.0), "{count} fins, axial {vz}");
            assert_eq!((l.moment.x(), l.moment.y()), (0.0, 0.0), "{count} fins, axial {vz}");
            let near = aero.loads(&flow(Vec3::new(1e-3 * vz.abs(), 0.0, vz), Vec3::zeros()));
            assert!(near.force.x() < 0.0, "{count} fins, axial {vz}: {}", near.force.x());
        }
    }
}

/// Canted fins at constant airspeed spin the rocket up to the rate where the computed model's
/// forcing and damping balance, p_ss = −2 V C_l0/(C_lp d), with time constant
/// τ = 4 I_z/(ρ V A d² |C_lp|) (spec: Roll). The drag is set to zero and gravity off so that
/// the airspeed, and so the Mach number and the coefficients, stay constant: the closed form
/// is then exact and the flight must follow it to the integrator's tolerance (1e-7 of p_ss).
#[test]
fn analytic_computed_canted_fins_spin_to_the_balance() {
    let v = 120.0;
    let mut aero = computed(&rocket(NoseShape::Ogive, 4, 0.0, 0.5f64.to_radians()), &BuildOptions::new(2.0 * R));
    aero.drag = Drag::declared(MachTable::constant(0.0));
    let start = FreeStart {
        t_s: 0.0,
        r_o: Vec3::new(0.0, 0.0, 1000.0),
        v_o: Vec3::new(0.0, 0.0, v),
        attitude: Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.0),
        omega: Vec3::zeros(),
    };
    let env = flat_env(0.0, uniform_air(101_325.0, 288.15), Wind::CALM);
    let veh = Vehicle { aero: aero.clone(), ..fixtures::vehicle(fixtures::no_aero(), false) };
    let mut sim = Simulation::new(veh, env, fixtures::rail());
    sim.free_start = Some(start);
    sim.settings.time_cap_s = 6.0;
    let mut rec = Memory::default();
    sim.run(&mut rec).unwrap();
    let air = sim.env.atmosphere.air(0.0).unwrap();
    let mach = rec.steps[0].mach;
    let (c_l0, c_lp) = aero.lift.roll_at(mach).unwrap();
    let (a, d) = (aero.reference_area_m2, aero.reference_length_m);
    let iz = sim.vehicle.dry().inertia_cg.m[(2, 2)];
    let p_ss = -2.0 * v * c_l0 / (c_lp * d);
    let tau = 4.0 * iz / (air.density_kg_m3 * v * a * d * d * c_lp.abs());
    let mut worst: f64 = 0.0;
    for s in &rec.steps {
        let exact = p_ss * (1.0 - (-s.t_s / tau).exp());
        worst = worst.max((s.omega.z() - exact).abs() / p_ss);
    }
    eprintln!("p_ss {p_ss:.3} rad/s, τ {tau:.3} s, worst {worst:e}");
    assert!(p_ss > 0.0, "positive cant drives positive roll");
    assert!(worst < 1e-7, "roll rate left the closed form by {worst:e} of p_ss");
}

/// The roll damping of a planar delta (two fins, a vanishing body) against slender-wing
/// theory, C_lp = −πA/32 on the wing's area and span (Ribner 1947, NACA TN 1423). Strip theory
/// with the fin's own three-dimensional slope (Barrowman's, which hpr flies) tends to −πA/24 as
/// A → 0 (4/3 of the theory) and falls towards it as the span grows; strip theory with the
/// two-dimensional slope 2π (Niskanen 2013, eq. 3.71, which OpenRocket flies) gives −π/6
/// whatever A: 10.6 times the theory at A = 0.5 and 2.7 times at A = 2. Measured: hpr 1.10 and
/// 0.98 of it; the bounds [1.0, 1.2] and [0.9, 1.1], OpenRocket's beyond 8 and 2.5 (ADR 0021).
#[test]
fn analytic_roll_damping_against_slender_wing_theory() {
    for (aspect, hpr_range, or_floor) in [(0.5, 1.0..1.2, 8.0), (2.0, 0.9..1.1, 2.5)] {
        // A delta pair of root chord c and span s each side: area c s, aspect ratio 4s/c.
        let c = 0.4;
        let s = aspect * c / 4.0;
        let r = 1e-4;
        let fins = FinSet::trapezoidal(2, c, 0.0, s, c, 0.001, 0.0, r, None, mass());
        let comps = vec![
            Placed {
                station_m: 0.0,
                component: Component::BodyTube(BodyTube {
                    length_m: 1.0,
                    radius_m: r,
                    surface: Surface::default(),
                    mass: mass(),
                }),
            },
            Placed { station_m: 0.5, component: Component::FinSet(fins) },
        ];
        let d = 2.0 * r;
        let aero = computed(&comps, &BuildOptions::new(d));
        let (_, c_lp) = aero.lift.roll_at(0.0).unwrap();
        // On the wing: L = q S b C_lp,w (p b/2V) = q A_ref d C_lp (p d/2V).
        let (area_wing, span) = (c * s, 2.0 * (s + r));
        let to_wing = aero.reference_area_m2 * d * d / (area_wing * span * span);
        let ribner = -core::f64::consts::PI * span * span / area_wing / 32.0;
        let ratio = c_lp * to_wing / ribner;
        // OpenRocket's: C_ld = N 2π ω Σ c ξ² Δξ/(A_ref d V), as C_lp = −4π N G/(A_ref d²).
        let g = c * s * s * s / 12.0;
        let openrocket = -4.0 * core::f64::consts::PI * 2.0 * g / (aero.reference_area_m2 * d * d) * to_wing / ribner;
        eprintln!("A {aspect}: hpr/theory {ratio:.3}, OpenRocket/theory {openrocket:.3}");
        assert!(hpr_range.contains(&ratio), "A {aspect}: hpr's damping {ratio:.3} of slender-wing theory");
        assert!(openrocket > or_floor, "A {aspect}: {openrocket}");
    }
}

/// The loads call is the coefficients' own: the table's C_N and centre of pressure at α come
/// from it, and at small α meet the small-angle sums.
#[test]
fn regress_report_is_the_loads_call() {
    let aero: Aerodynamics = computed(&rocket(NoseShape::VonKarman, 4, 0.0, 0.0), &BuildOptions::new(2.0 * R));
    let air = ReportAir::default();
    let c0 = aero.coefficients(0.3, 0.0, 1.0, &air);
    let c1 = aero.coefficients(0.3, 1e-5, 1.0, &air);
    assert!((c1.cn_alpha_per_rad / c0.cn_alpha_per_rad - 1.0).abs() < 1e-4);
    assert!((c1.cp_station_m.unwrap() - c0.cp_station_m.unwrap()).abs() < 1e-4);
    assert!(c0.c_mq < 0.0 && c0.cd_total > 0.0);
}
