//! Magic Formula tire forces: PAC2002 (MF-Tyre 5.2) pure slip, combined by a friction ellipse.
//!
//! The pure-slip equations are those of the PAC2002 property-file model of MSC Adams/Tire, the form
//! of Pacejka, *Tyre and Vehicle Dynamics* (1st ed., 2002) that the heavy-duty paper's
//! `PAC2002-315/80 R22.5` template uses. Combined slip is not PAC2002's `G` weighting functions but
//! the normalized-slip friction ellipse documented at [`combined_forces`]: the least model that
//! couples longitudinal and lateral slip through the friction limit.
//!
//! This is the reference path: exact `atan`/`sin`/`exp`, evaluated in `f64` for the truth and in `f32`
//! as the twin of the WGSL kernel. To keep that mirror one-to-one the code has no heap, no loops and
//! no data-dependent branches: clamps are `min`/`max`, the load guard is one [`Real::select`].
//!
//! # Axes and signs
//! ISO 8855 / TYDEX W-axis system, as in the MF-Tyre and Adams documentation: x forward along the
//! wheel heading in the road plane, y to the left, z up.
//! - Slip angle `α = atan(v_y / |v_x|)`, rad: the angle from the wheel heading to the velocity of the
//!   wheel centre, positive counter-clockwise seen from above (the tire moves to its left).
//! - Longitudinal slip `κ = (Ω·R_e − v_x) / |v_x|`: positive when driving, −1 for a locked wheel.
//! - Inclination (camber) `γ`, rad: rotation about +x (positive: the top of the wheel leans to −y,
//!   the right).
//! - `Fx`, `Fy` are returned along that x and y.
//!
//! Coefficients are used exactly as a `.tir` file writes them, with no sign flips. Every published
//! ISO/TYDEX set has `PKY1 < 0`, so the cornering stiffness `Ky` ([`cornering_stiffness`]) is
//! negative and `Fy ≈ Ky·α` opposes the slip: α > 0 gives Fy < 0. (The sign of `PDY1` differs between
//! sets and does not matter for `Fy`: `By = Ky/(Cy·Dy)` flips with it.) `PKX1 > 0`, so `Fx ≈ Kx·κ`
//! pushes forward under driving slip. A set measured on one side of a vehicle (`TYRESIDE`) used on
//! the other is the caller's business: `Fy_other(α, γ) = −Fy(−α, −γ)`.

use crate::model::lane;
use crate::model::Real;

