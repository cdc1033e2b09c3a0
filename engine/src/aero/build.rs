//! The computed aerodynamics of a list of components, precomputed once a flight: every
//! component's normal-force coefficient and station, the roll coefficients and the drag's Mach
//! terms sampled on one Mach grid to Mach 5, with the skin friction's Reynolds number left to
//! the flight (docs/aerodynamics.md; ADRs 0021 and 0025–0028).
//!
//! The buildup follows Barrowman 1967 and Niskanen 2013 (OpenRocket's technical
//! documentation): Barrowman's components with Galejs's body lift; fins by Diederich's
//! correlation with compressibility, a transonic join and supersonic strip theory; skin friction
//! turbulent (or laminar for a perfect finish), roughness-limited per component, corrected for
//! compressibility, the body's fineness and the fins' thickness; nose and shoulder pressure drag
//! from Hoerner's and Stoney's data; boattails, forward-facing steps and bases; fin edges; launch
//! lugs and rail buttons.

use super::body::{boattail_cd, slope_and_cp, NosePressure, Profile, BODY_LIFT_K};
use super::coefficients::{
    base_cd, beta, cylinder_crossflow_cd, perfect_finish_cf, roughness_compressibility, roughness_limited_cf,
    stagnation_cd, turbulent_cf, turbulent_compressibility,
};
use super::fins::{
    fin_count_interference, fin_pressure_cd, fin_roll, fin_wetted_area_m2, roll_position_matrix, FinAero, TubeFinAero,
};
use super::table::{lerp, At};
use super::{Aerodynamics, Drag, Flow, Lift, LiftKind, MachColumns, MachGrid};
use crate::rocket::{Component, Placed};
use core::f64::consts::PI;

/// What the computed model takes besides the components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildOptions {
    /// Reference diameter, m.
    pub reference_diameter_m: f64,
    /// Body lift in the normal force (Galejs 1999); RocketPy has none.
    pub body_lift: bool,
    /// OpenRocket's perfect finish: a laminar layer to Re 5.39·10⁵, roughness from Re 10⁶.
    pub perfect_finish: bool,
    /// A multiplier on the drag.
    pub drag_factor: f64,
    /// A multiplier on the normal force.
    pub normal_force_factor: f64,
}

impl BuildOptions {
    /// The defaults on a reference diameter: body lift, fully turbulent, no factors.
    pub fn new(reference_diameter_m: f64) -> Self {
        Self {
            reference_diameter_m,
            body_lift: true,
            perfect_finish: false,
            drag_factor: 1.0,
            normal_force_factor: 1.0,
        }
    }
    fn area(&self) -> f64 {
        PI * 0.25 * self.reference_diameter_m * self.reference_diameter_m
    }
}

/// The kinematic viscosity of ISA sea-level air, m²/s (US Standard Atmosphere 1976: μ =
/// 1.7894·10⁻⁵ Pa·s, ρ = 1.2250 kg/m³), and its speed of sound, m/s: the Reynolds numbers of the
/// small Reynolds-dependent terms (lugs' bores, buttons' boundary layer) are taken there.
const SEA_LEVEL_NU_M2_S: f64 = 1.7894e-5 / 1.2250;
const SEA_LEVEL_SOUND_M_S: f64 = 340.294;

/// The Mach grid of the computed model: every 0.01 to Mach 2 (the joins at 0.9, 1, 1.1 and 1.5
/// are on it), every 0.02 to 3, every 0.05 to 5.
pub fn mach_grid() -> Vec<f64> {
    let mut g: Vec<f64> = (0..=200).map(|i| f64::from(i) / 100.0).collect();
    g.extend((101..=150).map(|i| f64::from(i) / 50.0));
    g.extend((61..=100).map(|i| f64::from(i) / 20.0));
    g
}

/// [`mach_grid`] indexed once for the process: every computed drag and lift is sampled on this
/// one grid, so that a flight locates its Mach number once for both
/// ([`MachColumns::same_grid`]).
fn computed_grid() -> &'static MachGrid {
    static GRID: std::sync::LazyLock<MachGrid> =
        std::sync::LazyLock::new(|| MachGrid::new("mach", mach_grid()).expect("an increasing, finite grid"));
    &GRID
}

