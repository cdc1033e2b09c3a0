//! The air: the US Standard Atmosphere 1976 to 86 km, a user table atmosphere, and the wind as
//! a constant vector or a table of vectors against height.
//!
//! Heights are above sea level (h − N, see `earth`). The model page is
//! `docs/earth-and-atmosphere.md`; the choice of model is ADR 0004.
//!
//! Source: NOAA, NASA and USAF (1976), "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562,
//! cited below as US1976 with its equation and table numbers.

use crate::cursor::Cursor;
use crate::frames::{Launch, Vec3};

/// The state of the air at one height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Air {
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity (Sutherland), Pa·s.
    pub dynamic_viscosity_pa_s: f64,
}

/// Errors in an atmosphere or wind description, or a height outside it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AtmosphereError {
    /// A table that is empty, not increasing in height, or has a non-positive value.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A height outside the model.
    #[error("height {h_m:.1} m is outside the atmosphere model ({lo_m:.0} m to {hi_m:.0} m)")]
    OutOfRange {
        /// The height asked for.
        h_m: f64,
        /// The model's floor.
        lo_m: f64,
        /// The model's ceiling.
        hi_m: f64,
    },
}

/// Universal gas constant R*, J/(mol·K) (US1976, Table 2; the 1976 value, not CODATA's).
pub const R_STAR_J_MOL_K: f64 = 8.314_32;
/// Mean molecular weight of sea-level air M₀, kg/mol (US1976, Table 3 and eq. 20).
pub const M0_KG_MOL: f64 = 0.028_964_4;
/// Specific gas constant of air R*/M₀, J/(kg·K) (US1976, eqs. 42 and 50).
pub const R_AIR_J_KG_K: f64 = R_STAR_J_MOL_K / M0_KG_MOL;
/// Ratio of specific heats γ of air (US1976, eq. 50).
pub const GAMMA_AIR: f64 = 1.4;
/// Standard gravity g₀′, m/s² (US1976, Table 2, in m²/(s²·m′)).
pub const G0_M_S2: f64 = 9.806_65;
/// The effective Earth radius r₀ of the geopotential height, m (US1976, eq. 18).
pub const R0_M: f64 = 6_356_766.0;
/// Sutherland's constant β, kg/(s·m·K^½) (US1976, eq. 51).
const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland's constant S, K (US1976, eq. 51).
const SUTHERLAND_S_K: f64 = 110.4;

/// Base geopotential heights H_b of the seven layers and the top, m′ (US1976, Table 4).
const ISA_BASE_H_M: [f64; 8] = [0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0];
/// Molecular-scale temperature gradients L_M,b, K/m′ (US1976, Table 4).
const ISA_LAPSE_K_M: [f64; 7] = [-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002];
/// Base molecular-scale temperatures T_M,b, K: 288.15 K and the sums of L_M,b ΔH (US1976, eq. 23
/// and Table 4).
const ISA_BASE_T_K: [f64; 8] = [288.15, 216.65, 216.65, 228.65, 270.65, 270.65, 214.65, 186.946];
/// Base pressures P_b, Pa: 101325 Pa and the barometric formula (US1976, eqs. 33a and 33b)
/// carried from layer to layer in double precision, so that the pressure is continuous at the
/// layer boundaries to rounding; the standard's own table rounds them to 5–7 digits (22632.06,
/// 5474.889, 868.0187, 110.9063, 66.93887, 3.956420 Pa, US1976 Table 4), which the tests check.
const ISA_BASE_P_PA: [f64; 8] = [
    101_325.0,
    22_632.063_973_462_926,
    5_474.888_669_677_778,
    868.018_684_755_228_8,
    110.906_305_554_966_05,
    66.938_873_118_687_37,
    3.956_420_428_040_732_7,
    0.373_383_589_976_216_2,
];
/// g₀ M₀ / R*, K/m′, the constant of the barometric formula (US1976, eqs. 33a and 33b).
const ISA_GMR_K_M: f64 = G0_M_S2 * M0_KG_MOL / R_STAR_J_MOL_K;
/// Floor and ceiling of the 1976 standard's lower atmosphere, geometric metres (US1976, p. 1:
/// the equations hold from −5 km to 86 km).
pub const ISA_MIN_H_M: f64 = -5_000.0;
/// See [`ISA_MIN_H_M`].
pub const ISA_MAX_H_M: f64 = 86_000.0;
/// The ratio M/M₀ of the mean molecular weight from 80 km to 86 km geometric, every 0.5 km
/// (US1976, Table 8). Below 80 km it is 1.
const ISA_M_RATIO: [f64; 13] = [
    1.0, 0.999_996, 0.999_989, 0.999_971, 0.999_941, 0.999_909, 0.999_870, 0.999_829, 0.999_786, 0.999_741, 0.999_694,
    0.999_641, 0.999_579,
];

/// Sutherland's law for the dynamic viscosity, Pa·s (US1976, eq. 51).
#[inline]
fn sutherland_pa_s(t_k: f64) -> f64 {
    SUTHERLAND_BETA * t_k * t_k.sqrt() / (t_k + SUTHERLAND_S_K)
}

/// The air from pressure, the molecular-scale temperature (for density and sound, US1976
/// eqs. 42 and 50) and the kinetic temperature (for viscosity, US1976 eq. 51).
#[inline]
fn air_from(pressure_pa: f64, t_molecular_k: f64, t_kinetic_k: f64) -> Air {
    Air {
        pressure_pa,
        density_kg_m3: pressure_pa / (R_AIR_J_KG_K * t_molecular_k),
        temperature_k: t_kinetic_k,
        speed_of_sound_m_s: (GAMMA_AIR * R_AIR_J_KG_K * t_molecular_k).sqrt(),
        dynamic_viscosity_pa_s: sutherland_pa_s(t_kinetic_k),
    }
}