/// The PAC2002 coefficient table: the one list of the [`TireCoeffs`] fields, each with its doc,
/// its `.tir` section and key, and its value when the key is absent (`None`: required). Every
/// place that lists the coefficients is generated from it: the struct and its cast here, the
/// `.tir` reader's key list and lookups (`scenario::tir`), the scenario's inline tire table
/// (`scenario::file::TireFile`) and the WGSL `TireCoeffs` struct (`backend::gpu::shader`).
///
/// `pac2002_table!(then)` calls the macro `then` with the lines
/// `/// doc` `field: "SECTION" "KEY" => default,`. Adding a coefficient is one line here (and its
/// use in the equations).
macro_rules! pac2002_table {
    ($then:ident) => {
        $then! {
            /// `FNOMIN`: nominal (rated) wheel load Fz0, N.
            fnomin: "VERTICAL" "FNOMIN" => None,
            /// `UNLOADED_RADIUS`: free tire radius R0, m.
            unloaded_radius: "DIMENSION" "UNLOADED_RADIUS" => None,
            /// `VERTICAL_STIFFNESS`: radial stiffness of the tire, N/m.
            vertical_stiffness: "VERTICAL" "VERTICAL_STIFFNESS" => Some(0.0),
            /// `VERTICAL_DAMPING`: radial damping of the tire, N·s/m.
            vertical_damping: "VERTICAL" "VERTICAL_DAMPING" => Some(0.0),
            /// `PCY1`: shape factor Cy of the lateral force, –.
            pcy1: "LATERAL_COEFFICIENTS" "PCY1" => None,
            /// `PDY1`: lateral friction μy at the nominal load, –.
            pdy1: "LATERAL_COEFFICIENTS" "PDY1" => None,
            /// `PDY2`: variation of μy with load (per unit dfz), –.
            pdy2: "LATERAL_COEFFICIENTS" "PDY2" => Some(0.0),
            /// `PDY3`: variation of μy with camber squared, 1/rad².
            pdy3: "LATERAL_COEFFICIENTS" "PDY3" => Some(0.0),
            /// `PEY1`: lateral curvature Ey at the nominal load, –.
            pey1: "LATERAL_COEFFICIENTS" "PEY1" => Some(0.0),
            /// `PEY2`: variation of Ey with load (per unit dfz), –.
            pey2: "LATERAL_COEFFICIENTS" "PEY2" => Some(0.0),
            /// `PEY3`: zero-order camber dependency of Ey (asymmetry with the sign of αy), –.
            pey3: "LATERAL_COEFFICIENTS" "PEY3" => Some(0.0),
            /// `PEY4`: variation of Ey with camber, 1/rad.
            pey4: "LATERAL_COEFFICIENTS" "PEY4" => Some(0.0),
            /// `PKY1`: maximum of the cornering stiffness Ky/Fz0', 1/rad (negative in ISO/TYDEX sets).
            pky1: "LATERAL_COEFFICIENTS" "PKY1" => None,
            /// `PKY2`: load at which Ky reaches its maximum, in units of Fz0', –.
            pky2: "LATERAL_COEFFICIENTS" "PKY2" => None,
            /// `PKY3`: variation of Ky/Fz0' with |camber|, 1/rad.
            pky3: "LATERAL_COEFFICIENTS" "PKY3" => Some(0.0),
            /// `PHY1`: horizontal shift SHy at the nominal load, rad.
            phy1: "LATERAL_COEFFICIENTS" "PHY1" => Some(0.0),
            /// `PHY2`: variation of SHy with load (per unit dfz), rad.
            phy2: "LATERAL_COEFFICIENTS" "PHY2" => Some(0.0),
            /// `PHY3`: variation of SHy with camber, rad/rad.
            phy3: "LATERAL_COEFFICIENTS" "PHY3" => Some(0.0),
            /// `PVY1`: vertical shift SVy/Fz at the nominal load, –.
            pvy1: "LATERAL_COEFFICIENTS" "PVY1" => Some(0.0),
            /// `PVY2`: variation of SVy/Fz with load (per unit dfz), –.
            pvy2: "LATERAL_COEFFICIENTS" "PVY2" => Some(0.0),
            /// `PVY3`: variation of SVy/Fz with camber, 1/rad.
            pvy3: "LATERAL_COEFFICIENTS" "PVY3" => Some(0.0),
            /// `PVY4`: variation of SVy/Fz with camber and load, 1/rad.
            pvy4: "LATERAL_COEFFICIENTS" "PVY4" => Some(0.0),
            /// `PCX1`: shape factor Cx of the longitudinal force, –.
            pcx1: "LONGITUDINAL_COEFFICIENTS" "PCX1" => Some(0.0),
            /// `PDX1`: longitudinal friction μx at the nominal load, –.
            pdx1: "LONGITUDINAL_COEFFICIENTS" "PDX1" => Some(0.0),
            /// `PDX2`: variation of μx with load (per unit dfz), –.
            pdx2: "LONGITUDINAL_COEFFICIENTS" "PDX2" => Some(0.0),
            /// `PDX3`: variation of μx with camber squared, 1/rad².
            pdx3: "LONGITUDINAL_COEFFICIENTS" "PDX3" => Some(0.0),
            /// `PEX1`: longitudinal curvature Ex at the nominal load, –.
            pex1: "LONGITUDINAL_COEFFICIENTS" "PEX1" => Some(0.0),
            /// `PEX2`: variation of Ex with load (per unit dfz), –.
            pex2: "LONGITUDINAL_COEFFICIENTS" "PEX2" => Some(0.0),
            /// `PEX3`: variation of Ex with load squared (per unit dfz²), –.
            pex3: "LONGITUDINAL_COEFFICIENTS" "PEX3" => Some(0.0),
            /// `PEX4`: factor in Ex while driving (asymmetry with the sign of κx), –.
            pex4: "LONGITUDINAL_COEFFICIENTS" "PEX4" => Some(0.0),
            /// `PKX1`: longitudinal slip stiffness Kx/Fz at the nominal load, –.
            pkx1: "LONGITUDINAL_COEFFICIENTS" "PKX1" => Some(0.0),
            /// `PKX2`: variation of Kx/Fz with load (per unit dfz), –.
            pkx2: "LONGITUDINAL_COEFFICIENTS" "PKX2" => Some(0.0),
            /// `PKX3`: exponent in Kx/Fz with load (per unit dfz), –.
            pkx3: "LONGITUDINAL_COEFFICIENTS" "PKX3" => Some(0.0),
            /// `PHX1`: horizontal shift SHx at the nominal load, –.
            phx1: "LONGITUDINAL_COEFFICIENTS" "PHX1" => Some(0.0),
            /// `PHX2`: variation of SHx with load (per unit dfz), –.
            phx2: "LONGITUDINAL_COEFFICIENTS" "PHX2" => Some(0.0),
            /// `PVX1`: vertical shift SVx/Fz at the nominal load, –.
            pvx1: "LONGITUDINAL_COEFFICIENTS" "PVX1" => Some(0.0),
            /// `PVX2`: variation of SVx/Fz with load (per unit dfz), –.
            pvx2: "LONGITUDINAL_COEFFICIENTS" "PVX2" => Some(0.0),
            /// `LFZO`: scale of the nominal load Fz0, –.
            lfzo: "SCALING_COEFFICIENTS" "LFZO" => Some(1.0),
            /// `LCX`: scale of the Fx shape factor, –.
            lcx: "SCALING_COEFFICIENTS" "LCX" => Some(1.0),
            /// `LMUX`: scale of the Fx peak friction μx, –.
            lmux: "SCALING_COEFFICIENTS" "LMUX" => Some(1.0),
            /// `LEX`: scale of the Fx curvature factor, –.
            lex: "SCALING_COEFFICIENTS" "LEX" => Some(1.0),
            /// `LKX`: scale of the longitudinal slip stiffness, –.
            lkx: "SCALING_COEFFICIENTS" "LKX" => Some(1.0),
            /// `LHX`: scale of the Fx horizontal shift, –.
            lhx: "SCALING_COEFFICIENTS" "LHX" => Some(1.0),
            /// `LVX`: scale of the Fx vertical shift, –.
            lvx: "SCALING_COEFFICIENTS" "LVX" => Some(1.0),
            /// `LCY`: scale of the Fy shape factor, –.
            lcy: "SCALING_COEFFICIENTS" "LCY" => Some(1.0),
            /// `LMUY`: scale of the Fy peak friction μy, –.
            lmuy: "SCALING_COEFFICIENTS" "LMUY" => Some(1.0),
            /// `LEY`: scale of the Fy curvature factor, –.
            ley: "SCALING_COEFFICIENTS" "LEY" => Some(1.0),
            /// `LKY`: scale of the cornering stiffness, –.
            lky: "SCALING_COEFFICIENTS" "LKY" => Some(1.0),
            /// `LHY`: scale of the Fy horizontal shift, –.
            lhy: "SCALING_COEFFICIENTS" "LHY" => Some(1.0),
            /// `LVY`: scale of the Fy vertical shift, –.
            lvy: "SCALING_COEFFICIENTS" "LVY" => Some(1.0),
            /// `KPUMIN` ([LONG_SLIP_RANGE]): smallest valid longitudinal slip, – (a range with its
            /// maximum not above its minimum, as the default 0, 0, limits nothing).
            kpumin: "LONG_SLIP_RANGE" "KPUMIN" => Some(0.0),
            /// `KPUMAX`: largest valid longitudinal slip, –.
            kpumax: "LONG_SLIP_RANGE" "KPUMAX" => Some(0.0),
            /// `ALPMIN` ([SLIP_ANGLE_RANGE]): smallest valid slip angle, rad.
            alpmin: "SLIP_ANGLE_RANGE" "ALPMIN" => Some(0.0),
            /// `ALPMAX`: largest valid slip angle, rad.
            alpmax: "SLIP_ANGLE_RANGE" "ALPMAX" => Some(0.0),
            /// `CAMMIN` ([INCLINATION_ANGLE_RANGE]): smallest valid inclination (camber), rad; the
            /// camber of every tire (a lifted vehicle's tilt included) is limited to [CAMMIN, CAMMAX].
            cammin: "INCLINATION_ANGLE_RANGE" "CAMMIN" => Some(0.0),
            /// `CAMMAX`: largest valid inclination (camber), rad.
            cammax: "INCLINATION_ANGLE_RANGE" "CAMMAX" => Some(0.0),
            /// `FZMIN` ([VERTICAL_FORCE_RANGE]): smallest allowed wheel load, N (read, not applied:
            /// see [`crate::model::tire::limit_inputs`]).
            fzmin: "VERTICAL_FORCE_RANGE" "FZMIN" => Some(0.0),
            /// `FZMAX`: largest allowed wheel load, N: the largest load the Magic Formula is
            /// evaluated at.
            fzmax: "VERTICAL_FORCE_RANGE" "FZMAX" => Some(0.0),
        }
    };
}
pub(crate) use pac2002_table;

/// One line of the coefficient table ([`TIRE_COEFFS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TireCoeff {
    /// Field name: the `.tir` key in snake case.
    pub name: &'static str,
    /// The `.tir` section the key is read from (upper case, no brackets).
    pub section: &'static str,
    /// The `.tir` key (upper case).
    pub key: &'static str,
    /// Value when the key is absent; `None`: the key is required (without a file or preset in a
    /// scenario's inline tire table too).
    pub default: Option<f64>,
}