/// The inputs the computed model reads, written out exactly: the options and each shape at its
/// index (the surfaces' names carry it), point masses left out. `{:?}` prints every f64 as its
/// shortest round-trip form (−0.0 included), so equal keys mean the same bits in.
fn shape_key(components: &[Placed], opts: &BuildOptions) -> String {
    use core::fmt::Write;
    let mut key = format!("{opts:?}");
    for (i, p) in components.iter().enumerate() {
        if !matches!(p.component, Component::PointMass(_)) {
            let _ = write!(key, "|{i}:{p:?}");
        }
    }
    key
}

/// Each thread's last computed drag and lift with its key. A sweep rebuilds the same airframe
/// for every run with only masses, motor, wind or launch perturbed, and the buildup's sampling
/// on the Mach grid was a quarter of such a run (docs/perf.md); the model is a pure function of
/// the key, so a hit gives the same bits as a build. One entry a thread bounds the memory.
type Memo<T> = std::cell::RefCell<Option<(String, T)>>;
thread_local! {
    static DRAG_MEMO: Memo<DragBuildup> = const { std::cell::RefCell::new(None) };
    static LIFT_MEMO: Memo<Lift> = const { std::cell::RefCell::new(None) };
}

fn memoized<T: Clone>(memo: &'static std::thread::LocalKey<Memo<T>>, key: &str, build: impl FnOnce() -> T) -> T {
    memo.with(|m| {
        if let Some((k, v)) = &*m.borrow() {
            if k == key {
                return v.clone();
            }
        }
        let v = build();
        *m.borrow_mut() = Some((key.to_owned(), v.clone()));
        v
    })
}

/// The computed drag and the computed normal force and roll of the components, as
/// [`DragBuildup::new`] and [`computed_lift`] give them, on one key written once: writing the
/// key is most of what a memo hit costs.
pub fn computed_drag_and_lift(components: &[Placed], opts: &BuildOptions) -> (DragBuildup, Lift) {
    let key = shape_key(components, opts);
    let drag = memoized(&DRAG_MEMO, &key, || DragBuildup::build(components, opts));
    (drag, memoized(&LIFT_MEMO, &key, || lift_of(components, opts)))
}

/// The model of a list of components: computed drag, normal force and roll.
pub fn computed(components: &[Placed], opts: &BuildOptions) -> Aerodynamics {
    let (drag, lift) = computed_drag_and_lift(components, opts);
    Aerodynamics {
        reference_area_m2: opts.area(),
        reference_length_m: opts.reference_diameter_m,
        drag: Drag::Computed(Box::new(drag)),
        lift,
        max_mach: 5.0,
    }
}

/// The body components' indices in list order (the body from the nose aft).
fn body_chain(components: &[Placed]) -> Vec<usize> {
    components
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            matches!(p.component, Component::NoseCone(_) | Component::BodyTube(_) | Component::Transition(_))
        })
        .map(|(i, _)| i)
        .collect()
}

/// The number of fins whose root chords overlap this set's by more than 5 mm along the body,
/// its own included (Niskanen 2013, eq. 3.39's N_tot); a root under 7 mm counts its own only
/// (as OpenRocket counts them).
fn parallel_fins(components: &[Placed], i: usize) -> u32 {
    let extent = |p: &Placed| match &p.component {
        Component::FinSet(f) => {
            let (a, b) = f.planform.axial_extent_m();
            let _ = (a, b);
            Some((p.station_m, p.station_m + f.planform.root_chord_m(), f.count))
        }
        _ => None,
    };
    let Some((lead, trail, own)) = extent(&components[i]) else { return 0 };
    if trail - lead < 0.007 {
        return own;
    }
    components
        .iter()
        .filter_map(extent)
        .filter(|&(l, t, _)| l < trail - 0.005 && t > lead + 0.005)
        .map(|(_, _, n)| n)
        .sum()
}

/// The normal force and roll of the components, sampled on [`mach_grid`] (the thread's last
/// one when the shapes and options are the same).
pub fn computed_lift(components: &[Placed], opts: &BuildOptions) -> Lift {
    memoized(&LIFT_MEMO, &shape_key(components, opts), || lift_of(components, opts))
}

