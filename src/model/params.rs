//! Per-vehicle parameters: one flat `#[repr(C)]` block per vehicle, shared by the CPU path and
//! (mirrored in WGSL) by the GPU path.
//!
//! Every field is the generic real `R` (counts and flags too, stored as small exact integers), so the
//! struct has no padding and the same layout serves `f32` (GPU) and `f64` (reference). The
//! user-facing fields are declared by the lines of the parameter tables
//! ([`crate::model::param_tables`], collected by `table_struct!`) and filled by the scenario
//! layer; [`Params::finalize`] fills the derived ones (static loads, preloads, roll-axis height,
//! rigid-body properties for the lifted phase), so nothing in the integrator recomputes them.
//!
//! Frames and signs follow ISO 8855: x forward, y left, z up, roll positive right side down.

use crate::model::param_tables::{
    all_tables, axle_table, body_table, curb_table, initial_table, maneuver_table, road_table,
    rollover_table, simulation_table, speed_table, suspension_table,
};
use crate::model::tire::TireCoeffs;
use crate::model::Real;

/// Largest number of axles a vehicle may have (the GPU struct is fixed-size).
pub const MAX_AXLES: usize = 8;
/// Number of entries in a piecewise-linear steering table.
pub const MAX_TABLE: usize = 16;
/// Number of body contact points of the free-body (airborne / followed rollover) model.
pub const N_BODY_POINTS: usize = 8;
/// Index of the first roof / roll-cage corner among the free-body points (`Params::finalize`:
/// the two wheel lines, the two sill corners, then the two roof corners).
pub const FIRST_ROOF_POINT: usize = 4;

/// Steering input kinds (`Params::maneuver_kind`).
pub mod maneuver_kind {
    pub const RAMP_HOLD: u32 = 0;
    pub const J_TURN: u32 = 1;
    pub const FISHHOOK: u32 = 2;
    pub const SINE_DWELL: u32 = 3;
    pub const TABLE: u32 = 4;
    pub const NONE: u32 = 5;
}

/// Spring kinds (`AxleParams::spring_kind`).
pub mod spring_kind {
    pub const LINEAR: u32 = 0;
    pub const GAS: u32 = 1;
}

