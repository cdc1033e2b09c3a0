//! What the aerodynamics reports outside a flight: the coefficients at a Mach number and angle
//! of attack (the `hpr aero` table, `POST /aerodynamics`), through the same loads call the
//! flight makes, and the centre of pressure and static margin against Mach.

use super::{coefficients, Aerodynamics, Drag, Flow};
use crate::frames::{Body, Vec3};

/// The air a coefficient table is taken in: ISA sea level by default (as OpenRocket's tables).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReportAir {
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic viscosity, Pa·s.
    pub viscosity_pa_s: f64,
    /// Speed of sound, m/s.
    pub sound_speed_m_s: f64,
}

impl Default for ReportAir {
    /// US Standard Atmosphere 1976 at sea level.
    fn default() -> Self {
        Self { density_kg_m3: 1.2250, viscosity_pa_s: 1.7894e-5, sound_speed_m_s: 340.294 }
    }
}

/// The coefficients at one flow condition, on the reference area and length.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Coefficients {
    /// Mach number.
    pub mach: f64,
    /// Angle of attack, degrees.
    pub alpha_deg: f64,
    /// Reynolds number on the rocket's length (computed drag), or null.
    pub reynolds: Option<f64>,
    /// The normal-force slope per radian: the sum of the small-angle slopes at α = 0, C_N/α
    /// (body lift included) at other angles.
    pub cn_alpha_per_rad: f64,
    /// The normal-force coefficient at α.
    pub cn: f64,
    /// The centre of pressure, m aft of the nose tip (null where there is no normal force).
    pub cp_station_m: Option<f64>,
    /// The drag coefficient at zero angle of attack.
    pub cd_total: f64,
    /// Its skin friction (computed drag only).
    pub cd_friction: Option<f64>,
    /// Its pressure drag (computed drag only).
    pub cd_pressure: Option<f64>,
    /// Its base drag (computed drag only).
    pub cd_base: Option<f64>,
    /// The axial-force coefficient at α (the drag's growth with α for computed drag, cos α for
    /// a declared one).
    pub ca: f64,
    /// Roll forcing from the fins' cant, per unit reference area and length.
    pub c_l0: f64,
    /// Roll damping per unit p d/2V.
    pub c_lp: f64,
    /// Pitch damping per unit q d/2V about `cg_station_m`: −2 Σ C_Nα,i (x_i − x_cg)²/d² from
    /// the components' local flows (no separate coefficient is flown).
    pub c_mq: f64,
    /// The centre of mass the moments are taken about, m aft of the nose tip.
    pub cg_station_m: f64,
}

impl Aerodynamics {
    /// The coefficients at Mach `mach` and angle of attack `alpha_rad` (in the x–z plane), in
    /// `air`, with the moments' centre at `cg_station_m`; power off.
    pub fn coefficients(&self, mach: f64, alpha_rad: f64, cg_station_m: f64, air: &ReportAir) -> Coefficients {
        let speed = mach * air.sound_speed_m_s;
        let (sa, ca) = alpha_rad.sin_cos();
        let u = Vec3::<Body>::new(speed * sa, 0.0, speed * ca);
        let flow = Flow {
            v_o_air: u,
            v_cm_air: u,
            omega: Vec3::zeros(),
            speed_m_s: speed,
            mach,
            rho_kg_m3: air.density_kg_m3,
            viscosity_pa_s: air.viscosity_pa_s,
            powered: false,
            exit_area_m2: 0.0,
        };
        let q_a = 0.5 * air.density_kg_m3 * speed * speed * self.reference_area_m2;
        let loads = self.loads(&flow);
        let (cn, cp) = if q_a > 0.0 && alpha_rad != 0.0 {
            let cn = -loads.force.x() / q_a;
            let cp = (loads.force.x() != 0.0).then(|| -loads.moment.y() / loads.force.x());
            (cn, cp)
        } else {
            (0.0, self.lift.cp_station_m(mach))
        };
        let cn_alpha = if alpha_rad != 0.0 { cn / alpha_rad } else { self.lift.cn_alpha(mach) };
        let ca_coef = if q_a > 0.0 { -loads.force.z() / q_a } else { 0.0 };
        let (cd_total, split, reynolds) = match &self.drag {
            Drag::Declared { power_off, .. } => (power_off.at(mach), None, None),
            Drag::Computed(b) => {
                let re = air.density_kg_m3 * speed * b.length_m / air.viscosity_pa_s;
                let s = b.cd(mach, re, 0.0);
                (s.total(), Some(s), Some(re))
            }
        };
        let (c_l0, c_lp) = self.lift.roll_at(mach).unwrap_or((0.0, 0.0));
        let d = self.reference_length_m;
        let c_mq = (0..self.lift.kinds().len())
            .map(|k| {
                let (c, x) = self.lift.surface_at(k, mach);
                let c = match self.lift.kinds()[k] {
                    super::LiftKind::Slope => c,
                    super::LiftKind::BodyLift => 0.0,
                    super::LiftKind::Directional([xx, _, _]) => c * xx,
                };
                -2.0 * c * (x - cg_station_m).powi(2) / (d * d)
            })
            .sum();
        let _ = coefficients::GAMMA;
        Coefficients {
            mach,
            alpha_deg: alpha_rad.to_degrees(),
            reynolds,
            cn_alpha_per_rad: cn_alpha,
            cn,
            cp_station_m: cp,
            cd_total,
            cd_friction: split.map(|s| s.friction),
            cd_pressure: split.map(|s| s.pressure),
            cd_base: split.map(|s| s.base),
            ca: ca_coef,
            c_l0,
            c_lp,
            c_mq,
            cg_station_m,
        }
    }

    /// The static margin (x_cp − x_cg)/d at Mach `mach`, calibres; None without a normal force.
    pub fn static_margin_cal(&self, mach: f64, cg_station_m: f64) -> Option<f64> {
        let cp = self.lift.cp_station_m(mach)?;
        (self.lift.cn_alpha(mach) > 0.0).then(|| (cp - cg_station_m) / self.reference_length_m)
    }
}