fn lift_of(components: &[Placed], opts: &BuildOptions) -> Lift {
    let a_ref = opts.area();
    let d_ref = opts.reference_diameter_m;
    let k = opts.normal_force_factor;
    // Each surface: kind, name and its (coefficient, station) at a Mach number.
    type Column<'a> = Box<dyn Fn(f64) -> (f64, f64) + 'a>;
    let mut surfaces: Vec<(LiftKind, String, Column)> = Vec::new();
    let mut rolls: Vec<Column> = Vec::new();
    for (i, p) in components.iter().enumerate() {
        let s = p.station_m;
        let name = |what: &str| format!("{what} (components[{i}])");
        match &p.component {
            c @ (Component::NoseCone(_) | Component::BodyTube(_) | Component::Transition(_)) => {
                if let Some((cna, cp)) = slope_and_cp(c, a_ref) {
                    // Slender-body theory's slope holds at every Mach number (Barrowman 1967).
                    surfaces.push((LiftKind::Slope, name("body"), Box::new(move |_| (k * cna, s + cp))));
                }
                if opts.body_lift {
                    let (area, centre) = Profile::of(c).expect("a body component").planform();
                    let kb = k * BODY_LIFT_K * area / a_ref;
                    surfaces.push((LiftKind::BodyLift, name("body lift"), Box::new(move |_| (kb, s + centre))));
                }
            }
            Component::FinSet(f) => {
                let fa = FinAero::new(f);
                let r = f.body_radius_m;
                let k_tb = 1.0 + r / (fa.planform.span_m + r);
                let n_factor = f64::from(f.count) / 2.0 * fin_count_interference(parallel_fins(components, i));
                let kind = roll_position_matrix(f.count, f.roll_rad).map_or(LiftKind::Slope, LiftKind::Directional);
                let fa2 = fa.clone();
                surfaces.push((
                    kind,
                    name("fin set"),
                    Box::new(move |m| (k * k_tb * n_factor * fa.cn_alpha_1(a_ref, m), s + fa.cp_from_root_le_m(m))),
                ));
                let f = f.clone();
                rolls.push(Box::new(move |m| fin_roll(&f, &fa2, a_ref, d_ref, m)));
            }
            Component::TubeFinSet(t) => {
                let ta = TubeFinAero::new(t);
                let n = f64::from(t.count);
                let cna = ta.cna_area_m2 / a_ref;
                surfaces.push((
                    LiftKind::Slope,
                    name("tube fins"),
                    Box::new(move |_| (k * n * cna, s + 0.25 * t_len(t))),
                ));
                // Each tube's lift at its local incidence p ρ/V, at ρ from the axis:
                // C_lp = −2 n C_Nα ρ²/d² (strip theory on the tube as one strip).
                let arm = ta.arm_m;
                rolls.push(Box::new(move |_| (0.0, -2.0 * n * cna * arm * arm / (d_ref * d_ref))));
            }
            _ => {}
        }
    }
    let kinds = surfaces.iter().map(|s| s.0).collect();
    let names = surfaces.iter().map(|s| s.1.clone()).collect();
    let roll = !rolls.is_empty();
    Lift::sampled(computed_grid(), kinds, names, roll, |m| {
        let mut row: Vec<f64> = surfaces
            .iter()
            .flat_map(|s| {
                let (c, x) = (s.2)(m);
                [c, x]
            })
            .collect();
        if roll {
            let (l0, lp) = rolls.iter().fold((0.0, 0.0), |(a, b), r| {
                let (x, y) = r(m);
                (a + x, b + y)
            });
            row.extend([l0, lp]);
        }
        row
    })
}

fn t_len(t: &crate::rocket::TubeFinSet) -> f64 {
    t.length_m
}

/// The drag coefficient split as OpenRocket reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DragSplit {
    /// Skin friction.
    pub friction: f64,
    /// Pressure: noses, shoulders, boattails, steps, fin edges, lugs, buttons and overrides.
    pub pressure: f64,
    /// Bases.
    pub base: f64,
}

impl DragSplit {
    /// The sum.
    #[inline]
    pub fn total(&self) -> f64 {
        self.friction + self.pressure + self.base
    }
}

/// Column of the drag table: pressure, bases, base drag per unit area on A_ref, the turbulent
/// compressibility factor, then each roughness group's roughness-limited coefficient.
const PRESSURE: usize = 0;
const BASE: usize = 1;
const BASE_PER_AREA: usize = 2;
const TURBULENT: usize = 3;
const GROUPS: usize = 4;