/// Declares a `#[repr(C)]` struct shared with WGSL, generic over the real `R`, and from the same
/// field list [`WGSL_FIELDS`](Params::WGSL_FIELDS): every field's name and Rust type as written,
/// from which `backend::gpu::shader` writes the WGSL struct into the shader header
/// (`R` → `f32`, `[T; N]` → `array<T, N>`, `S<R>` → `S`), and `layout()`: every field's byte
/// offset and size in the `f32` struct, which the naga layout test compares with the WGSL.
macro_rules! shared_struct {
    ($(#[$m:meta])* pub struct $name:ident<$r:ident> {
        $( $(#[$fm:meta])* pub $f:ident : $t:ty, )*
    }) => {
        $(#[$m])*
        pub struct $name<$r> {
            $( $(#[$fm])* pub $f: $t, )*
        }

        impl<$r> $name<$r> {
            /// Every field: `(name, Rust type as written)`, in declaration order (the WGSL struct
            /// is generated from it).
            pub const WGSL_FIELDS: &'static [(&'static str, &'static str)] =
                &[$((stringify!($f), stringify!($t)),)*];
        }

        impl $name<f32> {
            /// Every field of the `f32` struct: `(name, byte offset, byte size)`.
            pub fn layout() -> Vec<(&'static str, usize, usize)> {
                let v = Self::default();
                vec![$((stringify!($f), std::mem::offset_of!(Self, $f), std::mem::size_of_val(&v.$f)),)*]
            }
        }
    };
}

/// Declares a [`shared_struct!`] whose fields are the words the parameter tables' lines write
/// (`model::param_tables`: every line with a `SLOT`, in the order of [`all_tables!`] and of the
/// lines) followed by the fields declared here by hand (the words no table line writes).
///
/// A tt-muncher: the entry asks `all_tables!` for the table list; for each table of this struct
/// it calls the table with itself as the callback (`@lines`), turns the lines into
/// `[SLOT] [line]` pairs and munches them one at a time (`@line`), skipping `none` and
/// appending a field with its doc ([`word_doc!`], the `#[word]` text, the line's doc); after
/// the last table it emits `shared_struct!` with the collected fields and the hand ones.
macro_rules! table_struct {
    ($(#[$m:meta])* pub struct $name:ident<$r:ident> { $($hand:tt)* }) => {
        all_tables! { table_struct [@tables $name $r [$(#[$m])* pub struct $name<$r>] [$($hand)*]] }
    };
    ([@tables $tag:ident $r:ident $decl:tt $hand:tt] $($t:ident $p:literal => $s:ident;)*) => {
        table_struct! { @next $tag $r [$($t $p $s)*] [] $decl $hand }
    };
    // The next table of this struct, or the struct.
    (@next $tag:ident $r:ident [] [$($acc:tt)*] [$($decl:tt)*] [$($hand:tt)*]) => {
        shared_struct! { $($decl)* { $($acc)* $($hand)* } }
    };
    (@next Params $r:ident [$t:ident $p:literal Params $($rest:tt)*] $acc:tt $decl:tt $hand:tt) => {
        $t! { table_struct [@lines Params $r $p [$($rest)*] $acc $decl $hand] }
    };
    (@next AxleParams $r:ident [$t:ident $p:literal AxleParams $($rest:tt)*] $acc:tt $decl:tt $hand:tt) => {
        $t! { table_struct [@lines AxleParams $r $p [$($rest)*] $acc $decl $hand] }
    };
    (@next $tag:ident $r:ident [$t:ident $p:literal $s:ident $($rest:tt)*] $acc:tt $decl:tt $hand:tt) => {
        table_struct! { @next $tag $r [$($rest)*] $acc $decl $hand }
    };
    // One table's lines, as `[SLOT] [line]` pairs.
    ([@lines $tag:ident $r:ident $p:literal $rest:tt $acc:tt $decl:tt $hand:tt]
     $( $(#[doc = $doc:literal])* $(#[word = $w:literal])* $name:ident : $ty:tt, $unit:literal,
        $rule:expr, $kind:ident $(($dflt:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        table_struct! { @line $tag $r $p $rest $acc $decl $hand
            $( [$slot $(* $a)?] [$name $unit $kind [$($doc)*] [$($w)*]] )*
        }
    };
    (@line $tag:ident $r:ident $p:literal $rest:tt $acc:tt $decl:tt $hand:tt) => {
        table_struct! { @next $tag $r $rest $acc $decl $hand }
    };
    (@line $tag:ident $r:ident $p:literal $rest:tt $acc:tt $decl:tt $hand:tt
     [none] $line:tt $($more:tt)*) => {
        table_struct! { @line $tag $r $p $rest $acc $decl $hand $($more)* }
    };
    (@line $tag:ident $r:ident $p:literal $rest:tt [$($acc:tt)*] $decl:tt $hand:tt
     [$slot:ident $(* $a:tt)?] [$name:ident $unit:literal $kind:ident [$($doc:literal)*] [$($w:literal)*]]
     $($more:tt)*) => {
        table_struct! { @line $tag $r $p $rest
            [$($acc)*
                #[doc = word_doc!($p, $name, $unit, $kind $(* $a)?)]
                $(#[doc = $w])*
                #[doc = ""]
                #[doc = " The file field:"]
                $(#[doc = $doc])*
                pub $slot: $r,
            ]
            $decl $hand $($more)*
        }
    };
}

/// The first line of a generated word's doc: the file field it comes from, the factor, the
/// unit of the word, and what the word holds when the field is absent.
macro_rules! word_doc {
    ($p:literal, $name:ident, $unit:literal, $kind:ident) => {
        concat!(
            " Word of `",
            $p,
            ".",
            stringify!($name),
            "`, ",
            $unit,
            kind_doc!($kind)
        )
    };
    ($p:literal, $name:ident, $unit:literal, $kind:ident * DEG) => {
        concat!(
            " Word of `",
            $p,
            ".",
            stringify!($name),
            "` × π/180 (",
            $unit,
            " in radians)",
            kind_doc!($kind)
        )
    };
    ($p:literal, $name:ident, $unit:literal, $kind:ident * $a:tt) => {
        concat!(
            " Word of `",
            $p,
            ".",
            stringify!($name),
            "` × ",
            stringify!($a),
            ", ",
            $unit,
            kind_doc!($kind)
        )
    };
}

/// What a generated word holds, by the line's kind.
macro_rules! kind_doc {
    (required) => {
        "."
    };
    (default) => {
        " (the default when absent)."
    };
    (derived) => {
        " (when absent, the default derived from other fields, by hand in `scenario`)."
    };
    (off) => {
        " (0 when absent: off)."
    };
    (by_hand) => {
        " (checked and written by hand in `scenario`)."
    };
    (by_kind) => {
        " (used, and its default, as the table's kind says)."
    };
}

table_struct! {
/// One axle: geometry, unsprung body, tires and the lumped suspension of each side.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct AxleParams<R> {
    // The words of the table lines (`model::param_tables`) come first, generated; then the words
    // no table line writes.
    /// Spring law: 0 linear, 1 hydro-pneumatic gas spring.
    pub spring_kind: R,
    // ---- derived by `Params::finalize` ----
    /// Static vertical load of the tires of the left side (all tires of that side), N.
    pub static_tire_load_left_n: R,
    /// Static vertical load of the tires of the right side, N.
    pub static_tire_load_right_n: R,
    /// Static spring force of the left side, N.
    pub static_spring_left_n: R,
    /// Static spring force of the right side, N.
    pub static_spring_right_n: R,
    /// Gas spring static compression of the left side (from the zero-compression reference), m.
    pub gas_static_x_left_m: R,
    /// Gas spring static compression of the right side, m.
    pub gas_static_x_right_m: R,
    /// Lever from the roll centre up to the unsprung CG (= wheel radius − roll-centre height), m.
    pub unsprung_arm_m: R,
}}

shared_struct! {
/// A contact point of the free-body model, in the body frame relative to the total CG (static).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct BodyPoint<R> {
    /// Lateral position relative to the total CG, m.
    pub y_m: R,
    /// Vertical position relative to the total CG, m.
    pub z_m: R,
    /// 1: a wheel (tire contact), 0: body or roll cage.
    pub is_wheel: R,
    /// 1 when the point exists.
    pub active: R,
}}

table_struct! {
/// All parameters of one vehicle run (vehicle, maneuver, speed control, initial state, contacts,
/// integration). See `docs/parameters.md` and `docs/scenario.md` for the user-facing names and
/// defaults.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct Params<R> {
    // The words of the table lines (`model::param_tables`) come first, generated; then the words
    // no table line writes.
    // ---- written by hand in the scenario layer ----
    /// Number of axles in use (2..=MAX_AXLES).
    pub n_axles: R,
    /// Largest steering-wheel angle of the vehicle, rad (`body.swa_max_deg` in radians).
    pub swa_max_rad: R,
    /// 0: PID drive-force controller to `speed_target_mps`; 1: free rolling (`speed.mode`).
    pub speed_mode: R,
    /// Target speed, m/s (the cell's speed).
    pub speed_target_mps: R,
    /// Initial forward speed, m/s (the cell's speed).
    pub init_speed_mps: R,
    /// 1 when a curb exists.
    pub curb_active: R,
    // ---- [road] (the words its table lines do not write) ----
    /// Road period length, m (0: flat road).
    pub road_length_m: R,
    /// Road sample spacing, m.
    pub road_dx_m: R,
    // ---- [maneuver] (the words its table lines do not write) ----
    /// Steering-wheel amplitude of this run, rad.
    pub swa_amplitude_rad: R,
    /// Number of entries of the steering table in use.
    pub table_len: R,
    /// Steering table times, s.
    pub table_t_s: [R; MAX_TABLE],
    /// Steering table steering-wheel angles, rad.
    pub table_swa_rad: [R; MAX_TABLE],
    // ---- derived by `finalize` ----
    /// Total mass, kg.
    pub total_mass_kg: R,
    /// Total CG height at static equilibrium, m.
    pub total_cg_height_m: R,
    /// Total CG lateral position at static equilibrium, m.
    pub total_cg_lateral_m: R,
    /// Sprung roll-axis height under the sprung CG, m (sprung-load-weighted mean of roll centres).
    pub roll_axis_height_m: R,
    /// Distance from the roll axis to the sprung CG, m.
    pub sprung_arm_m: R,
    /// Angle offset of the sprung CG about the roll axis from its lateral offset, rad.
    pub sprung_arm_angle_rad: R,
    /// Load-weighted mean half track, m.
    pub mean_half_track_m: R,
    /// Static tip angle κ = atan(T/(2h)) (about the outer contact line), rad.
    pub tip_angle_rad: R,
    /// Distance from the outer contact line to the total CG at static equilibrium, m.
    pub tip_radius_m: R,
    /// Roll inertia of the whole (locked) vehicle about its CG, kg·m².
    pub rigid_roll_inertia_kgm2: R,
    /// Total static vertical load, N.
    pub total_weight_n: R,
    /// Longitudinal position of the total CG relative to the sprung CG, m.
    pub total_cg_x_m: R,
    /// Yaw inertia not carried by the bodies' point masses: `I_z + M x_G² − Σ m_u x_i²`, kg·m²
    /// (the yaw equation is written about the sprung CG station).
    pub yaw_inertia_own_kgm2: R,
    /// Cross-section radius of the free body's toroidal wheel-line tires, m: half the tires'
    /// section width weighted by the axles' static load shares (0: a point at the tread centre).
    pub wheel_shoulder_radius_m: R,
    /// The axles.
    pub axles: [AxleParams<R>; MAX_AXLES],
    /// Free-body contact points (wheels, body corners, roll cage).
    pub body_points: [BodyPoint<R>; N_BODY_POINTS],
    /// Magic-Formula tire coefficients (all axles).
    pub tire: TireCoeffs<R>,
}}

// SAFETY: every field is `R` (or arrays / repr(C) structs of `R`), so there is no padding and every
// bit pattern is a valid value.
unsafe impl bytemuck::Zeroable for AxleParams<f32> {}
unsafe impl bytemuck::Pod for AxleParams<f32> {}
unsafe impl bytemuck::Zeroable for AxleParams<f64> {}
unsafe impl bytemuck::Pod for AxleParams<f64> {}
unsafe impl bytemuck::Zeroable for BodyPoint<f32> {}
unsafe impl bytemuck::Pod for BodyPoint<f32> {}
unsafe impl bytemuck::Zeroable for BodyPoint<f64> {}
unsafe impl bytemuck::Pod for BodyPoint<f64> {}
unsafe impl bytemuck::Zeroable for Params<f32> {}
unsafe impl bytemuck::Pod for Params<f32> {}
unsafe impl bytemuck::Zeroable for Params<f64> {}
unsafe impl bytemuck::Pod for Params<f64> {}

impl<R: Real> AxleParams<R> {
    /// Casts every field to another real type.
    pub fn cast<S: Real>(&self) -> AxleParams<S> {
        let src: &[R] = cast_slice_generic(self);
        let mut out = AxleParams::<S>::default();
        let dst: &mut [S] = cast_slice_generic_mut(&mut out);
        for (d, s) in dst.iter_mut().zip(src) {
            *d = S::c(s.f64());
        }
        out
    }
}

impl<R: Real> Params<R> {
    /// Number of axles as an index bound.
    #[inline(always)]
    pub fn axle_count(&self) -> usize {
        self.n_axles.f64() as usize
    }

    /// Casts every field to another real type (f64 reference → f32 GPU twin).
    pub fn cast<S: Real>(&self) -> Params<S> {
        let src: &[R] = cast_slice_generic(self);
        let mut out = Params::<S>::default();
        let dst: &mut [S] = cast_slice_generic_mut(&mut out);
        debug_assert_eq!(src.len(), dst.len());
        for (d, s) in dst.iter_mut().zip(src) {
            *d = S::c(s.f64());
        }
        out
    }
}

/// The name of word `k` of `Params` (its index among the struct's reals): the field, with the
/// axle or point index and the inner field for the nested structs (`axles[1].spring_rate_npm`),
/// the index in an array of reals (`table_t_s[3]`). For messages that name a parameter word.
pub fn word_name(k: usize) -> String {
    let at = 4 * k; // byte offset in the f32 struct
    for (name, off, size) in Params::<f32>::layout() {
        if at < off || at >= off + size {
            continue;
        }
        let inner = |layout: Vec<(&'static str, usize, usize)>, n: usize| {
            let i = (at - off) / n;
            let rest = (at - off) % n;
            let field = layout
                .iter()
                .find(|(_, o, s)| rest >= *o && rest < o + s)
                .map_or("?", |f| f.0);
            format!("{name}[{i}].{field}")
        };
        return match name {
            "axles" => inner(
                AxleParams::<f32>::layout(),
                std::mem::size_of::<AxleParams<f32>>(),
            ),
            "body_points" => inner(
                BodyPoint::<f32>::layout(),
                std::mem::size_of::<BodyPoint<f32>>(),
            ),
            "tire" => format!("tire, word {}", (at - off) / 4),
            _ if size > 4 => format!("{name}[{}]", (at - off) / 4),
            _ => name.to_string(),
        };
    }
    format!("word {k}")
}

/// Views a struct made only of `R` as a slice of `R`.
fn cast_slice_generic<T, R: Real>(x: &T) -> &[R] {
    let n = std::mem::size_of::<T>() / std::mem::size_of::<R>();
    debug_assert_eq!(n * std::mem::size_of::<R>(), std::mem::size_of::<T>());
    // SAFETY: only used on the repr(C) all-`R` structs of this module.
    unsafe { std::slice::from_raw_parts(x as *const T as *const R, n) }
}

fn cast_slice_generic_mut<T, R: Real>(x: &mut T) -> &mut [R] {
    let n = std::mem::size_of::<T>() / std::mem::size_of::<R>();
    // SAFETY: as above.
    unsafe { std::slice::from_raw_parts_mut(x as *mut T as *mut R, n) }
}

impl Params<f64> {
    /// Static stability factor SSF = T/(2h): `T` the load-weighted mean track, `h` the total CG
    /// height at static equilibrium (both derived by [`Params::finalize`]). NHTSA's rollover
    /// resistance metric (49 CFR 575.105 / NHTSA 2003 rating notice).
    pub fn static_stability_factor(&self) -> f64 {
        self.mean_half_track_m / self.total_cg_height_m
    }

    /// Static tip angle, deg: the rigid roll angle that brings the CG over the outer tire contact
    /// line, `atan(T/(2h))` (the lateral CG offset, if any, moves it per side; this is the
    /// centred value, `tip_angle_rad` of the model).
    pub fn static_tip_angle_deg(&self) -> f64 {
        self.static_stability_factor().atan().to_degrees()
    }

    /// Fills the derived fields from the user-facing ones. Call once after building a vehicle
    /// (the scenario layer does); the integrator relies on them.
    ///
    /// Static loads: the sprung weight is shared between axles by `F_i = w_i (z0 − θ·x_i)` with
    /// weights `w_i` the spring rates (linear springs; 1 for gas springs) — a level body on its springs
    /// — which for two axles is the lever rule. Left/right shares follow from the lateral CG offset.
    pub fn finalize(&mut self) {
        let n = self.axle_count();
        let g = self.gravity_mps2;
        let ms = self.sprung_mass_kg;
        // Sprung load distribution: F_i = w_i (z0 - th x_i), sum F = ms g, sum F x = 0.
        let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for a in &self.axles[..n] {
            let w = if a.spring_kind as u32 == spring_kind::GAS {
                1.0
            } else {
                a.spring_rate_npm.max(1.0)
            };
            s0 += w;
            s1 += w * a.x_m;
            s2 += w * a.x_m * a.x_m;
        }
        // Solve [s0 -s1; s1 -s2] [z0; th] = [ms g; 0].
        let det = -s0 * s2 + s1 * s1;
        let z0 = (-s2 * ms * g) / det;
        let th = (-s1 * ms * g) / det;
        let y_off = self.sprung_cg_lateral_m;

        // Roll-axis height: static-load-weighted mean of roll-centre heights.
        let mut m_tot = ms;
        let mut mz = ms * self.sprung_cg_height_m;
        let my = ms * y_off;
        let mut hra_num = 0.0;
        let mut fs_tot = 0.0;
        let mut t_num = 0.0;
        let mut w_tot = 0.0;
        for a in self.axles[..n].iter_mut() {
            let w = if a.spring_kind as u32 == spring_kind::GAS {
                1.0
            } else {
                a.spring_rate_npm.max(1.0)
            };
            let fs = w * (z0 - th * a.x_m); // sprung load on this axle
            let b = a.spring_half_spacing_m;
            // b (F_L - F_R) = fs y_off
            a.static_spring_left_n = 0.5 * fs + 0.5 * fs * y_off / b;
            a.static_spring_right_n = 0.5 * fs - 0.5 * fs * y_off / b;
            let fu = a.unsprung_mass_kg * g;
            let t = a.half_track_m;
            let ft = fs + fu;
            a.static_tire_load_left_n = 0.5 * ft + 0.5 * fs * y_off / t;
            a.static_tire_load_right_n = 0.5 * ft - 0.5 * fs * y_off / t;
            a.unsprung_arm_m = a.wheel_radius_m - a.roll_centre_height_m;
            if a.spring_kind as u32 == spring_kind::GAS {
                a.gas_static_x_left_m = gas_static_compression(a, a.static_spring_left_n);
                a.gas_static_x_right_m = gas_static_compression(a, a.static_spring_right_n);
            }
            m_tot += a.unsprung_mass_kg;
            mz += a.unsprung_mass_kg * a.wheel_radius_m;
            hra_num += fs * a.roll_centre_height_m;
            fs_tot += fs;
            t_num += ft * a.half_track_m;
            w_tot += ft;
        }
        self.total_mass_kg = m_tot;
        let mut mx = 0.0;
        let mut mx2 = 0.0;
        for a in &self.axles[..n] {
            mx += a.unsprung_mass_kg * a.x_m;
            mx2 += a.unsprung_mass_kg * a.x_m * a.x_m;
        }
        self.total_cg_x_m = mx / m_tot;
        self.yaw_inertia_own_kgm2 = self.yaw_inertia_kgm2 + m_tot * self.total_cg_x_m.powi(2) - mx2;
        self.total_weight_n = m_tot * g;
        self.total_cg_height_m = mz / m_tot;
        self.total_cg_lateral_m = my / m_tot;
        self.roll_axis_height_m = hra_num / fs_tot;
        let hp = self.sprung_cg_height_m - self.roll_axis_height_m;
        self.sprung_arm_m = (hp * hp + y_off * y_off).sqrt();
        // y = -e sin(phi + phi0) = y_off at phi = 0  =>  phi0 = atan2(-y_off, h').
        self.sprung_arm_angle_rad = (-y_off).atan2(hp);
        self.mean_half_track_m = t_num / w_tot;
        let h = self.total_cg_height_m;
        let t = self.mean_half_track_m;
        self.tip_angle_rad = t.atan2(h);
        self.tip_radius_m = (t * t + h * h).sqrt();
        let mut rc = 0.0;
        for i in 0..n {
            rc += 0.5
                * self.axles[i].tire_section_width_m
                * crate::model::lifted::axle_share(self, i);
        }
        self.wheel_shoulder_radius_m = rc;
        // Locked-body roll inertia about the total CG (parallel axes, static configuration).
        let yg = self.total_cg_lateral_m;
        let mut theta = self.sprung_roll_inertia_kgm2
            + ms * ((self.sprung_cg_height_m - h).powi(2) + (y_off - yg).powi(2));
        for a in &self.axles[..n] {
            theta += a.unsprung_roll_inertia_kgm2
                + a.unsprung_mass_kg * ((a.wheel_radius_m - h).powi(2) + yg * yg);
        }
        self.rigid_roll_inertia_kgm2 = theta;
        // Free-body contact points relative to the total CG: the two wheel lines, the sill corners
        // and the roof corners.
        let pts = [
            (t, 0.0, 1.0),
            (-t, 0.0, 1.0),
            (self.body_half_width_m, self.body_bottom_height_m, 0.0),
            (-self.body_half_width_m, self.body_bottom_height_m, 0.0),
            (self.roof_half_width_m, self.body_roof_height_m, 0.0),
            (-self.roof_half_width_m, self.body_roof_height_m, 0.0),
        ];
        self.body_points = [BodyPoint::default(); N_BODY_POINTS];
        for (bp, (y, z, w)) in self.body_points.iter_mut().zip(pts) {
            *bp = BodyPoint {
                y_m: y - yg,
                z_m: z - h,
                is_wheel: w,
                active: 1.0,
            };
        }
    }
}

/// Static compression of a gas spring carrying `force`: `F = p0 A (V0/(V0 − A x))^κ` solved for x.
fn gas_static_compression(a: &AxleParams<f64>, force: f64) -> f64 {
    let f0 = a.gas_p0_pa * a.gas_area_m2;
    (a.gas_volume_m3 / a.gas_area_m2) * (1.0 - (f0 / force).powf(1.0 / a.gas_exponent))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn word_names_follow_the_declaration() {
        let p = Params::<f64>::default();
        let base = &p as *const Params<f64> as usize;
        let word = |addr: usize| (addr - base) / 8;
        assert_eq!(
            word_name(word(&p.sprung_mass_kg as *const f64 as usize)),
            "sprung_mass_kg"
        );
        assert_eq!(
            word_name(word(&p.axles[1].spring_rate_npm as *const f64 as usize)),
            "axles[1].spring_rate_npm"
        );
        assert_eq!(
            word_name(word(&p.table_t_s[3] as *const f64 as usize)),
            "table_t_s[3]"
        );
        assert_eq!(
            word_name(word(&p.body_points[2].z_m as *const f64 as usize)),
            "body_points[2].z_m"
        );
    }

    #[test]
    fn layout_is_padding_free_and_16_byte_multiple_in_f32() {
        let n = std::mem::size_of::<Params<f32>>();
        assert_eq!(n % 16, 0, "Params<f32> is {n} bytes");
        assert_eq!(std::mem::size_of::<Params<f64>>(), 2 * n);
        assert_eq!(std::mem::size_of::<AxleParams<f32>>() % 16, 0);
    }

    #[test]
    fn cast_round_trips_through_f32() {
        let mut p = Params::<f64>::default();
        p.sprung_mass_kg = 1234.5;
        p.axles[3].x_m = -1.25;
        p.tire.pdy1 = 0.9;
        let q = p.cast::<f32>().cast::<f64>();
        assert_eq!(q.sprung_mass_kg, 1234.5);
        assert_eq!(q.axles[3].x_m, -1.25);
        assert!((q.tire.pdy1 - 0.9).abs() < 1e-7);
    }
}