/// The layer of geopotential height `h` (m′): the last base at or below it; below 0 the first
/// layer extends down (US1976 defines it from −5 km). A scan of seven entries beats a binary
/// search at this size.
#[inline]
fn isa_layer(h: f64) -> usize {
    let mut b = 0;
    while b < 6 && h >= ISA_BASE_H_M[b + 1] {
        b += 1;
    }
    b
}

/// The barometric formula in layer `b` at geopotential height `h` (m′): the pressure, Pa
/// (US1976, eqs. 33a and 33b), and the molecular-scale temperature, K (US1976, eq. 23).
fn isa_barometric(b: usize, h: f64) -> (f64, f64) {
    let dh = h - ISA_BASE_H_M[b];
    let lapse = ISA_LAPSE_K_M[b];
    let tb = ISA_BASE_T_K[b];
    let t_m = tb + lapse * dh;
    // (T_b/T_M)^(g₀M₀/(R* L)) as exp(−(g₀M₀/(R* L)) ln(1 + L ΔH/T_b)): the power of the
    // rounded ratio T_b/T_M would carry its rounding times the exponent (34 in the layer from
    // 20 km, 4e-15 relative), the logarithm of 1 + x does not.
    let p = if lapse == 0.0 {
        ISA_BASE_P_PA[b] * (-ISA_GMR_K_M * dh / tb).exp()
    } else {
        ISA_BASE_P_PA[b] * (-(ISA_GMR_K_M / lapse) * (lapse * dh / tb).ln_1p()).exp()
    };
    (p, t_m)
}

/// Cell width of the interpolants, geometric m.
const ISA_CELL_M: f64 = 100.0;
/// The interpolants' first node, geometric m: below the standard's −5 km.
const ISA_CELL_LO_M: f64 = -5_100.0;
/// Cells up to 86 100 m, above the standard's top of 86 km.
const ISA_CELLS: usize = 912;

/// The quintic Hermite polynomial on t ∈ [0, 1) in monomial form from the value f, slope d and
/// curvature s (on t) at both ends (e.g. Burden and Faires, Numerical Analysis, §3.4).
fn quintic_hermite((f0, d0, s0): (f64, f64, f64), (f1, d1, s1): (f64, f64, f64)) -> [f64; 6] {
    let df = f1 - f0;
    [
        f0,
        d0,
        0.5 * s0,
        10.0 * df - 6.0 * d0 - 4.0 * d1 - 0.5 * (3.0 * s0 - s1),
        -15.0 * df + 8.0 * d0 + 7.0 * d1 + 0.5 * (3.0 * s0 - 2.0 * s1),
        6.0 * df - 3.0 * (d0 + d1) - 0.5 * (s0 - s1),
    ]
}

/// One stretch of geometric height inside one layer: its polynomials in
/// t = (z − z₀)·inv_width for the pressure, the density and the inverse speed of sound.
#[derive(Clone)]
struct IsaPiece {
    z0_m: f64,
    inv_width: f64,
    pressure: [f64; 6],
    density: [f64; 6],
    inv_sound: [f64; 6],
}

/// A cell of 100 m of geometric height: one piece, or two where a layer base falls inside it
/// (`above` from `split_m` up; `split_m` is infinite in a cell of one piece).
struct IsaCell {
    split_m: f64,
    below: IsaPiece,
    above: IsaPiece,
}

/// The value, first and second derivative in geometric height z of the pressure, the density
/// and the inverse speed of sound at z, in layer `b`. In geopotential height H, with T = T_M
/// linear in the layer (slope L) and G = g₀M₀/R*: P′ = −P G/T (hydrostatics with the gas law,
/// US1976 eqs. 31–33) and P″ = −G(P′T − P L)/T²; ρ = P/(R T) (US1976 eq. 42) with
/// ρ′ = N/(R T²), N = P′T − P L, and ρ″ = (P″T² − 2 L N)/(R T³); 1/a = (γ R T)^(−½) (US1976
/// eq. 50) with (1/a)′ = −L/(2T)·(1/a) and (1/a)″ = 3L²/(4T²)·(1/a). Then to z by the chain
/// rule through H = r₀z/(r₀ + z) (US1976 eq. 18): dH/dz = (r₀/(r₀ + z))², d²H/dz² =
/// −2r₀²/(r₀ + z)³.
fn isa_jets(b: usize, z: f64) -> [(f64, f64, f64); 3] {
    let h = R0_M * z / (R0_M + z);
    let l = ISA_LAPSE_K_M[b];
    let (p, t) = isa_barometric(b, h);
    let dp = -p * ISA_GMR_K_M / t;
    let ddp = -ISA_GMR_K_M * (dp * t - p * l) / (t * t);
    let n = dp * t - p * l;
    let rho =
        (p / (R_AIR_J_KG_K * t), n / (R_AIR_J_KG_K * t * t), (ddp * t * t - 2.0 * l * n) / (R_AIR_J_KG_K * t * t * t));
    let ia = 1.0 / (GAMMA_AIR * R_AIR_J_KG_K * t).sqrt();
    let inv_a = (ia, -l / (2.0 * t) * ia, 3.0 * l * l / (4.0 * t * t) * ia);
    let q = R0_M / (R0_M + z);
    let (h1, h2) = (q * q, -2.0 * q * q / (R0_M + z));
    [(p, dp, ddp), rho, inv_a].map(|(f, d, s)| (f, d * h1, s * h1 * h1 + d * h2))
}

/// The piece over [z0, z1] in layer `b`.
fn isa_piece(b: usize, z0: f64, z1: f64) -> IsaPiece {
    let w = z1 - z0;
    let ends = [z0, z1].map(|z| isa_jets(b, z).map(|(f, d, s)| (f, d * w, s * w * w)));
    IsaPiece {
        z0_m: z0,
        inv_width: 1.0 / w,
        pressure: quintic_hermite(ends[0][0], ends[1][0]),
        density: quintic_hermite(ends[0][1], ends[1][1]),
        inv_sound: quintic_hermite(ends[0][2], ends[1][2]),
    }
}

/// The layer at geometric height `z`.
fn isa_layer_at(z: f64) -> usize {
    isa_layer(R0_M * z / (R0_M + z))
}