/// The drag buildup, precomputed against Mach.
#[derive(Clone, Debug, PartialEq)]
pub struct DragBuildup {
    columns: MachColumns,
    /// Each roughness group's wetted area (fineness and thickness corrections in) over A_ref.
    wet: Vec<f64>,
    /// The rocket's length for the Reynolds number and the roughness, m.
    pub length_m: f64,
    /// The aft base's area, m²: the part burning motors' exits take off under power.
    aft_base_area_m2: f64,
    perfect_finish: bool,
    factor: f64,
}

impl DragBuildup {
    /// The buildup of the components (the thread's last one when the shapes and options are
    /// the same).
    pub fn new(components: &[Placed], opts: &BuildOptions) -> Self {
        memoized(&DRAG_MEMO, &shape_key(components, opts), || Self::build(components, opts))
    }

    fn build(components: &[Placed], opts: &BuildOptions) -> Self {
        let a_ref = opts.area();
        let chain = body_chain(components);
        // The aerodynamic length: from the foremost to the aftmost aerodynamic part.
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in components {
            let span = match &p.component {
                Component::NoseCone(n) => Some((0.0, n.length_m)),
                Component::BodyTube(t) => Some((0.0, t.length_m)),
                Component::Transition(t) => Some((0.0, t.length_m)),
                Component::FinSet(f) => Some(f.planform.axial_extent_m()),
                Component::TubeFinSet(t) => Some((0.0, t.length_m)),
                _ => None,
            };
            if let Some((a, b)) = span {
                lo = lo.min(p.station_m + a);
                hi = hi.max(p.station_m + b);
            }
        }
        let length = (hi - lo).max(1e-3);

        // The body's fineness for the friction correction 1 + 1/(2 f_B), f_B its length over
        // its largest diameter (Niskanen 2013, eq. 3.80), over the parts not overridden.
        let (mut b_lo, mut b_hi, mut b_r) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for &i in &chain {
            let p = &components[i];
            if surface_of(&p.component).cd_override.is_some() {
                continue;
            }
            let prof = Profile::of(&p.component).expect("a body component");
            b_lo = b_lo.min(p.station_m);
            b_hi = b_hi.max(p.station_m + prof.length_m);
            b_r = b_r.max(prof.fore_radius_m.max(prof.aft_radius_m));
        }
        let fineness = if b_r > 0.0 { (b_hi - b_lo) / (2.0 * b_r) } else { f64::INFINITY };
        let body_correction = 1.0 + 1.0 / (2.0 * fineness);

        // Wetted areas by roughness, and the Mach terms as functions.
        let mut groups: Vec<(f64, f64)> = Vec::new(); // (roughness, wetted/A_ref)
        let mut add_wet = |roughness: f64, area: f64| match groups.iter_mut().find(|g| g.0 == roughness) {
            Some(g) => g.1 += area / a_ref,
            None => groups.push((roughness, area / a_ref)),
        };
        type Term<'a> = Box<dyn Fn(f64) -> f64 + 'a>;
        let mut pressure: Vec<Term> = Vec::new();
        let mut base: Vec<Term> = Vec::new();
        let mut overrides = 0.0;
        let mut aft_base_area = 0.0;
        for (ci, &i) in chain.iter().enumerate() {
            let p = &components[i];
            let surf = surface_of(&p.component);
            if let Some(cd) = surf.cd_override {
                overrides += cd;
                continue;
            }
            let prof = Profile::of(&p.component).expect("a body component");
            add_wet(surf.roughness_m, body_correction * prof.wetted_area_m2());
            let (r0, r1, l) = (prof.fore_radius_m, prof.aft_radius_m, prof.length_m);
            let frontal = PI * (r1 * r1 - r0 * r0).abs() / a_ref;
            if r0 != r1 {
                if l < 0.001 {
                    let grow = r1 > r0;
                    pressure.push(Box::new(move |m| if grow { stagnation_cd(m) } else { base_cd(m) } * frontal));
                } else if r1 < r0 {
                    let gamma = l / (2.0 * (r0 - r1));
                    pressure.push(Box::new(move |m| boattail_cd(m, gamma) * frontal));
                } else {
                    let shape = match &p.component {
                        Component::NoseCone(n) => n.shape,
                        Component::Transition(t) => t.shape,
                        _ => unreachable!("a tube's radii are equal"),
                    };
                    let np = NosePressure::new(shape, l / (2.0 * (r1 - r0)), prof.joint_sine());
                    pressure.push(Box::new(move |m| np.at(m) * frontal));
                }
            }
            // A forward-facing step from the previous body's aft radius, and a base onto the
            // next body's fore radius (the last one's onto nothing): Niskanen 2013, sections
            // 3.4.2 and 3.4.5.
            let prev =
                if ci == 0 { 0.0 } else { Profile::of(&components[chain[ci - 1]].component).unwrap().aft_radius_m };
            let fore = if l == 0.0 { r0.max(r1) } else { r0 };
            if prev < fore {
                let step = PI * (fore * fore - prev * prev) / a_ref;
                pressure.push(Box::new(move |m| stagnation_cd(m) * step));
            }
            let last = ci + 1 == chain.len();
            let next =
                if last { 0.0 } else { Profile::of(&components[chain[ci + 1]].component).unwrap().fore_radius_m };
            if next < r1 {
                let area = PI * (r1 * r1 - next * next);
                if last {
                    aft_base_area = area;
                }
                let a = area / a_ref;
                base.push(Box::new(move |m| base_cd(m) * a));
            }
        }
        for p in components {
            let surf = match &p.component {
                Component::FinSet(_)
                | Component::TubeFinSet(_)
                | Component::LaunchLug(_)
                | Component::RailButton(_) => surface_of(&p.component),
                _ => continue,
            };
            if let Some(cd) = surf.cd_override {
                overrides += cd;
                continue;
            }
            match &p.component {
                Component::FinSet(f) => {
                    let fa = FinAero::new(f);
                    add_wet(surf.roughness_m, fin_wetted_area_m2(f, &fa));
                    let f = f.clone();
                    pressure.push(Box::new(move |m| fin_pressure_cd(&f, &fa, a_ref, m)));
                }
                Component::TubeFinSet(t) => {
                    let ta = TubeFinAero::new(t);
                    add_wet(surf.roughness_m, ta.wetted_area_m2);
                    let (inner_d, len, rough) = (2.0 * t.inner_radius_m, t.length_m, surf.roughness_m);
                    let bores = f64::from(t.count) * PI * t.inner_radius_m.powi(2) / a_ref;
                    let (wall, interstice) = (ta.wall_area_m2 / a_ref, ta.interstice_area_m2 / a_ref);
                    pressure.push(Box::new(move |m| {
                        bore_cd(m, inner_d, len, rough) * bores
                            + 0.7 * (stagnation_cd(m) + base_cd(m)) * wall
                            + (stagnation_cd(m) + base_cd(m)) * interstice
                    }));
                }
                Component::LaunchLug(lug) => {
                    // A lug adds too little wetted area to count (Niskanen 2013, section 3.4.3);
                    // its bore's friction and its walls' pressure count (OpenRocket's lugs).
                    let (inner_d, len, rough) = (lug.inner_diameter_m, lug.length_m, surf.roughness_m);
                    let bore = PI * 0.25 * inner_d * inner_d / a_ref;
                    let wall = PI * 0.25 * (lug.outer_diameter_m.powi(2) - inner_d * inner_d) / a_ref;
                    pressure.push(Box::new(move |m| {
                        bore_cd(m, inner_d, len, rough) * bore + 0.7 * (stagnation_cd(m) + base_cd(m)) * wall
                    }));
                }
                Component::RailButton(b) => {
                    let b = *b;
                    let x = p.station_m + 0.5 * b.outer_diameter_m;
                    pressure.push(Box::new(move |m| rail_button_cd(&b, x, m) / a_ref));
                }
                _ => {}
            }
        }
        let wet: Vec<f64> = groups.iter().map(|g| g.1).collect();
        let rough: Vec<f64> = groups.iter().map(|g| roughness_limited_cf(g.0, length)).collect();
        let columns = MachColumns::sample_on(computed_grid(), GROUPS + wet.len(), |m| {
            let mut row = vec![
                overrides + pressure.iter().map(|f| f(m)).sum::<f64>(),
                base.iter().map(|f| f(m)).sum::<f64>(),
                base_cd(m) / a_ref,
                turbulent_compressibility(m),
            ];
            row.extend(rough.iter().map(|r| r * roughness_compressibility(m)));
            row
        });
        Self {
            columns,
            wet,
            length_m: length,
            aft_base_area_m2: aft_base_area,
            perfect_finish: opts.perfect_finish,
            factor: opts.drag_factor,
        }
    }