macro_rules! tire_coeffs {
    ($( $(#[doc = $doc:literal])* $name:ident: $section:literal $key:literal => $default:expr, )*) => {
        /// Magic Formula coefficients of one tire: the pure-slip part of a PAC2002 (MF 5.2) property
        /// file, plus the vertical properties and dimensions the vehicle model needs.
        ///
        /// Every field is `R`, in declaration order, so the struct has no padding and one layout
        /// serves f32 (mirrored in WGSL) and f64. Field names are the `.tir` keys in snake case; the
        /// doc of each says what it is and its unit (`dfz = (Fz − Fz0')/Fz0'` is the normalized load
        /// change, `Fz0' = FNOMIN·LFZO`). `Default` is all zeros, the GPU's zero-initialised value,
        /// not a usable tire: take [`TireCoeffs::pac2002_example`] or parse a `.tir` file
        /// (`scenario::tir`). The camber scaling factors `LGAX`/`LGAY` are not fields: they are 1.
        /// The fields are declared once, in `pac2002_table!`.
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct TireCoeffs<R> {
            $( $(#[doc = $doc])* pub $name: R, )*
        }

        /// Number of `R` fields in [`TireCoeffs`] (the WGSL struct has the same count, all scalars).
        pub const TIRE_COEFFS_LEN: usize = [$(stringify!($name)),*].len();

        /// The coefficient table, in field order.
        pub const TIRE_COEFFS: [TireCoeff; TIRE_COEFFS_LEN] = [
            $( TireCoeff { name: stringify!($name), section: $section, key: $key, default: $default }, )*
        ];

        impl<R: Copy> TireCoeffs<R> {
            /// The coefficients with `f` of each table line, called in field order.
            pub fn from_fn(mut f: impl FnMut(&TireCoeff) -> R) -> Self {
                let mut lines = TIRE_COEFFS.iter();
                TireCoeffs { $( $name: f(lines.next().expect("one table line per field")), )* }
            }

            /// The coefficients in field order (the order of [`TIRE_COEFFS`]).
            pub fn values(&self) -> [R; TIRE_COEFFS_LEN] {
                [$(self.$name),*]
            }
        }

        impl TireCoeffs<f64> {
            /// The same coefficients in another real type (f32 for the GPU twin).
            pub fn cast<R: Real>(&self) -> TireCoeffs<R> {
                TireCoeffs { $( $name: R::c(self.$name), )* }
            }
        }
    };
}

pac2002_table!(tire_coeffs);

const _: () = assert!(std::mem::size_of::<TireCoeffs<f32>>() == TIRE_COEFFS_LEN * 4);
const _: () = assert!(std::mem::size_of::<TireCoeffs<f64>>() == TIRE_COEFFS_LEN * 8);

// SAFETY: `repr(C)`, every field is the same plain float type, so there is no padding and every bit
// pattern is a valid value (the size assertions above check the field count).
unsafe impl bytemuck::Zeroable for TireCoeffs<f32> {}
unsafe impl bytemuck::Pod for TireCoeffs<f32> {}
unsafe impl bytemuck::Zeroable for TireCoeffs<f64> {}
unsafe impl bytemuck::Pod for TireCoeffs<f64> {}

impl TireCoeffs<f64> {
    /// A published passenger-car set: the 205/60R15 91V tire (2.2 bar) of Pacejka, *Tyre and Vehicle
    /// Dynamics*, 2nd ed. (Butterworth-Heinemann, 2006), Appendix 3, Table A3.1 (ISO signs), taken
    /// into PAC2002 form. The same numbers, with their provenance, are in
    /// `scenarios/tires/pac2002_205_60R15.tir`.
    ///
    /// At zero camber the book's pure-slip equations and PAC2002's coincide for this set (its
    /// `pKy4 = 2`, `pKy5 = pEy5 = 0`). The book models camber thrust through `pKy6`, `pKy7`, which
    /// PAC2002 has no place for; the table's `pHy3` is 0, so PAC2002 camber effects come from
    /// `PDY3`, `PEY3..4`, `PKY3`, `PVY3..4` only. `VERTICAL_STIFFNESS` is the table's
    /// `qFz1·Fz0/R0`; the table gives no radial damping, so it is 0. All scaling factors are 1.
    /// The table states no validity ranges; the `[*_RANGE]` values are estimates (see the file).
    pub fn pac2002_example() -> Self {
        TireCoeffs {
            fnomin: 4000.0,
            unloaded_radius: 0.313,
            vertical_stiffness: 170862.6, // qFz1·Fz0/R0 = 13.37·4000/0.313, rounded
            vertical_damping: 0.0,
            pcy1: 1.193,
            pdy1: -0.990,
            pdy2: 0.145,
            pdy3: -11.23,
            pey1: -1.003,
            pey2: -0.537,
            pey3: -0.083,
            pey4: -4.787,
            pky1: -14.95,
            pky2: 2.130,
            pky3: -0.028,
            phy1: 0.003,
            phy2: -0.001,
            phy3: 0.0,
            pvy1: 0.045,
            pvy2: -0.024,
            pvy3: -0.532,
            pvy4: 0.039,
            pcx1: 1.685,
            pdx1: 1.210,
            pdx2: -0.037,
            pdx3: 0.0,
            pex1: 0.344,
            pex2: 0.095,
            pex3: -0.020,
            pex4: 0.0,
            pkx1: 21.51,
            pkx2: -0.163,
            pkx3: 0.245,
            phx1: -0.002,
            phx2: 0.002,
            pvx1: 0.0,
            pvx2: 0.0,
            lfzo: 1.0,
            lcx: 1.0,
            lmux: 1.0,
            lex: 1.0,
            lkx: 1.0,
            lhx: 1.0,
            lvx: 1.0,
            lcy: 1.0,
            lmuy: 1.0,
            ley: 1.0,
            lky: 1.0,
            lhy: 1.0,
            lvy: 1.0,
            // The table states no validity ranges: estimates, as in the .tir file (the MSC
            // PAC2002 example truck tire's ranges, its load range at the same multiples of FNOMIN).
            kpumin: -1.5,
            kpumax: 1.5,
            alpmin: -1.5708,
            alpmax: 1.5708,
            cammin: -0.26181,
            cammax: 0.26181,
            fzmin: 200.0,
            fzmax: 9000.0,
        }
    }
}

/// Smallest magnitude a denominator is allowed to take (N for `Cy·Dy`, `Cx·Dx`; N/rad for `K`):
/// keeps `B = K/(C·D)` finite in f32 when the load or the road friction goes to zero.
const TINY: f64 = 1e-9;

/// `x` with its magnitude raised to at least [`TINY`], sign kept (`+0` counts as positive).
#[inline(always)]
fn nonzero<L: lane::Lane>(x: L) -> L {
    x.signum() * x.abs().max(L::c(TINY))
}

/// One evaluated Magic Formula curve `F(x) = D·sin(C·atan(B·x − E(x)·(B·x − atan(B·x)))) + SV`
/// with `E(x) = min(e0·(1 − e1·sgn x), 1)`, for one load, camber and road friction.
#[derive(Clone, Copy, Debug)]
struct Curve<R> {
    /// Stiffness factor B.
    b: R,
    /// Shape factor C.
    c: R,
    /// Peak factor D = μ·Fz, N.
    d: R,
    /// Curvature E before its sign-dependent factor.
    e0: R,
    /// Weight of `sgn x` in the curvature.
    e1: R,
    /// Horizontal shift SH, added to the slip.
    sh: R,
    /// Vertical shift SV, N.
    sv: R,
    /// Slip stiffness K = B·C·D, N per unit slip.
    k: R,
}

impl<L: lane::Lane> Curve<L> {
    /// The curve without its vertical shift, at the already shifted slip `x`.
    #[inline(always)]
    fn shape(&self, x: L) -> L {
        self.d * self.angle(x).sin()
    }

    /// The argument of the sine, `C·atan(B·x − E(x)·(B·x − atan(B·x)))`, at the shifted slip `x`:
    /// before the curve's peak while its magnitude is below π/2.
    #[inline(always)]
    fn angle(&self, x: L) -> L {
        // `Lane::madd`: fused in lanes, the reference's `a·b + c` in a scalar.
        let e = (self.e0 * (-self.e1).madd(x.signum(), L::one())).min(L::one());
        let bx = self.b * x;
        self.c * (-e).madd(bx - bx.atan(), bx).atan()
    }
}

/// `x` limited to `[lo, hi]` where the range is given (`hi > lo`), else `x` unchanged.
#[inline(always)]
fn in_range<L: lane::Lane>(x: L, lo: L, hi: L) -> L {
    // Comparisons, not min/max: a NaN input stays NaN (min/max would return the bound).
    let given = hi.gt(lo);
    let low = L::select(given & x.lt(lo), lo, x);
    L::select(given & x.gt(hi), hi, low)
}

/// The Magic Formula inputs `(Fz, κ, α, γ)` limited to the valid ranges of the property file, as
/// PAC2002 implementations (MSC Adams/Tire, MFeval) do with inputs outside the fitted range: the
/// formula is evaluated at the limit, not extrapolated.
///
/// - `γ` to `[CAMMIN, CAMMAX]` (`[INCLINATION_ANGLE_RANGE]`). A lifted vehicle's rigid tilt is
///   inclination of its outer tires; beyond the range the fit has no data (the `PDY3·γ²` term of a
///   set with `PDY3 < 0` would make μy grow without bound with tilt), so the force is the one at
///   the range limit.
/// - `α` to `[ALPMIN, ALPMAX]` (`[SLIP_ANGLE_RANGE]`) and `κ` to `[KPUMIN, KPUMAX]`
///   (`[LONG_SLIP_RANGE]`).
/// - `Fz` to at most `FZMAX` (`[VERTICAL_FORCE_RANGE]`): above it μy's linear load dependence
///   (`PDY2`) is extrapolated, and at a few times FNOMIN it reaches zero and changes sign.
///   `FZMIN` is read but not applied: raising a small load to FZMIN would give a tire with no
///   load a force, and lift-off (every tire force → 0 as its load → 0) depends on the opposite;
///   below FZMIN the formula is used as it is (it vanishes with the load).
///
/// A range whose maximum is not above its minimum (`0, 0`: the key is absent, and the zero
/// default) limits nothing. Applied by every public force and stiffness function here, so every
/// caller and every phase of the vehicle model sees the same limits.
#[inline(always)]
pub fn limit_inputs<L: lane::Lane>(
    c: &TireCoeffs<L>,
    fz: L,
    kappa: L,
    alpha: L,
    gamma: L,
) -> (L, L, L, L) {
    (
        limit_load(c, fz),
        in_range(kappa, c.kpumin, c.kpumax),
        in_range(alpha, c.alpmin, c.alpmax),
        in_range(gamma, c.cammin, c.cammax),
    )
}

/// `fz` limited to at most FZMAX where the load range is given ([`limit_inputs`]).
#[inline(always)]
pub fn limit_load<L: lane::Lane>(c: &TireCoeffs<L>, fz: L) -> L {
    L::select(c.fzmax.gt(c.fzmin) & fz.gt(c.fzmax), c.fzmax, fz)
}

/// Nominal load Fz0' = FNOMIN·LFZO (guarded) and the normalized load change dfz.
#[inline(always)]
fn load<L: lane::Lane>(c: &TireCoeffs<L>, fz: L) -> (L, L) {
    let fz0 = nonzero(c.fnomin * c.lfzo);
    (fz0, (fz - fz0) / fz0)
}

/// PAC2002 pure side slip at load `fz` (callers discard the result for `fz ≤ 0`).
#[inline(always)]
fn lateral_curve<L: lane::Lane>(c: &TireCoeffs<L>, fz: L, gamma: L, mu_scale: L) -> Curve<L> {
    let one = L::one();
    let (_, dfz) = load(c, fz);
    let lmuy = c.lmuy * mu_scale;
    let cy = c.pcy1 * c.lcy;
    // `Lane::madd`: fused in lanes, the reference's `a·b + c` in a scalar.
    let mu_y = c.pdy2.madd(dfz, c.pdy1) * (-(c.pdy3 * gamma)).madd(gamma, one) * lmuy;
    let dy = mu_y * fz;
    let ky = cornering_stiffness_unclamped(c, fz, gamma);
    Curve {
        b: ky / nonzero(cy * dy),
        c: cy,
        d: dy,
        e0: c.pey2.madd(dfz, c.pey1) * c.ley,
        e1: c.pey4.madd(gamma, c.pey3),
        sh: c.phy3.madd(gamma, c.phy2.madd(dfz, c.phy1) * c.lhy),
        sv: fz
            * c.pvy2
                .madd(dfz, c.pvy1)
                .madd(c.lvy, c.pvy4.madd(dfz, c.pvy3) * gamma)
            * lmuy,
        k: ky,
    }
}

/// PAC2002 pure longitudinal slip at load `fz` (callers discard the result for `fz ≤ 0`).
#[inline(always)]
fn longitudinal_curve<R: Real>(c: &TireCoeffs<R>, fz: R, gamma: R, mu_scale: R) -> Curve<R> {
    let one = R::one();
    let (_, dfz) = load(c, fz);
    let lmux = c.lmux * mu_scale;
    let cx = c.pcx1 * c.lcx;
    let mu_x = (c.pdx1 + c.pdx2 * dfz) * (one - c.pdx3 * gamma * gamma) * lmux;
    let dx = mu_x * fz;
    let kx = longitudinal_slip_stiffness_unclamped(c, fz);
    Curve {
        b: kx / nonzero(cx * dx),
        c: cx,
        d: dx,
        e0: (c.pex1 + c.pex2 * dfz + c.pex3 * dfz * dfz) * c.lex,
        e1: c.pex4,
        sh: (c.phx1 + c.phx2 * dfz) * c.lhx,
        sv: fz * (c.pvx1 + c.pvx2 * dfz) * c.lvx * lmux,
        k: kx,
    }
}

/// Cornering stiffness `Ky = ∂Fy/∂αy` at αy = 0, N/rad, PAC2002:
/// `Ky = PKY1·Fz0'·sin(2·atan(Fz/(PKY2·Fz0')))·(1 − PKY3·|γ|)·LKY` with `Fz0' = FNOMIN·LFZO`
/// (the Adams form `PKY1·FNOMIN·sin(2·atan(Fz/(PKY2·FNOMIN·LFZO)))·LFZO·LKY`, rearranged).
///
/// Signed as the coefficients are: negative for ISO/TYDEX sets, where `Fy ≈ Ky·α`. Zero for
/// `fz ≤ 0`. Independent of road friction, as in PAC2002.
pub fn cornering_stiffness<R: Real>(c: &TireCoeffs<R>, fz: R, gamma: R) -> R {
    let (fz, _, _, gamma) = limit_inputs(c, fz, R::zero(), R::zero(), gamma);
    cornering_stiffness_unclamped(c, fz.max(R::zero()), gamma)
}

#[inline(always)]
fn cornering_stiffness_unclamped<L: lane::Lane>(c: &TireCoeffs<L>, fz: L, gamma: L) -> L {
    let (fz0, _) = load(c, fz);
    // `sin(2·atan u)`: the reference's two calls for a scalar, `2u/(1 + u²)` in lanes.
    c.pky1
        * fz0
        * (fz / nonzero(c.pky2 * fz0)).sin_2atan()
        * (-c.pky3).madd(gamma.abs(), L::one())
        * c.lky
}

/// Longitudinal slip stiffness `Kx = ∂Fx/∂κx` at κx = 0, N per unit slip, PAC2002:
/// `Kx = Fz·(PKX1 + PKX2·dfz)·exp(PKX3·dfz)·LKX`. Zero for `fz ≤ 0`.
pub fn longitudinal_slip_stiffness<R: Real>(c: &TireCoeffs<R>, fz: R) -> R {
    let (fz, _, _, _) = limit_inputs(c, fz, R::zero(), R::zero(), R::zero());
    longitudinal_slip_stiffness_unclamped(c, fz.max(R::zero()))
}

#[inline(always)]
fn longitudinal_slip_stiffness_unclamped<R: Real>(c: &TireCoeffs<R>, fz: R) -> R {
    let (_, dfz) = load(c, fz);
    fz * (c.pkx1 + c.pkx2 * dfz) * (c.pkx3 * dfz).exp() * c.lkx
}

/// Pure side-slip lateral force `Fy`, N (PAC2002, pure slip: κ = 0).
///
/// `fz` vertical load, N; `alpha` slip angle, rad (used as the Magic Formula argument as given — pass
/// `tan α` here for the large-angle α* of some implementations); `gamma` inclination, rad;
/// `mu_scale` road friction scaling μ_road/μ_nominal (1 on the road the tire was measured on).
///
/// ```text
/// Fz0' = FNOMIN·LFZO                dfz = (Fz − Fz0')/Fz0'
/// SHy = (PHY1 + PHY2·dfz)·LHY + PHY3·γ                     αy = α + SHy
/// Cy  = PCY1·LCY
/// μy  = (PDY1 + PDY2·dfz)·(1 − PDY3·γ²)·LMUY·mu_scale      Dy = μy·Fz
/// Ey  = min((PEY1 + PEY2·dfz)·(1 − (PEY3 + PEY4·γ)·sgn αy)·LEY, 1)
/// Ky  = cornering_stiffness(Fz, γ)                         By = Ky/(Cy·Dy)
/// SVy = Fz·((PVY1 + PVY2·dfz)·LVY + (PVY3 + PVY4·dfz)·γ)·LMUY·mu_scale
/// Fy  = Dy·sin(Cy·atan(By·αy − Ey·(By·αy − atan(By·αy)))) + SVy
/// ```
/// `mu_scale` multiplies LMUY wherever PAC2002 has it (μy and SVy). `Cy·Dy` is kept at least
/// 1e-9 N in magnitude. `fz ≤ 0` gives 0 (a NaN load stays NaN). The inputs are first limited to
/// the property file's ranges ([`limit_inputs`]), here and in every function below.
#[inline(always)]
pub fn lateral_force_pure<L: lane::Lane>(
    c: &TireCoeffs<L>,
    fz: L,
    alpha: L,
    gamma: L,
    mu_scale: L,
) -> L {
    lateral_force_pure_rising(c, fz, alpha, gamma, mu_scale).0
}

/// [`lateral_force_pure`] and [`lateral_rising`] from one evaluation of the curve: the force, and
/// whether the slip lies on its rising branch — the sine's argument is both's, so the test costs
/// a comparison (the lifted phase needs both at every load it tries).
#[inline(always)]
pub fn lateral_force_pure_rising<L: lane::Lane>(
    c: &TireCoeffs<L>,
    fz: L,
    alpha: L,
    gamma: L,
    mu_scale: L,
) -> (L, L::Mask) {
    // The curve the force is read from: load, slip and camber limited to the file's ranges. (At
    // the rigid tilt of a lifted vehicle an unlimited camber can drive E to its clip at 1, where
    // the curve never peaks, and a tire sliding sideways was judged adhering.)
    let (fz_in, _, alpha, gamma) = limit_inputs(c, fz, L::zero(), alpha, gamma);
    let y = lateral_curve(c, fz_in, gamma, mu_scale);
    let angle = y.angle(alpha + y.sh);
    let fy = y.d * angle.sin() + y.sv;
    (
        L::select(fz.le(L::zero()), L::zero(), fy),
        angle.abs().lt(L::c(std::f64::consts::FRAC_PI_2)),
    )
}

/// Whether slip `alpha` lies on the rising branch of the pure side-slip curve at load `fz`
/// (|Fy − SVy| grows with |α|): `C·|atan(φ)| < π/2` with `φ = B x − E (B x − atan B x)`,
/// `x = α + SHy` — before the peak. Arguments as in [`lateral_force_pure`] (the same limited
/// inputs and curve; at any load, `fz ≤ 0` included).
pub fn lateral_rising<R: Real>(c: &TireCoeffs<R>, fz: R, alpha: R, gamma: R, mu_scale: R) -> bool {
    lateral_force_pure_rising(c, fz, alpha, gamma, mu_scale).1
}

/// Pure longitudinal-slip force `Fx`, N (PAC2002, pure slip: α = 0).
///
/// `kappa` longitudinal slip, –; the other arguments as in [`lateral_force_pure`].
///
/// ```text
/// SHx = (PHX1 + PHX2·dfz)·LHX                              κx = κ + SHx
/// Cx  = PCX1·LCX
/// μx  = (PDX1 + PDX2·dfz)·(1 − PDX3·γ²)·LMUX·mu_scale      Dx = μx·Fz
/// Ex  = min((PEX1 + PEX2·dfz + PEX3·dfz²)·(1 − PEX4·sgn κx)·LEX, 1)
/// Kx  = longitudinal_slip_stiffness(Fz)                    Bx = Kx/(Cx·Dx)
/// SVx = Fz·(PVX1 + PVX2·dfz)·LVX·LMUX·mu_scale
/// Fx  = Dx·sin(Cx·atan(Bx·κx − Ex·(Bx·κx − atan(Bx·κx)))) + SVx
/// ```
pub fn longitudinal_force_pure<R: Real>(
    c: &TireCoeffs<R>,
    fz: R,
    kappa: R,
    gamma: R,
    mu_scale: R,
) -> R {
    let (fz_in, kappa, _, gamma) = limit_inputs(c, fz, kappa, R::zero(), gamma);
    let x = longitudinal_curve(c, fz_in, gamma, mu_scale);
    let fx = x.shape(kappa + x.sh) + x.sv;
    R::select(fz <= R::zero(), R::zero(), fx)
}

/// Combined-slip forces `(Fx, Fy)`, N, by a friction ellipse over normalized slips.
///
/// With the pure curves of [`longitudinal_force_pure`] and [`lateral_force_pure`], written
/// `Fx0(κ)`, `Fy0(α)` (B, C, D, E, shifts SH, SV, slip stiffnesses Kx, Ky as documented there):
/// 1. normalized slips `nx = |Kx·κ/Dx|`, `ny = |Ky·α/Dy|`: each slip in units of the slip at which
///    the linear force `K·slip` would reach the peak `D` (no peak search, so this also holds for
///    `C ≤ 1`, where a curve has no peak);
/// 2. combined normalized slip `n = √(nx² + ny²)`, direction cosines `wx = nx/n`, `wy = ny/n`
///    (both 0 at n = 0);
/// 3. equivalent slips with the combined magnitude along each axis, `κeq = sgn(κ)·n·|Dx/Kx|`,
///    `αeq = sgn(α)·n·|Dy/Ky|`;
/// 4. the slip-driven change of each pure force at its equivalent slip, shared out by the direction
///    cosines, on top of the zero-slip force (the shifts' ply-steer/conicity part):
///    `Fx = Fx0(0) + wx·(Fx0(κeq) − Fx0(0))`, `Fy = Fy0(0) + wy·(Fy0(αeq) − Fy0(0))`.
///
/// So, with `ΔF = F − F0(0)` and `ΔF_max` the largest pure-slip change `|F0(s) − F0(0)|`
/// (at most `|D| + |F0(0) − SV|`), `(ΔFx/ΔFx_max)² + (ΔFy/ΔFy_max)² ≤ 1`: the force stays inside
/// the friction ellipse around the zero-slip force, and points along the normalized slip. In the
/// linear range it is `(Kx·κ, Ky·α)` plus the zero-slip force, i.e. no coupling; coupling grows as
/// `n` nears and passes 1. With `α = 0` it is exactly `(Fx0(κ), Fy0(0))`, with `κ = 0` exactly
/// `(Fx0(0), Fy0(α))`, and it is continuous everywhere, zero slip included. `fz ≤ 0` gives (0, 0).
pub fn combined_forces<R: Real>(
    c: &TireCoeffs<R>,
    fz: R,
    kappa: R,
    alpha: R,
    gamma: R,
    mu_scale: R,
) -> (R, R) {
    let (fz_in, kappa, alpha, gamma) = limit_inputs(c, fz, kappa, alpha, gamma);
    let x = longitudinal_curve(c, fz_in, gamma, mu_scale);
    let y = lateral_curve(c, fz_in, gamma, mu_scale);
    let nx = (kappa * x.k / nonzero(x.d)).abs();
    let ny = (alpha * y.k / nonzero(y.d)).abs();
    let n = nx.hypot(ny);
    let n_safe = n.max(R::c(TINY));
    let wx = nx / n_safe;
    let wy = ny / n_safe;
    let k_eq = kappa.signum() * n * (x.d / nonzero(x.k)).abs();
    let a_eq = alpha.signum() * n * (y.d / nonzero(y.k)).abs();
    let (fx_zero, fy_zero) = (x.shape(x.sh), y.shape(y.sh));
    let fx = x.sv + fx_zero + wx * (x.shape(k_eq + x.sh) - fx_zero);
    let fy = y.sv + fy_zero + wy * (y.shape(a_eq + y.sh) - fy_zero);
    let unloaded = fz <= R::zero();
    (
        R::select(unloaded, R::zero(), fx),
        R::select(unloaded, R::zero(), fy),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car() -> TireCoeffs<f64> {
        TireCoeffs::pac2002_example()
    }

    /// The example set with every shift and asymmetry removed: an odd curve through the origin.
    fn symmetric() -> TireCoeffs<f64> {
        TireCoeffs {
            phy1: 0.0,
            phy2: 0.0,
            phy3: 0.0,
            pvy1: 0.0,
            pvy2: 0.0,
            pvy3: 0.0,
            pvy4: 0.0,
            pey3: 0.0,
            phx1: 0.0,
            phx2: 0.0,
            pvx1: 0.0,
            pvx2: 0.0,
            pex4: 0.0,
            ..car()
        }
    }

    fn loads(c: &TireCoeffs<f64>) -> [f64; 4] {
        [0.5, 1.0, 1.5, 2.0].map(|m| m * c.fnomin)
    }

    fn angles_rad() -> impl Iterator<Item = f64> {
        (-30..=30).map(|i| (i as f64 * 0.5).to_radians())
    }

    fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
        (a - b).abs() <= (rel * b.abs()).max(abs)
    }

    #[test]
    fn pure_forces_are_odd_without_shifts() {
        let c = symmetric();
        for fz in loads(&c) {
            for a in angles_rad() {
                let (p, m) = (
                    lateral_force_pure(&c, fz, a, 0.0, 1.0),
                    lateral_force_pure(&c, fz, -a, 0.0, 1.0),
                );
                assert!(close(p, -m, 1e-12, 1e-9), "Fy({a}) = {p}, Fy({}) = {m}", -a);
                let k = a; // same range, as slip ratio
                let (p, m) = (
                    longitudinal_force_pure(&c, fz, k, 0.0, 1.0),
                    longitudinal_force_pure(&c, fz, -k, 0.0, 1.0),
                );
                assert!(close(p, -m, 1e-12, 1e-9), "Fx({k}) = {p}, Fx({}) = {m}", -k);
            }
        }
    }

    #[test]
    fn zero_slip_gives_zero_force_without_shifts() {
        let c = symmetric();
        for fz in loads(&c) {
            assert_eq!(lateral_force_pure(&c, fz, 0.0, 0.0, 1.0), 0.0);
            assert_eq!(longitudinal_force_pure(&c, fz, 0.0, 0.0, 1.0), 0.0);
            assert_eq!(combined_forces(&c, fz, 0.0, 0.0, 0.0, 1.0), (0.0, 0.0));
        }
    }

    #[test]
    fn iso_signs_lateral_opposes_slip_and_driving_pushes_forward() {
        let c = car();
        let fz = c.fnomin;
        assert!(cornering_stiffness(&c, fz, 0.0) < 0.0);
        assert!(lateral_force_pure(&c, fz, 0.05, 0.0, 1.0) < 0.0);
        assert!(lateral_force_pure(&c, fz, -0.05, 0.0, 1.0) > 0.0);
        assert!(longitudinal_force_pure(&c, fz, 0.05, 0.0, 1.0) > 0.0);
        assert!(longitudinal_force_pure(&c, fz, -0.05, 0.0, 1.0) < 0.0);
    }

    /// max |F| over slip equals |D| = |μ·Fz| when the vertical shift is zero and C > 1.
    #[test]
    fn peak_equals_d() {
        let c = symmetric();
        for fz in loads(&c) {
            for gamma in [0.0, 0.05] {
                let dfz = (fz - c.fnomin) / c.fnomin;
                let dy = ((c.pdy1 + c.pdy2 * dfz) * (1.0 - c.pdy3 * gamma * gamma) * fz).abs();
                let dx = ((c.pdx1 + c.pdx2 * dfz) * fz).abs();
                let (mut fy_max, mut fx_max) = (0.0_f64, 0.0_f64);
                for i in 0..=20_000 {
                    let s = i as f64 * 1e-4; // 0 … 2 (rad or slip ratio)
                    fy_max = fy_max.max(lateral_force_pure(&c, fz, s, gamma, 1.0).abs());
                    fx_max = fx_max.max(longitudinal_force_pure(&c, fz, s, 0.0, 1.0).abs());
                }
                assert!(
                    close(fy_max, dy, 1e-6, 0.0),
                    "Fz {fz} γ {gamma}: {fy_max} vs Dy {dy}"
                );
                assert!(close(fx_max, dx, 1e-6, 0.0), "Fz {fz}: {fx_max} vs Dx {dx}");
            }
        }
    }

    #[test]
    fn small_slip_slope_equals_stiffness() {
        let c = symmetric();
        let h = 1e-6;
        for fz in loads(&c) {
            for gamma in [0.0, 0.05] {
                let ky = cornering_stiffness(&c, fz, gamma);
                let slope = (lateral_force_pure(&c, fz, h, gamma, 1.0)
                    - lateral_force_pure(&c, fz, -h, gamma, 1.0))
                    / (2.0 * h);
                assert!(
                    close(slope, ky, 1e-3, 0.0),
                    "Fz {fz}: slope {slope} vs Ky {ky}"
                );
            }
            let kx = longitudinal_slip_stiffness(&c, fz);
            let slope = (longitudinal_force_pure(&c, fz, h, 0.0, 1.0)
                - longitudinal_force_pure(&c, fz, -h, 0.0, 1.0))
                / (2.0 * h);
            assert!(
                close(slope, kx, 1e-3, 0.0),
                "Fz {fz}: slope {slope} vs Kx {kx}"
            );
        }
    }

    /// With the shifts in place the slope is Ky at the shifted zero αy = 0, i.e. α = −SHy.
    #[test]
    fn slope_at_shifted_zero_equals_stiffness() {
        let c = car();
        let fz = c.fnomin;
        let shy = c.phy1; // dfz = 0, γ = 0
        let h = 1e-6;
        let slope = (lateral_force_pure(&c, fz, -shy + h, 0.0, 1.0)
            - lateral_force_pure(&c, fz, -shy - h, 0.0, 1.0))
            / (2.0 * h);
        let ky = cornering_stiffness(&c, fz, 0.0);
        assert!(close(slope, ky, 1e-6, 0.0), "slope {slope} vs Ky {ky}");
        // Nominal-load cornering stiffness of this tire: PKY1·Fz0·sin(2·atan(1/PKY2)).
        assert!(close(
            ky,
            -14.95 * 4000.0 * (2.0 * (1.0 / 2.13_f64).atan()).sin(),
            1e-12,
            0.0
        ));
    }

    #[test]
    fn road_friction_scales_the_peak() {
        let c = symmetric();
        let fz = c.fnomin;
        let peak = |mu: f64| {
            (0..=4000)
                .map(|i| lateral_force_pure(&c, fz, i as f64 * 5e-4, 0.0, mu).abs())
                .fold(0.0, f64::max)
        };
        let (full, half) = (peak(1.0), peak(0.5));
        assert!(close(half, 0.5 * full, 1e-6, 0.0), "{half} vs {full}/2");
        assert_eq!(lateral_force_pure(&c, fz, 0.1, 0.0, 0.0), 0.0);
        assert_eq!(combined_forces(&c, fz, 0.1, 0.1, 0.0, 0.0), (0.0, 0.0));
    }

    #[test]
    fn no_load_no_force_and_always_finite() {
        let c64 = car();
        let c32 = c64.cast::<f32>();
        for fz in [0.0, -1.0, -1e4, 1e-30, 1e-6, 1.0] {
            for s in [-1.5, -0.1, 0.0, 0.1, 1.5] {
                for mu in [0.0, 1e-8, 1.0] {
                    let f = [
                        lateral_force_pure(&c32, fz as f32, s as f32, 0.05, mu as f32),
                        longitudinal_force_pure(&c32, fz as f32, s as f32, 0.05, mu as f32),
                        combined_forces(&c32, fz as f32, s as f32, s as f32, 0.05, mu as f32).0,
                        combined_forces(&c32, fz as f32, s as f32, s as f32, 0.05, mu as f32).1,
                    ];
                    assert!(
                        f.iter().all(|v| v.is_finite()),
                        "Fz {fz} s {s} μ {mu}: {f:?}"
                    );
                    if fz <= 0.0 {
                        assert!(f.iter().all(|&v| v == 0.0), "Fz {fz}: {f:?}");
                    }
                }
            }
        }
        // An all-zero (Default) struct is not a tire, but it must not produce NaN either.
        let z = TireCoeffs::<f32>::default();
        assert!(lateral_force_pure(&z, 1000.0, 0.1, 0.0, 1.0).is_finite());
        assert!(longitudinal_force_pure(&z, 1000.0, 0.1, 0.0, 1.0).is_finite());
        let (fx, fy) = combined_forces(&z, 1000.0, 0.1, 0.1, 0.0, 1.0);
        assert!(fx.is_finite() && fy.is_finite());
        // A NaN load is not hidden.
        assert!(lateral_force_pure(&c64, f64::NAN, 0.1, 0.0, 1.0).is_nan());
    }

    #[test]
    fn f32_matches_f64() {
        let c64 = car();
        let c32 = c64.cast::<f32>();
        let mut worst = 0.0_f64;
        for fz in loads(&c64) {
            for gamma in [0.0, 0.05] {
                for a in angles_rad() {
                    let k = a / 3.0;
                    let pairs = [
                        (
                            lateral_force_pure(&c64, fz, a, gamma, 1.0),
                            lateral_force_pure(&c32, fz as f32, a as f32, gamma as f32, 1.0) as f64,
                        ),
                        (
                            longitudinal_force_pure(&c64, fz, k, gamma, 1.0),
                            longitudinal_force_pure(&c32, fz as f32, k as f32, gamma as f32, 1.0)
                                as f64,
                        ),
                    ];
                    let (cx64, cy64) = combined_forces(&c64, fz, k, a, gamma, 1.0);
                    let (cx32, cy32) =
                        combined_forces(&c32, fz as f32, k as f32, a as f32, gamma as f32, 1.0);
                    for (r, t) in pairs
                        .into_iter()
                        .chain([(cx64, cx32 as f64), (cy64, cy32 as f64)])
                    {
                        // 1e-4 relative, 1e-5·Fz absolute near zero force.
                        assert!(
                            close(t, r, 1e-4, 1e-5 * fz),
                            "Fz {fz} γ {gamma} α {a}: {t} vs {r}"
                        );
                        worst = worst.max((t - r).abs() / fz);
                    }
                }
            }
        }
        assert!(worst < 1e-5, "worst |f32 − f64|/Fz = {worst}");
    }

    #[test]
    fn combined_reduces_to_pure_when_the_other_slip_is_zero() {
        for c in [car(), symmetric()] {
            for fz in loads(&c) {
                for gamma in [0.0, 0.05] {
                    let fx_zero = longitudinal_force_pure(&c, fz, 0.0, gamma, 1.0);
                    let fy_zero = lateral_force_pure(&c, fz, 0.0, gamma, 1.0);
                    for s in [-0.3, -0.05, 0.01, 0.2] {
                        let (fx, fy) = combined_forces(&c, fz, s, 0.0, gamma, 1.0);
                        let px = longitudinal_force_pure(&c, fz, s, gamma, 1.0);
                        assert!(close(fx, px, 1e-12, 1e-9), "κ {s}: {fx} vs {px}");
                        assert!(close(fy, fy_zero, 1e-12, 1e-9), "κ {s}: {fy} vs {fy_zero}");
                        let (fx, fy) = combined_forces(&c, fz, 0.0, s, gamma, 1.0);
                        let py = lateral_force_pure(&c, fz, s, gamma, 1.0);
                        assert!(close(fx, fx_zero, 1e-12, 1e-9), "α {s}: {fx} vs {fx_zero}");
                        assert!(close(fy, py, 1e-12, 1e-9), "α {s}: {fy} vs {py}");
                    }
                }
            }
        }
    }

    #[test]
    fn combined_forces_stay_inside_the_friction_ellipse() {
        let c = car();
        let slips = |scale: f64| (-40..=40).map(move |i| i as f64 * scale);
        for fz in loads(&c) {
            for gamma in [0.0, 0.05] {
                // Largest pure-slip change of each force, found on a fine sweep.
                let fx_zero = longitudinal_force_pure(&c, fz, 0.0, gamma, 1.0);
                let fy_zero = lateral_force_pure(&c, fz, 0.0, gamma, 1.0);
                let sweep = |f: &dyn Fn(f64) -> f64, zero: f64| {
                    (-20_000..=20_000)
                        .map(|i| (f(i as f64 * 1e-4) - zero).abs())
                        .fold(0.0, f64::max)
                };
                let dx_max = sweep(&|k| longitudinal_force_pure(&c, fz, k, gamma, 1.0), fx_zero);
                let dy_max = sweep(&|a| lateral_force_pure(&c, fz, a, gamma, 1.0), fy_zero);
                for k in slips(0.025) {
                    for a in slips(0.0125) {
                        let (fx, fy) = combined_forces(&c, fz, k, a, gamma, 1.0);
                        let u =
                            ((fx - fx_zero) / dx_max).powi(2) + ((fy - fy_zero) / dy_max).powi(2);
                        assert!(u <= 1.0 + 1e-9, "Fz {fz} κ {k} α {a}: {u}");
                    }
                }
            }
        }
    }

    /// Past the peak of Fx, adding slip angle only takes longitudinal force away.
    #[test]
    fn combining_slips_never_adds_force_along_an_axis_at_large_slip() {
        let c = symmetric();
        let fz = c.fnomin;
        for k in [0.2, 0.5, 1.0] {
            let (pure, _) = combined_forces(&c, fz, k, 0.0, 0.0, 1.0);
            let mut last = pure.abs();
            for a in [0.02, 0.05, 0.1, 0.2, 0.5] {
                let (fx, _) = combined_forces(&c, fz, k, a, 0.0, 1.0);
                assert!(fx.abs() <= last + 1e-9, "κ {k} α {a}: {fx} after {last}");
                last = fx.abs();
            }
        }
    }

    #[test]
    fn combined_is_continuous_through_zero_slip() {
        let c = car();
        let fz = c.fnomin;
        let (fx0, fy0) = combined_forces(&c, fz, 0.0, 0.0, 0.0, 1.0);
        for e in [1e-7, -1e-7] {
            for (k, a) in [(e, 0.0), (0.0, e), (e, e), (e, -e)] {
                let (fx, fy) = combined_forces(&c, fz, k, a, 0.0, 1.0);
                assert!(
                    (fx - fx0).abs() < 0.1 && (fy - fy0).abs() < 0.1,
                    "({k}, {a})"
                );
            }
        }
    }

    #[test]
    fn pod_layout_and_cast() {
        let c = car();
        let words: &[f64] = bytemuck::cast_slice(std::slice::from_ref(&c));
        assert_eq!(words.len(), TIRE_COEFFS_LEN);
        assert_eq!(
            (
                words[0],
                words[4],
                words[TIRE_COEFFS_LEN - 9],
                words[TIRE_COEFFS_LEN - 1]
            ),
            (4000.0, 1.193, 1.0, 9000.0)
        );
        let c32 = c.cast::<f32>();
        let w32: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&c32));
        for (a, b) in words.iter().zip(w32) {
            assert_eq!(*a as f32, *b);
        }
        assert_eq!(bytemuck::bytes_of(&c32).len(), TIRE_COEFFS_LEN * 4);
    }
}
