//! Test rockets and environments shared by the engine's tests and benchmarks: a Valetudo-like
//! body (RocketPy's Valetudo example's airframe mass, inertia and stations, `valetudo_inputs.json`)
//! on a motor whose thrust curve this project defines itself.

use crate::aero::{Aerodynamics, Lift, LiftSurface, MachTable};
use crate::atmosphere::{Atmosphere, AtmosphereTable, Wind};
use crate::earth::{Earth, EarthModel, Geodetic};
use crate::frames::Mat3;
use crate::mass::RigidBody;
use crate::motor::{Motor, Propellant, ThrustCurve};
use crate::sim::{Environment, Rail, Simulation};
use crate::vehicle::{Guide, MotorMount, Vehicle};

/// Reference diameter of the Valetudo-like body, m.
pub const DIAMETER_M: f64 = 0.0809;

/// A K-class motor of our own making: a fast rise to 1 kN, a regressive burn, 3.2 s, about
/// 2.4 kN·s; 1.4 kg of propellant lumped at 0.42 m from the nozzle; a 21.6 mm nozzle exit.
pub fn test_motor() -> Motor {
    let curve =
        ThrustCurve::new(vec![(0.0, 0.0), (0.05, 900.0), (0.5, 1000.0), (2.5, 700.0), (3.0, 300.0), (3.2, 0.0)])
            .expect("the test curve is valid");
    Motor {
        curve,
        propellant: Propellant::Lumped { mass_kg: 1.4, cg_m: 0.42, length_m: 0.72, radius_m: 0.0214 },
        dry_mass_kg: 0.5,
        dry_cg_m: 0.40,
        dry_inertia_kgm2: (0.02, 0.0002),
        nozzle_exit_radius_m: 0.0216,
        reference_pressure_pa: None,
    }
}

/// The Valetudo-like aerodynamics: constant C_D 0.5, a nose (C_Nα 2 at 0.128 m, a tangent
/// ogive's 0.466 L) and three fins (C_Nα 5 at 2.06 m).
pub fn test_aero() -> Aerodynamics {
    let mut a = Aerodynamics::constant_drag(0.5, DIAMETER_M);
    a.lift = Lift::from_surfaces(
        vec![
            LiftSurface::slope("nose", MachTable::constant(2.0), 0.128),
            LiftSurface::slope("fins", MachTable::constant(5.0), 2.06),
        ],
        None,
    );
    a
}

/// No aerodynamic force at all: a vacuum for the rocket whatever the air.
pub fn no_aero() -> Aerodynamics {
    Aerodynamics::constant_drag(0.0, DIAMETER_M)
}

/// The Valetudo-like vehicle on `aero`, with or without its motor.
pub fn vehicle(aero: Aerodynamics, with_motor: bool) -> Vehicle {
    let motors = if with_motor {
        vec![MotorMount { motor: test_motor(), nozzle_station_m: 2.158, ignition_s: 0.0 }]
    } else {
        Vec::new()
    };
    Vehicle {
        airframe: RigidBody { mass_kg: 8.257, cg_station_m: 1.134, inertia_cg: Mat3::diag(3.675, 3.675, 0.007) },
        motors,
        aero,
        // Rail buttons of 10 mm outer diameter at 0.91 m and 2.064 m.
        guides: vec![
            Guide { fore_station_m: 0.905, aft_station_m: 0.915 },
            Guide { fore_station_m: 2.059, aft_station_m: 2.069 },
        ],
        fins_past_aft_end_m: None,
        aft_end_station_m: 2.158,
        offsets: Default::default(),
    }
}

/// Uniform air: the same pressure and temperature at every height from −1 km to 100 km.
pub fn uniform_air(pressure_pa: f64, temperature_k: f64) -> Atmosphere {
    Atmosphere::Table(
        AtmosphereTable::new(vec![-1000.0, 100_000.0], vec![pressure_pa; 2], vec![temperature_k; 2])
            .expect("uniform table is valid"),
    )
}

/// A flat, non-rotating Earth with constant gravity at a site at height `h_m`.
pub fn flat_env(g_m_s2: f64, atmosphere: Atmosphere, wind: Wind) -> Environment {
    let site = Geodetic { lat_rad: 39.3897f64.to_radians(), lon_rad: (-8.288964f64).to_radians(), h_m: 160.0 };
    Environment { earth: Earth::new(site, 0.0, EarthModel::Flat { g_m_s2 }).expect("valid"), atmosphere, wind }
}

/// The WGS84, rotating Earth at Valetudo's site (Portugal, 160 m), standard atmosphere.
pub fn wgs84_env(wind: Wind) -> Environment {
    let site = Geodetic { lat_rad: 39.3897f64.to_radians(), lon_rad: (-8.288964f64).to_radians(), h_m: 160.0 };
    Environment {
        earth: Earth::new(site, 0.0, EarthModel::Wgs84 { rotating: true }).expect("valid"),
        atmosphere: Atmosphere::Isa1976,
        wind,
    }
}

/// Valetudo's rail: 5.7 m at 84.7°, heading 53°.
pub fn rail() -> Rail {
    Rail { length_m: 5.7, elevation_rad: 84.7f64.to_radians(), heading_rad: 53f64.to_radians(), friction: 0.0 }
}

/// The whole test flight: the Valetudo-like rocket on its motor, WGS84 Earth, ISA, `wind`.
pub fn test_flight(wind: Wind) -> Simulation {
    Simulation::new(vehicle(test_aero(), true), wgs84_env(wind), rail())
}

/// A Valetudo-class flight, for comparing cost with the spec's figure (1.1 ms for Valetudo on
/// its K400): the same airframe on a motor of our own of about 1.5 kN·s over 5.27 s
/// (1.41 kg of propellant), a drogue of C_D S 0.4537 m² at apogee with a 1 s lag, and
/// Valetudo's rail.
pub fn valetudo_class_flight(wind: Wind) -> Simulation {
    let mut motor = test_motor();
    motor.curve = ThrustCurve::new(vec![(0.0, 0.0), (0.3, 400.0), (4.5, 250.0), (5.27, 0.0)]).expect("valid");
    motor.propellant = Propellant::Lumped { mass_kg: 1.41, cg_m: 0.42, length_m: 0.72, radius_m: 0.0214 };
    let mut v = vehicle(test_aero(), true);
    v.motors[0].motor = motor;
    let mut sim = Simulation::new(v, wgs84_env(wind), rail());
    sim.parachutes.push(crate::sim::Parachute {
        name: "drogue".into(),
        cd_s_m2: 0.4537,
        trigger: crate::sim::Trigger::Apogee,
        lag_s: 1.0,
        added_air_m3: 0.0,
    });
    sim
}