    /// The drag coefficient's parts at Mach `mach` and Reynolds number `re` (on the rocket's
    /// length), with `exit_area_m2` of burning nozzles taken off the aft base (the power-on
    /// base drag; Niskanen 2013, section 3.4.5 leaves the base whole, as OpenRocket 23.09 does).
    #[inline]
    pub fn cd(&self, mach: f64, re: f64, exit_area_m2: f64) -> DragSplit {
        self.cd_at(self.locate(mach), mach, re, exit_area_m2)
    }

    /// Where Mach `mach` falls in the drag's table.
    #[inline(always)]
    pub fn locate(&self, mach: f64) -> At {
        self.columns.locate(mach)
    }

    /// Whether `columns` are on the drag table's grid, so that its [`DragBuildup::locate`]
    /// serves them too.
    #[inline(always)]
    pub fn on_grid_of(&self, columns: &MachColumns) -> bool {
        self.columns.same_grid(columns)
    }

    /// The Reynolds number of a flow on the rocket's length, ρ V L/μ.
    #[inline(always)]
    pub fn reynolds(&self, flow: &Flow) -> f64 {
        flow.rho_kg_m3 * flow.speed_m_s * self.length_m / flow.viscosity_pa_s
    }

    /// [`DragBuildup::cd`] at Mach `mach`, located in the drag's table at `at`. Inlined into
    /// the loads, which call it at every evaluation: a call there cost the saving of every
    /// register and the split's return through memory.
    #[inline(always)]
    pub fn cd_at(&self, at: At, mach: f64, re: f64, exit_area_m2: f64) -> DragSplit {
        let row = self.columns.row(at);
        let (fixed, groups) = row.pairs.split_at(GROUPS);
        let get = |c: usize| lerp(fixed[c], row.dm);
        let friction = if self.perfect_finish {
            self.perfect_finish_friction(groups, row.dm, mach, re)
        } else {
            let cf = turbulent_cf(re) * get(TURBULENT);
            self.wet.iter().zip(groups).map(|(w, &r)| w * cf.max(lerp(r, row.dm))).sum::<f64>()
        };
        let base = get(BASE) - get(BASE_PER_AREA) * exit_area_m2.min(self.aft_base_area_m2);
        DragSplit { friction: self.factor * friction, pressure: self.factor * get(PRESSURE), base: self.factor * base }
    }