/// The quintic Hermite interpolants of the pressure, the density and the inverse speed of sound
/// on cells of 100 m of geometric height, from each quantity's value and first two derivatives
/// in z at the ends of each piece (`isa_jets`), each piece inside one layer: a cell that holds
/// a layer base is split there. The interpolation error is at most |f⁽⁶⁾| Δz⁶/46080 (the
/// Hermite remainder), about (Δz/H_s)⁶/46080 ≈ 6e-17 relative for the pressure and density over
/// the 6.3–8.4 km scale heights H_s of the lower layers, and far less for 1/a: below rounding.
/// Measured against the formulas on 2·10⁵ heights (tests): the pressure within 2.3e-15
/// relative below 60 km and 4.6e-15 above, all but ~1e-15 of it rounding. They replace a
/// power, a division and a square root at every derivative evaluation (the power cost 12 % of
/// a flight), and taken in geometric height they also spare the division to geopotential
/// height, which lay on its critical path.
fn isa_cells() -> &'static [IsaCell; ISA_CELLS] {
    // A fixed-size array: an index clamped below ISA_CELLS needs no bounds check.
    static CELLS: std::sync::OnceLock<Box<[IsaCell; ISA_CELLS]>> = std::sync::OnceLock::new();
    CELLS.get_or_init(|| {
        // The layer bases in geometric height, z_b = r₀H_b/(r₀ − H_b) (US1976 eq. 18 inverted).
        let bases: Vec<f64> = ISA_BASE_H_M[1..7].iter().map(|h| R0_M * h / (R0_M - h)).collect();
        (0..ISA_CELLS)
            .map(|c| {
                let z0 = ISA_CELL_LO_M + c as f64 * ISA_CELL_M;
                let z1 = z0 + ISA_CELL_M;
                match bases.iter().find(|&&zb| zb > z0 && zb < z1) {
                    Some(&zb) => IsaCell {
                        split_m: zb,
                        below: isa_piece(isa_layer_at(0.5 * (z0 + zb)), z0, zb),
                        above: isa_piece(isa_layer_at(0.5 * (zb + z1)), zb, z1),
                    },
                    None => {
                        let piece = isa_piece(isa_layer_at(0.5 * (z0 + z1)), z0, z1);
                        IsaCell { split_m: f64::INFINITY, below: piece.clone(), above: piece }
                    }
                }
            })
            .collect::<Vec<_>>()
            .into_boxed_slice()
            .try_into()
            .unwrap_or_else(|_| unreachable!("ISA_CELLS cells were built"))
    })
}

/// A cell's polynomial at t by Estrin's scheme (Estrin 1960), (a₀ + a₁t) + t²(a₂ + a₃t) +
/// t⁴(a₄ + a₅t): the same terms as Horner's in half the chain of dependent operations.
#[inline]
fn estrin(a: &[f64; 6], t: f64) -> f64 {
    let t2 = t * t;
    (a[0] + a[1] * t) + t2 * ((a[2] + a[3] * t) + t2 * (a[4] + a[5] * t))
}

/// The piece holding geometric height `z` (m) and the place t in it.
#[inline]
fn isa_piece_at(z: f64) -> (&'static IsaPiece, f64) {
    let x = (z - ISA_CELL_LO_M) * (1.0 / ISA_CELL_M);
    // `as` saturates: below the first node (and NaN) it gives cell 0.
    let cell = &isa_cells()[(x as usize).min(ISA_CELLS - 1)];
    let piece = if z >= cell.split_m { &cell.above } else { &cell.below };
    (piece, (z - piece.z0_m) * piece.inv_width)
}

/// The pressure at geometric height `z` (m) from its interpolant (within the cells).
#[cfg(test)]
fn isa_pressure_pa(z: f64) -> f64 {
    let (piece, t) = isa_piece_at(z);
    estrin(&piece.pressure, t)
}

/// The US Standard Atmosphere 1976 at geometric height `z_m` above sea level, within range,
/// and the inverse of its speed of sound, s/m. With `FULL` false the temperature, the speed
/// of sound and the viscosity are NaN: they need the geopotential height's division, the layer
/// and a square root and a division more, which only the computed drag's Reynolds number reads
/// in flight.
#[inline(always)]
fn isa_1976_with<const FULL: bool>(z_m: f64) -> (Air, f64) {
    let (piece, t) = isa_piece_at(z_m);
    if !FULL {
        let air = Air {
            pressure_pa: estrin(&piece.pressure, t),
            density_kg_m3: estrin(&piece.density, t),
            temperature_k: f64::NAN,
            speed_of_sound_m_s: f64::NAN,
            dynamic_viscosity_pa_s: f64::NAN,
        };
        return (air, estrin(&piece.inv_sound, t));
    }
    // The temperatures, for the sample and the viscosity: geopotential height (US1976, eq. 18)
    // and the layer's T_M (US1976, eq. 23).
    let h = R0_M * z_m / (R0_M + z_m);
    let b = isa_layer(h);
    let t_m = ISA_BASE_T_K[b] + ISA_LAPSE_K_M[b] * (h - ISA_BASE_H_M[b]);
    // Above 80 km the molecular weight falls slightly (dissociation of O₂) and the kinetic
    // temperature is T_M · M/M₀ (US1976, eq. 21 and Table 8, interpolated linearly).
    let ratio = if z_m > 80_000.0 {
        let x = ((z_m - 80_000.0) / 500.0).min(12.0);
        let i = (x as usize).min(11);
        let t = x - i as f64;
        ISA_M_RATIO[i] + t * (ISA_M_RATIO[i + 1] - ISA_M_RATIO[i])
    } else {
        1.0
    };
    let t_k = t_m * ratio;
    let air = Air {
        pressure_pa: estrin(&piece.pressure, t),
        density_kg_m3: estrin(&piece.density, t),
        temperature_k: t_k,
        speed_of_sound_m_s: (GAMMA_AIR * R_AIR_J_KG_K * t_m).sqrt(),
        dynamic_viscosity_pa_s: sutherland_pa_s(t_k),
    };
    (air, estrin(&piece.inv_sound, t))
}