    /// The perfect finish's skin friction (OpenRocket's option, few flights): out of line, so
    /// that the turbulent flights' inlined drag stays small.
    #[inline(never)]
    fn perfect_finish_friction(&self, groups: &[[f64; 2]], dm: f64, mach: f64, re: f64) -> f64 {
        let cf = perfect_finish_cf(re, mach);
        self.wet
            .iter()
            .zip(groups)
            .map(|(w, &r)| {
                let r = lerp(r, dm);
                w * if re > 1e6 && r > cf { r } else { cf }
            })
            .sum::<f64>()
    }
}

/// A component's surface (the body kinds, fins and guides; point masses have none).
fn surface_of(c: &Component) -> crate::rocket::Surface {
    match c {
        Component::NoseCone(n) => n.surface,
        Component::BodyTube(t) => t.surface,
        Component::Transition(t) => t.surface,
        Component::FinSet(f) => f.surface,
        Component::TubeFinSet(t) => t.surface,
        Component::RailButton(b) => b.surface,
        Component::LaunchLug(l) => l.surface,
        Component::PointMass(_) => crate::rocket::Surface::default(),
    }
}

/// The drag of a bore of diameter `d` and length `l` open to the flow, on its own area: the
/// Darcy friction factor f (Swamee & Jain 1976's explicit Colebrook, at the bore's Reynolds
/// number at sea level), divided by β when supersonic, gives f l/d (the pressure drop over
/// the bore's dynamic pressure; OpenRocket's tubes).
fn bore_cd(mach: f64, d: f64, l: f64, roughness_m: f64) -> f64 {
    if d <= 0.0 || mach <= 0.0 {
        return 0.0;
    }
    let re = mach * SEA_LEVEL_SOUND_M_S * d / SEA_LEVEL_NU_M2_S;
    let lg = (roughness_m / (3.7 * d) + 5.74 / re.powf(0.9)).log10();
    let mut f = 0.25 / (lg * lg);
    if mach > 1.0 {
        f /= beta(mach);
    }
    f * l / d
}

/// A rail button's drag area C_D·S, m², at Mach `mach`: a cylinder in crossflow (Gowen &
/// Perkins 1953) over its side area less the notch, in the boundary layer's slower air: the
/// turbulent layer's thickness δ = 0.37 x/Re_x^0.2 at the button's station x (Schlichting 1979,
/// eq. 21.8; sea-level Reynolds number), the speed rising linearly through it, the button's mean
/// dynamic pressure that of its mean speed.
fn rail_button_cd(b: &crate::rocket::RailButton, x_m: f64, mach: f64) -> f64 {
    if mach <= 0.0 || b.height_m <= 0.0 {
        return 0.0;
    }
    let h = b.height_m;
    let notch = (b.outer_diameter_m - b.inner_diameter_m) * (h - b.base_height_m - b.flange_height_m);
    let area = h * b.outer_diameter_m - notch;
    let re_x = mach * SEA_LEVEL_SOUND_M_S * x_m.max(1e-3) / SEA_LEVEL_NU_M2_S;
    let delta = 0.37 * x_m.max(1e-3) / re_x.powf(0.2);
    let local = if h > delta { (h - 0.5 * delta) / h * mach } else { 0.5 * h / delta * mach };
    cylinder_crossflow_cd(local) * (local / mach).powi(2) * area
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rocket::{BodyTube, FinSet, NoseCone, NoseShape, PartMass, PointMass, Surface};

    fn mass(kg: f64) -> PartMass {
        PartMass::Given { mass_kg: kg, cg_from_fore_m: None }
    }

    /// A nose, a tube, a point mass of `payload_kg` and four fins of `span_m`.
    fn rocket(span_m: f64, payload_kg: f64) -> Vec<Placed> {
        let r = 0.05;
        let fins = FinSet::trapezoidal(4, 0.2, 0.1, span_m, 0.1, 0.004, 0.0, r, None, mass(0.1));
        let surface = Surface::default();
        vec![
            Placed {
                station_m: 0.0,
                component: Component::NoseCone(NoseCone {
                    shape: NoseShape::Ogive,
                    length_m: 0.4,
                    base_radius_m: r,
                    surface,
                    mass: mass(0.3),
                }),
            },
            Placed {
                station_m: 0.4,
                component: Component::BodyTube(BodyTube { length_m: 1.6, radius_m: r, surface, mass: mass(1.0) }),
            },
            Placed { station_m: 0.9, component: Component::PointMass(PointMass { mass_kg: payload_kg }) },
            Placed { station_m: 1.8, component: Component::FinSet(fins) },
        ]
    }

    /// The thread's memo hands back a model only for the same shapes: after another rocket's
    /// build, the first rocket's drag and lift are a fresh build's to the bit (their `{:?}`,
    /// every f64 in shortest round-trip form), and a different point mass (the sweep's payload
    /// perturbation) leaves them as they are, since nothing aerodynamic reads it.
    #[test]
    fn regress_memoized_build_is_the_fresh_build() {
        let opts = BuildOptions::new(0.1);
        let (a, b) = (rocket(0.1, 1.0), rocket(0.12, 1.0));
        let fresh = (format!("{:?}", DragBuildup::build(&a, &opts)), format!("{:?}", lift_of(&a, &opts)));
        for c in [&a, &b, &a, &rocket(0.1, 1.7)] {
            let got = (format!("{:?}", DragBuildup::new(c, &opts)), format!("{:?}", computed_lift(c, &opts)));
            let want = (format!("{:?}", DragBuildup::build(c, &opts)), format!("{:?}", lift_of(c, &opts)));
            assert_eq!(got, want);
            assert_eq!(got == fresh, c[3] == a[3], "the fins decide, the point mass does not");
        }
        let other = BuildOptions { drag_factor: 1.1, ..opts };
        assert_ne!(DragBuildup::new(&a, &other), DragBuildup::build(&a, &opts));
    }

    /// The key tells a signed zero from zero (`==` does not), so a memo hit never changes a bit.
    #[test]
    fn regress_shape_key_is_exact() {
        let opts = BuildOptions::new(0.1);
        let (a, mut b) = (rocket(0.1, 1.0), rocket(0.1, 1.0));
        b[0].station_m = -0.0;
        assert_eq!(a, b);
        assert_ne!(shape_key(&a, &opts), shape_key(&b, &opts));
        assert_eq!(shape_key(&a, &opts), shape_key(&rocket(0.1, 2.0), &opts));
    }
}