/// A table atmosphere: pressure and temperature against height above sea level, interpolated
/// linearly in temperature and log-linearly in pressure; density from the gas law.
#[derive(Clone, Debug, PartialEq)]
pub struct AtmosphereTable {
    h_m: Vec<f64>,
    ln_pressure: Vec<f64>,
    temperature_k: Vec<f64>,
}

/// Checks a table's heights: at least `min_len` finite, strictly increasing values.
fn check_heights(h_m: &[f64], min_len: usize) -> Result<(), AtmosphereError> {
    if h_m.len() < min_len {
        return Err(AtmosphereError::Invalid {
            field: "h_m",
            reason: format!("needs at least {min_len} heights, has {}", h_m.len()),
        });
    }
    for (i, &h) in h_m.iter().enumerate() {
        if !h.is_finite() {
            return Err(AtmosphereError::Invalid { field: "h_m", reason: format!("entry {i} is not a finite number") });
        }
        if i > 0 && h <= h_m[i - 1] {
            return Err(AtmosphereError::Invalid {
                field: "h_m",
                reason: format!("entry {i} ({h} m) does not increase on entry {}", i - 1),
            });
        }
    }
    Ok(())
}

/// Checks a column against the heights: the same length, finite, and positive if asked.
fn check_column(field: &'static str, v: &[f64], n: usize, positive: bool) -> Result<(), AtmosphereError> {
    if v.len() != n {
        return Err(AtmosphereError::Invalid {
            field,
            reason: format!("has {} entries, the heights have {n}", v.len()),
        });
    }
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(AtmosphereError::Invalid { field, reason: format!("entry {i} is not a finite number") });
        }
        if positive && x <= 0.0 {
            return Err(AtmosphereError::Invalid { field, reason: format!("entry {i} ({x}) must be positive") });
        }
    }
    Ok(())
}

/// The interval [i, i + 1] of increasing `xs` that holds `x` (xs[0] ≤ x ≤ xs[n−1], n ≥ 2) and
/// the fraction along it: the binary search's interval, from the cursor's hint when it holds
/// (`crate::cursor`).
#[inline]
fn bracket(xs: &[f64], x: f64, cursor: &Cursor) -> (usize, f64) {
    let i = crate::cursor::segment(xs, x, cursor);
    (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

impl AtmosphereTable {
    /// A table from increasing heights (m), pressures (Pa) and temperatures (K).
    pub fn new(h_m: Vec<f64>, pressure_pa: Vec<f64>, temperature_k: Vec<f64>) -> Result<Self, AtmosphereError> {
        check_heights(&h_m, 2)?;
        check_column("pressure_pa", &pressure_pa, h_m.len(), true)?;
        check_column("temperature_k", &temperature_k, h_m.len(), true)?;
        let ln_pressure = pressure_pa.iter().map(|p| p.ln()).collect();
        Ok(Self { h_m, ln_pressure, temperature_k })
    }
    /// The table's lowest and highest heights, m.
    pub fn range_m(&self) -> (f64, f64) {
        (self.h_m[0], self.h_m[self.h_m.len() - 1])
    }
    /// The air at `h_m`, the viscosity NaN unless `VISCOSITY` (`isa_1976_with`).
    #[inline(always)]
    fn air_with<const VISCOSITY: bool>(&self, h_m: f64, cursor: &Cursor) -> Result<Air, AtmosphereError> {
        let (lo_m, hi_m) = self.range_m();
        if !(h_m >= lo_m && h_m <= hi_m) {
            return Err(AtmosphereError::OutOfRange { h_m, lo_m, hi_m });
        }
        let (i, t) = bracket(&self.h_m, h_m, cursor);
        let temp = self.temperature_k[i] + t * (self.temperature_k[i + 1] - self.temperature_k[i]);
        // Log-linear pressure is exact for an isothermal layer (US1976, eq. 33b) and close for a
        // layer of constant lapse rate.
        let p = (self.ln_pressure[i] + t * (self.ln_pressure[i + 1] - self.ln_pressure[i])).exp();
        let mut air = air_from(p, temp, temp);
        if !VISCOSITY {
            air.dynamic_viscosity_pa_s = f64::NAN;
        }
        Ok(air)
    }
}

/// The atmosphere model.
#[derive(Clone, Debug, PartialEq)]
pub enum Atmosphere {
    /// US Standard Atmosphere 1976, −5 km to 86 km geometric height.
    Isa1976,
    /// A user table.
    Table(AtmosphereTable),
}

impl Atmosphere {
    /// The air at height `h_m` above sea level.
    #[inline]
    pub fn air(&self, h_m: f64) -> Result<Air, AtmosphereError> {
        self.air_and_inverse_sound_speed(h_m).map(|(air, _)| air)
    }

    /// The air at height `h_m` above sea level and the inverse of its speed of sound, s/m (the
    /// derivative's Mach number is the airspeed times it).
    #[inline(always)]
    pub fn air_and_inverse_sound_speed(&self, h_m: f64) -> Result<(Air, f64), AtmosphereError> {
        self.air_and_inverse_sound_speed_from(h_m, &Cursor::new())
    }

    /// `air_and_inverse_sound_speed` with a flight's cursor into a table atmosphere: the same
    /// values, the table's segment searched from the last one found (`crate::cursor`).
    #[inline(always)]
    pub fn air_and_inverse_sound_speed_from(&self, h_m: f64, cursor: &Cursor) -> Result<(Air, f64), AtmosphereError> {
        self.air_for_flight::<true>(h_m, cursor)
    }

    /// `air_and_inverse_sound_speed_from` as the flight's derivative reads it: the pressure, the
    /// density and 1/a always, the rest (the temperature and the speed of sound of the
    /// standard atmosphere, the viscosity) only with `VISCOSITY`, NaN otherwise (only the
    /// computed drag reads the viscosity). Where given, the values are the same bits.
    #[inline(always)]
    pub(crate) fn air_for_flight<const VISCOSITY: bool>(
        &self,
        h_m: f64,
        cursor: &Cursor,
    ) -> Result<(Air, f64), AtmosphereError> {
        match self {
            Atmosphere::Isa1976 => {
                if !(ISA_MIN_H_M..=ISA_MAX_H_M).contains(&h_m) {
                    return Err(AtmosphereError::OutOfRange { h_m, lo_m: ISA_MIN_H_M, hi_m: ISA_MAX_H_M });
                }
                Ok(isa_1976_with::<VISCOSITY>(h_m))
            }
            Atmosphere::Table(t) => t.air_with::<VISCOSITY>(h_m, cursor).map(|air| (air, 1.0 / air.speed_of_sound_m_s)),
        }
    }
}

/// The wind: the velocity of the air relative to the ground, in L's axes (east, north, up).
#[derive(Clone, Debug, PartialEq)]
pub enum Wind {
    /// The same wind at every height.
    Constant(Vec3<Launch>),
    /// Wind vectors against increasing heights above sea level, interpolated linearly and held
    /// constant beyond the ends.
    Table(WindTable),
}

/// A wind table (see [`Wind::Table`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WindTable {
    h_m: Vec<f64>,
    east_m_s: Vec<f64>,
    north_m_s: Vec<f64>,
}

impl WindTable {
    /// A table from increasing heights (m) and (east, north) wind components (m/s).
    pub fn new(h_m: Vec<f64>, east_m_s: Vec<f64>, north_m_s: Vec<f64>) -> Result<Self, AtmosphereError> {
        check_heights(&h_m, 1)?;
        check_column("east_m_s", &east_m_s, h_m.len(), false)?;
        check_column("north_m_s", &north_m_s, h_m.len(), false)?;
        Ok(Self { h_m, east_m_s, north_m_s })
    }
    fn at(&self, h_m: f64, cursor: &Cursor) -> Vec3<Launch> {
        let n = self.h_m.len();
        // Beyond the ends (and for a NaN height) the end value holds.
        if h_m.is_nan() || h_m <= self.h_m[0] || n == 1 {
            return Vec3::new(self.east_m_s[0], self.north_m_s[0], 0.0);
        }
        if h_m >= self.h_m[n - 1] {
            return Vec3::new(self.east_m_s[n - 1], self.north_m_s[n - 1], 0.0);
        }
        let (i, t) = bracket(&self.h_m, h_m, cursor);
        Vec3::new(
            self.east_m_s[i] + t * (self.east_m_s[i + 1] - self.east_m_s[i]),
            self.north_m_s[i] + t * (self.north_m_s[i + 1] - self.north_m_s[i]),
            0.0,
        )
    }
}

impl Wind {
    /// No wind.
    pub const CALM: Wind = Wind::Constant(Vec3::new(0.0, 0.0, 0.0));
    /// The wind at height `h_m` above sea level.
    pub fn at(&self, h_m: f64) -> Vec3<Launch> {
        self.at_from(h_m, &Cursor::new())
    }
    /// `at` with a flight's cursor into a wind table: the same wind, the table's segment
    /// searched from the last one found (`crate::cursor`).
    #[inline]
    pub fn at_from(&self, h_m: f64, cursor: &Cursor) -> Vec3<Launch> {
        match self {
            Wind::Constant(v) => *v,
            Wind::Table(t) => t.at(h_m, cursor),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn isa(h: f64) -> Air {
        Atmosphere::Isa1976.air(h).unwrap()
    }
    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// Sea level is the standard's defining state: 101325 Pa and 288.15 K exactly; 1.2250 kg/m³,
    /// 340.294 m/s and 1.7894e-5 Pa·s as US1976 Table I prints them (5 significant digits, so a
    /// half-unit in the last digit, 5e-5 relative, is the tolerance).
    /// The interpolants against the formulas they interpolate, on 2·10⁵ heights from −5 km to
    /// 86 km and at and around every layer base (where the cells split): the pressure within
    /// 4e-15 relative below 60 km and 7e-15 above. The interpolation error is ~6e-17 below
    /// 60 km (`isa_cells`) and ~1e-15 in the top layers, whose scale heights fall to 5.5 km;
    /// the rest is rounding, in the formula (a few units in the last place of an exponent up
    /// to 34 times a logarithm) and in the coefficients' differences: 2.3e-15 measured below
    /// 60 km, 4.6e-15 at 80–86 km. A wrong basis coefficient or chain-rule term would show as
    /// 1e-6 or more.
    #[test]
    fn analytic_pressure_interpolant_is_the_formula() {
        let (mut worst, mut worst_low, mut worst_rho, mut worst_ia): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
        let bases: Vec<f64> = ISA_BASE_H_M[1..7].iter().map(|h| R0_M * h / (R0_M - h)).collect();
        let near_bases = bases.iter().flat_map(|&zb| [zb.next_down(), zb, zb.next_up(), zb - 0.01, zb + 0.01]);
        for z in
            (0..200_000).map(|i| ISA_MIN_H_M + (ISA_MAX_H_M - ISA_MIN_H_M) * f64::from(i) / 199_999.0).chain(near_bases)
        {
            let h = R0_M * z / (R0_M + z);
            let (exact, t_m) = isa_barometric(isa_layer(h), h);
            let (piece, t) = isa_piece_at(z);
            let e = ((isa_pressure_pa(z) - exact) / exact).abs();
            if z < 60_000.0 {
                worst_low = worst_low.max(e);
            }
            worst = worst.max(e);
            let rho = exact / (R_AIR_J_KG_K * t_m);
            worst_rho = worst_rho.max(((estrin(&piece.density, t) - rho) / rho).abs());
            let ia = 1.0 / (GAMMA_AIR * R_AIR_J_KG_K * t_m).sqrt();
            worst_ia = worst_ia.max(((estrin(&piece.inv_sound, t) - ia) / ia).abs());
        }
        assert!(worst_low < 4e-15, "below 60 km: worst relative error {worst_low:e}");
        assert!(worst < 7e-15, "worst relative error {worst:e}");
        // The density: 4.3e-15 measured, by the same rounding; 1/a: 4.6e-16 (its polynomial's
        // higher terms are tiny, so little rounding); the same bounds argued as the pressure's.
        assert!(worst_rho < 7e-15, "density: worst relative error {worst_rho:e}");
        assert!(worst_ia < 1e-15, "1/a: worst relative error {worst_ia:e}");
    }

    #[test]
    fn analytic_isa_sea_level() {
        let a = isa(0.0);
        assert_eq!(a.pressure_pa, 101_325.0);
        assert_eq!(a.temperature_k, 288.15);
        assert!(rel(a.density_kg_m3, 1.2250) < 5e-5, "{}", a.density_kg_m3);
        assert!(rel(a.speed_of_sound_m_s, 340.294) < 5e-6, "{}", a.speed_of_sound_m_s);
        assert!(rel(a.dynamic_viscosity_pa_s, 1.7894e-5) < 5e-5, "{}", a.dynamic_viscosity_pa_s);
    }

    /// The base pressures carried in full precision agree with US1976 Table 4's printed values
    /// to their printed digits (half a unit of the last printed digit, relative), and the top
    /// temperature 186.946 K is the standard's.
    #[test]
    fn analytic_isa_base_values_match_the_standard() {
        let printed = [
            (22_632.06, 5e-7),
            (5_474.889, 2e-7),
            (868.0187, 1e-7),
            (110.9063, 5e-7),
            (66.93887, 1e-7),
            (3.956420, 2e-7),
        ];
        for (b, &(p, tol)) in printed.iter().enumerate() {
            assert!(rel(ISA_BASE_P_PA[b + 1], p) < tol, "layer {} base {} vs {}", b + 1, ISA_BASE_P_PA[b + 1], p);
        }
        // The recurrence of eqs. 33a/33b reproduces every base pressure and temperature from the
        // layer below it, to a few ulps.
        for b in 0..7 {
            let dh = ISA_BASE_H_M[b + 1] - ISA_BASE_H_M[b];
            let t = ISA_BASE_T_K[b] + ISA_LAPSE_K_M[b] * dh;
            assert!((t - ISA_BASE_T_K[b + 1]).abs() < 1e-9, "temperature at base {}", b + 1);
            let p = if ISA_LAPSE_K_M[b] == 0.0 {
                ISA_BASE_P_PA[b] * (-ISA_GMR_K_M * dh / ISA_BASE_T_K[b]).exp()
            } else {
                ISA_BASE_P_PA[b] * (ISA_BASE_T_K[b] / t).powf(ISA_GMR_K_M / ISA_LAPSE_K_M[b])
            };
            assert!(
                rel(p, ISA_BASE_P_PA[b + 1]) < 1e-14,
                "pressure at base {}: {p} vs {}",
                b + 1,
                ISA_BASE_P_PA[b + 1]
            );
        }
    }

    /// At the tropopause (11 km geopotential) and at 20 km geopotential the standard prints
    /// 22632.06 Pa, 216.65 K and 5474.889 Pa (US1976 Table 4). The geometric heights are from
    /// eq. 18 inverted, z = r₀H/(r₀ − H). Tolerance: the printed digits, as above.
    #[test]
    fn analytic_isa_tropopause_and_20_km() {
        let z = |h: f64| R0_M * h / (R0_M - h);
        let a = isa(z(11_000.0));
        assert!(rel(a.pressure_pa, 22_632.06) < 5e-7 && (a.temperature_k - 216.65).abs() < 1e-9);
        let a = isa(z(20_000.0));
        assert!(rel(a.pressure_pa, 5_474.889) < 2e-7 && (a.temperature_k - 216.65).abs() < 1e-9);
        // US1976 Table I at 10 km geometric: 2.6500e4 Pa, 223.252 K, 0.41351 kg/m³, 299.53 m/s,
        // each to half a unit of its last printed digit.
        let a = isa(10_000.0);
        assert!(rel(a.pressure_pa, 26_500.0) < 2e-5, "{}", a.pressure_pa);
        assert!((a.temperature_k - 223.252).abs() < 5e-4, "{}", a.temperature_k);
        assert!(rel(a.density_kg_m3, 0.41351) < 2e-5, "{}", a.density_kg_m3);
        assert!(rel(a.speed_of_sound_m_s, 299.53) < 2e-5, "{}", a.speed_of_sound_m_s);
    }

    /// Pressure, temperature and density are continuous at every layer boundary: just below and
    /// just above (±1 mm geopotential) differ by the gradient times 2 mm, at most about
    /// 12 Pa/m × 2e-3 m / 101325 Pa ≈ 2.4e-7 relative in the troposphere, so 1e-6 bounds it.
    #[test]
    fn analytic_isa_continuous_at_layer_boundaries() {
        let z = |h: f64| R0_M * h / (R0_M - h);
        for &hb in &ISA_BASE_H_M[1..7] {
            let lo = isa(z(hb - 1e-3));
            let hi = isa(z(hb + 1e-3));
            assert!(rel(lo.pressure_pa, hi.pressure_pa) < 1e-6, "pressure jumps at {hb}");
            assert!(rel(lo.density_kg_m3, hi.density_kg_m3) < 1e-6, "density jumps at {hb}");
            assert!((lo.temperature_k - hi.temperature_k).abs() < 1e-5, "temperature jumps at {hb}");
        }
    }

    /// The gas law and the speed of sound hold at every height, and the standard's range is
    /// −5 km to 86 km: outside it the model refuses. At 86 km the standard prints 0.37338 Pa and
    /// 186.87 K kinetic (US1976 Table I), so M/M₀ is applied; tolerance half a unit of the
    /// printed 5th digit.
    #[test]
    fn analytic_isa_range_and_gas_law() {
        let mut h = -5_000.0;
        while h <= 86_000.0 {
            let a = isa(h);
            let t_m = a.pressure_pa / (R_AIR_J_KG_K * a.density_kg_m3);
            assert!(rel(a.speed_of_sound_m_s, (GAMMA_AIR * R_AIR_J_KG_K * t_m).sqrt()) < 1e-14); // half of 1.4e-14, below
                                                                                                 // Kinetic and molecular-scale temperatures agree below 80 km and differ by at most
                                                                                                 // 1 − 0.999579 above it (US1976 Table 8); 1.4e-14 allows the pressure's and the
                                                                                                 // density's interpolants (each within 7e-15, `analytic_pressure_interpolant_is_the_formula`).
            assert!(t_m >= a.temperature_k * (1.0 - 1.4e-14) && t_m / a.temperature_k < 1.000_43);
            h += 250.0;
        }
        let top = isa(86_000.0);
        assert!(rel(top.pressure_pa, 0.37338) < 2e-5, "{}", top.pressure_pa);
        assert!((top.temperature_k - 186.87).abs() < 5e-3, "{}", top.temperature_k);
        assert!(matches!(Atmosphere::Isa1976.air(86_000.1), Err(AtmosphereError::OutOfRange { .. })));
        assert!(matches!(Atmosphere::Isa1976.air(-5_000.1), Err(AtmosphereError::OutOfRange { .. })));
        assert!(matches!(Atmosphere::Isa1976.air(f64::NAN), Err(AtmosphereError::OutOfRange { .. })));
        // At −5 km the standard prints 1.7776e5 Pa, 1.9311 kg/m³ and 320.676 K (US1976
        // Table I); tolerance half a unit of the 5th digit.
        let low = isa(-5_000.0);
        assert!(rel(low.pressure_pa, 177_760.0) < 3e-5, "{}", low.pressure_pa);
        assert!(rel(low.density_kg_m3, 1.9311) < 3e-5, "{}", low.density_kg_m3);
        assert!((low.temperature_k - 320.676).abs() < 5e-4, "{}", low.temperature_k);
    }

    /// A table sampled from the ISA in an isothermal layer reproduces it exactly (log-linear
    /// pressure is the isothermal barometric law) and, in the troposphere at 1 km spacing, to the
    /// curvature of ln p between points: d²ln p/dh² = −(g₀M₀/R*)·L/T² ≈ 3.5e-9 m⁻² at 252 K,
    /// times (Δh)²/8 = 1.25e5 m² at mid-interval, 4.4e-4.
    #[test]
    fn analytic_table_interpolation() {
        let hs: Vec<f64> = (0..=30).map(|i| i as f64 * 1000.0).collect();
        let p: Vec<f64> = hs.iter().map(|&h| isa(h).pressure_pa).collect();
        let t: Vec<f64> = hs.iter().map(|&h| isa(h).temperature_k).collect();
        let tab = Atmosphere::Table(AtmosphereTable::new(hs.clone(), p, t).unwrap());
        // Table points are returned exactly (to the rounding of exp(ln p)).
        for &h in &hs {
            assert!(rel(tab.air(h).unwrap().pressure_pa, isa(h).pressure_pa) < 1e-14);
        }
        // Inside 11–20 km geopotential (about 11.02–20.06 km geometric) the layer is isothermal;
        // between geometric table points the only error is geometric vs geopotential spacing,
        // (Δz/r₀)·Δz ≈ 0.16 m over 1 km, ≈ 2.5e-5 relative.
        let mid = tab.air(15_500.0).unwrap();
        assert!(rel(mid.pressure_pa, isa(15_500.0).pressure_pa) < 3e-5);
        assert!((mid.temperature_k - 216.65).abs() < 1e-9);
        let tro = tab.air(5_500.0).unwrap();
        assert!(
            rel(tro.pressure_pa, isa(5_500.0).pressure_pa) < 4.5e-4,
            "{}",
            rel(tro.pressure_pa, isa(5_500.0).pressure_pa)
        );
        // Temperature is linear in the troposphere (linear in geopotential height, nearly so in
        // geometric: 0.0065 K/m × 0.16 m ≈ 1e-3 K).
        assert!((tro.temperature_k - isa(5_500.0).temperature_k).abs() < 2e-3);
        // Derived quantities follow the gas law.
        assert!(rel(tro.density_kg_m3, tro.pressure_pa / (R_AIR_J_KG_K * tro.temperature_k)) < 1e-15);
        // Outside the table: refused, with the table's range.
        assert_eq!(tab.air(30_000.5), Err(AtmosphereError::OutOfRange { h_m: 30_000.5, lo_m: 0.0, hi_m: 30_000.0 }));
        assert!(tab.air(-0.5).is_err());
    }

    /// Tables that are not increasing, of unequal length, or with non-positive values are
    /// refused with the field named.
    #[test]
    fn regress_invalid_tables_name_the_field() {
        let field = |r: Result<AtmosphereTable, AtmosphereError>| match r {
            Err(AtmosphereError::Invalid { field, .. }) => field,
            _ => "accepted",
        };
        assert_eq!(field(AtmosphereTable::new(vec![0.0, 0.0], vec![1.0, 1.0], vec![1.0, 1.0])), "h_m");
        assert_eq!(field(AtmosphereTable::new(vec![0.0], vec![1.0], vec![1.0])), "h_m");
        assert_eq!(field(AtmosphereTable::new(vec![0.0, 1.0], vec![1.0], vec![1.0, 1.0])), "pressure_pa");
        assert_eq!(field(AtmosphereTable::new(vec![0.0, 1.0], vec![1.0, 0.0], vec![1.0, 1.0])), "pressure_pa");
        assert_eq!(field(AtmosphereTable::new(vec![0.0, 1.0], vec![1.0, 1.0], vec![-1.0, 1.0])), "temperature_k");
        assert_eq!(field(AtmosphereTable::new(vec![0.0, f64::NAN], vec![1.0, 1.0], vec![1.0, 1.0])), "h_m");
        assert_eq!(field(AtmosphereTable::new(vec![0.0, 1.0], vec![1.0, 1.0], vec![1.0, 1.0])), "accepted");
        assert_eq!(field_w(WindTable::new(vec![], vec![], vec![])), "h_m");
        assert_eq!(field_w(WindTable::new(vec![0.0, 1.0], vec![1.0, 2.0], vec![1.0])), "north_m_s");
        assert_eq!(field_w(WindTable::new(vec![0.0, 1.0], vec![1.0, f64::INFINITY], vec![1.0, 2.0])), "east_m_s");
        assert_eq!(field_w(WindTable::new(vec![1.0, 0.0], vec![1.0, 2.0], vec![1.0, 2.0])), "h_m");
        let msg = AtmosphereTable::new(vec![0.0, 1.0], vec![1.0, -2.0], vec![1.0, 1.0]).unwrap_err().to_string();
        assert_eq!(msg, "pressure_pa: entry 1 (-2) must be positive");
    }
    fn field_w(r: Result<WindTable, AtmosphereError>) -> &'static str {
        match r {
            Err(AtmosphereError::Invalid { field, .. }) => field,
            _ => "accepted",
        }
    }

    /// A flight's cursor and the lean air of the derivative change no bit: along a climb and a
    /// fall through a table atmosphere and a wind table (and at every knot, a hair either side,
    /// beyond the wind's ends and at NaN), the air and wind from one shared cursor are those of
    /// fresh lookups, and `air_for_flight::<false>` gives the pressure, density and 1/a of the
    /// full air, in the table and in the standard atmosphere.
    #[test]
    fn regress_cursor_and_lean_air_are_the_fresh_lookup() {
        let hs: Vec<f64> = (0..=40).map(|i| 50.0 * f64::from(i) * f64::from(i)).collect();
        let p: Vec<f64> = hs.iter().map(|&h| isa(h).pressure_pa * (1.0 + 1e-3 * (h * 1e-3).sin())).collect();
        let t: Vec<f64> = hs.iter().map(|&h| isa(h).temperature_k + (h * 7e-4).cos()).collect();
        let table = Atmosphere::Table(AtmosphereTable::new(hs.clone(), p, t).unwrap());
        let east: Vec<f64> = hs.iter().map(|h| (h * 1e-3).sin() * 9.0).collect();
        let north: Vec<f64> = hs.iter().map(|h| (h * 3e-4).cos() * 4.0).collect();
        let wind = Wind::Table(WindTable::new(hs.clone(), east, north).unwrap());
        let top = hs[hs.len() - 1];
        let mut path: Vec<f64> = (0..4000).map(|i| top * f64::from(i) / 3999.0).collect();
        path.extend(path.clone().into_iter().rev());
        path.extend(hs.iter().flat_map(|&h| [h.next_down(), h, h.next_up()]));
        path.extend([-10.0, top + 10.0, f64::NAN, 3.0, top, 0.0]);
        let bits = |a: &Air| {
            [a.pressure_pa, a.density_kg_m3, a.temperature_k, a.speed_of_sound_m_s, a.dynamic_viscosity_pa_s]
                .map(f64::to_bits)
        };
        let (air_c, wind_c) = (Cursor::new(), Cursor::new());
        for &h in &path {
            let w = wind.at(h);
            assert_eq!(wind.at_from(h, &wind_c).v.map(f64::to_bits), w.v.map(f64::to_bits), "wind at {h}");
            for atm in [&table, &Atmosphere::Isa1976] {
                let fresh = atm.air_and_inverse_sound_speed(h);
                let (full, lean) = (atm.air_for_flight::<true>(h, &air_c), atm.air_for_flight::<false>(h, &air_c));
                match (fresh, full, lean) {
                    (Ok((a, ia)), Ok((b, ib)), Ok((c, ic))) => {
                        assert_eq!((bits(&a), ia.to_bits()), (bits(&b), ib.to_bits()), "air at {h}");
                        let lean = [c.pressure_pa, c.density_kg_m3, ic].map(f64::to_bits);
                        assert_eq!(lean, [a.pressure_pa, a.density_kg_m3, ia].map(f64::to_bits), "lean air at {h}");
                    }
                    (Err(a), Err(b), Err(c)) => {
                        // Compared as text: a NaN height is not equal to itself.
                        assert!(a.to_string() == b.to_string() && b.to_string() == c.to_string(), "refusal at {h}")
                    }
                    other => panic!("at {h}: {other:?}"),
                }
            }
        }
    }

    /// The wind table interpolates linearly between points (exact for linear data, to rounding)
    /// and holds its end values beyond them; a constant wind is the same everywhere.
    #[test]
    fn analytic_wind_table() {
        let w = Wind::Table(
            WindTable::new(vec![100.0, 1100.0, 3100.0], vec![0.0, 10.0, -10.0], vec![5.0, 5.0, 1.0]).unwrap(),
        );
        let v = w.at(600.0);
        assert!((v.x() - 5.0).abs() < 1e-12 && (v.y() - 5.0).abs() < 1e-12 && v.z() == 0.0);
        let v = w.at(2100.0);
        assert!(v.x().abs() < 1e-12 && (v.y() - 3.0).abs() < 1e-12);
        assert_eq!(w.at(1100.0), Vec3::new(10.0, 5.0, 0.0));
        assert_eq!(w.at(-50.0), Vec3::new(0.0, 5.0, 0.0));
        assert_eq!(w.at(1e6), Vec3::new(-10.0, 1.0, 0.0));
        assert_eq!(w.at(f64::NAN), Vec3::new(0.0, 5.0, 0.0));
        let one = Wind::Table(WindTable::new(vec![0.0], vec![3.0], vec![4.0]).unwrap());
        assert_eq!(one.at(123.0), Vec3::new(3.0, 4.0, 0.0));
        assert_eq!(Wind::CALM.at(500.0), Vec3::zeros());
        assert_eq!(Wind::Constant(Vec3::new(5.0, 0.0, 0.0)).at(9e3), Vec3::new(5.0, 0.0, 0.0));
    }
}
