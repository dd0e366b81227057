// The integrator and Eger's state machine (`src/model/step.rs`): one fixed RK4 step of the vehicle
// in `st`, with the phase switches (lift-off, touch-down, take-off, landing, rollover) checked
// between steps and the outcomes updated from the start-of-step evaluation. The same sequence as
// the Rust, in the same order; the initial state (`initial_state`) is computed by the host with
// the Rust function itself (in f32) and uploaded.

// `RigidView`: the phase-1 configuration seen as one rigid body about the outer contact line P of
// pivot side `s`. Lateral positions are relative to the link line, heights absolute.
struct RigidView {
    r: f32,
    alpha: f32,
    alpha_d: f32,
    theta: f32,
    y_p: f32,
    v_p: f32,
    y_g: f32,
    z_g: f32,
    vy_g: f32,
    vz_g: f32,
    omega_g: f32,
}

// `rigid_view`.
fn rigid_view(y: Dyn, s: f32) -> RigidView {
    let n = axle_count();
    let m_tot = P.total_mass_kg;
    let j = -s;
    // Bodies (sprung first, then the axles): mass, roll inertia, CG lateral and height, CG
    // velocities, roll rate.
    var bm: array<f32, 9>;
    var bi: array<f32, 9>;
    var by: array<f32, 9>;
    var bz: array<f32, 9>;
    var bvy: array<f32, 9>;
    var bvz: array<f32, 9>;
    var bw: array<f32, 9>;
    let ms = P.sprung_mass_kg;
    let es = P.sprung_arm_m;
    let psi = y[S_PHI] + P.sprung_arm_angle_rad;
    let spsi = sin(psi);
    let cpsi = cos(psi);
    bm[0] = ms;
    bi[0] = P.sprung_roll_inertia_kgm2;
    by[0] = -es * spsi;
    bz[0] = P.roll_axis_height_m + y[S_ZS] + es * cpsi;
    bvy[0] = y[S_V] - es * cpsi * y[S_PHI_D];
    bvz[0] = y[S_ZS_D] - es * spsi * y[S_PHI_D];
    bw[0] = y[S_PHI_D];
    var y_p = 0.0;
    var v_p = y[S_V];
    let w_tot = P.total_weight_n;
    // The loops of the contact kernel's path are written out by shader.rs (`unroll_loops_to`):
    // every index of a private array a constant, the arrays kept in registers.
    // @unroll(AXLES)
    for (var i = 0u; i < n; i++) {
        let a = P.axles[i];
        let phu = y[s_phiu(i)];
        let phud = y[s_phiu_d(i)];
        let eu = a.unsprung_arm_m;
        let sphu = sin(phu);
        let cphu = cos(phu);
        bm[i + 1u] = a.unsprung_mass_kg;
        bi[i + 1u] = a.unsprung_roll_inertia_kgm2;
        by[i + 1u] = -eu * sphu;
        bz[i + 1u] = a.roll_centre_height_m + y[s_zu(i)] + eu * cphu;
        bvy[i + 1u] = y[S_V] - eu * cphu * phud;
        bvz[i + 1u] = y[s_zu_d(i)] - eu * sphu * phud;
        bw[i + 1u] = phud;
        let share = (a.static_tire_load_left_n + a.static_tire_load_right_n) / w_tot;
        let hrc = a.roll_centre_height_m;
        let t = a.half_track_m;
        y_p = y_p + share * (j * t * cphu + hrc * sphu);
        v_p = v_p + share * (hrc * cphu - j * t * sphu) * phud;
    }
    var yg = 0.0;
    var zg = 0.0;
    var vyg = 0.0;
    var vzg = 0.0;
    // @unroll(AXLES+1)
    for (var b = 0u; b < n + 1u; b++) {
        yg = yg + bm[b] * by[b];
        zg = zg + bm[b] * bz[b];
        vyg = vyg + bm[b] * bvy[b];
        vzg = vzg + bm[b] * bvz[b];
    }
    yg = yg / m_tot;
    zg = zg / m_tot;
    vyg = vyg / m_tot;
    vzg = vzg / m_tot;
    var theta = 0.0;
    var h_p = 0.0;
    var h_g = 0.0;
    // @unroll(AXLES+1)
    for (var b = 0u; b < n + 1u; b++) {
        let dyg = by[b] - yg;
        let dzg = bz[b] - zg;
        theta = theta + bi[b] + bm[b] * (dyg * dyg + dzg * dzg);
        // Angular momentum about P (on the road), velocities relative to P's lateral motion.
        h_p = h_p + bi[b] * bw[b] + bm[b] * ((by[b] - y_p) * bvz[b] - bz[b] * (bvy[b] - v_p));
        // Angular momentum about G.
        h_g = h_g + bi[b] * bw[b] + bm[b] * (dyg * (bvz[b] - vzg) - dzg * (bvy[b] - vyg));
    }
    let dyp = yg - y_p;
    let r = sqrt(dyp * dyp + zg * zg);
    let alpha = atan2_f(s * dyp, zg);
    let omega = h_p / (theta + m_tot * r * r);
    var rv: RigidView;
    rv.r = r;
    rv.alpha = alpha;
    rv.alpha_d = -s * omega;
    rv.theta = theta;
    rv.y_p = y_p;
    rv.v_p = v_p;
    rv.y_g = yg;
    rv.z_g = zg;
    rv.vy_g = vyg;
    rv.vz_g = vzg;
    rv.omega_g = h_g / theta;
    return rv;
}

// `static_alpha`: static angle of the pivot→CG line for pivot side `s`.
fn static_alpha(s: f32) -> f32 {
    return atan2_f(s * P.total_cg_lateral_m + P.mean_half_track_m, P.total_cg_height_m);
}

// `static_radius`: static distance from the outer contact line of side `s` to the CG, m.
fn static_radius(s: f32) -> f32 {
    let dy = s * P.total_cg_lateral_m + P.mean_half_track_m;
    return sqrt(dy * dy + P.total_cg_height_m * P.total_cg_height_m);
}

// The (last) active wheel line of side `-s` among the body points (`place_free_body`, `land`).
fn wheel_point_of_side(s: f32) -> u32 {
    var k_wheel = 0u;
    for (var k = 0u; k < N_BODY_POINTS; k++) {
        let bp = P.body_points[k];
        if bp.is_wheel > 0.0 && bp.active_ > 0.0 && signum(bp.y_m) == -s {
            k_wheel = k;
        }
    }
    return k_wheel;
}

// `place_free_body`: the free body (static contact geometry) with its wheel line of side `-s` at
// lateral `y_wheel` on the road and the rigid-equivalent roll `Φ = s (α_static − α)`.
fn place_free_body(s: f32, alpha: f32, y_wheel: f32) {
    let phi = s * (static_alpha(s) - alpha);
    let o = fb_tread_offset(phi, wheel_point_of_side(s));
    st.y[S_FB_PHI] = phi;
    st.y[S_FB_Y] = y_wheel - o.x;
    st.y[S_FB_Z] = -o.y;
    clear_body_contacts();
}

// `finished` (run.rs) / the early return of `step`: rolled and not followed, or non-finite.
fn is_finished() -> bool {
    return st.status != 0.0 || (st_phase() == PHASE_ROLLED && P.follow_rollover <= 0.0);
}

// `body_roll`: body roll (rad) of the current state in any phase.
fn body_roll() -> f32 {
    switch st_phase() {
        case PHASE_CONTACT: {
            return st.y[S_PHI];
        }
        case PHASE_LIFTED: {
            return lifted_body_roll(st.y);
        }
        default: {
            return fb_body_roll(st.y);
        }
    }
}

// `roll_rate`: body roll rate (rad/s) of the current state in any phase.
fn roll_rate() -> f32 {
    switch st_phase() {
        case PHASE_CONTACT: {
            return st.y[S_PHI_D];
        }
        case PHASE_LIFTED: {
            return lifted_roll_rate(st.y);
        }
        default: {
            return st.y[S_FB_W];
        }
    }
}

// `update_maneuver`: fishhook reversal once the first steer is held and the roll rate has fallen
// under the threshold.
fn update_maneuver() {
    if u32(P.maneuver_kind) != MK_FISHHOOK || st.maneuver_stage != 0.0 {
        return;
    }
    let t_held = P.steer_start_s + abs(P.swa_amplitude_rad) / P.steer_rate_rps;
    if st.t < t_held {
        return;
    }
    let rate = roll_rate() * signum(P.swa_amplitude_rad);
    if rate < P.fishhook_reversal_roll_rate_rps {
        st.maneuver_stage = 1.0;
        st.maneuver_t_rev = st.t;
    }
}

// `store_curb_approach`: keeps the curb's approach speed while it is in contact, forgets it when
// the contact opens.
fn store_curb_approach(depth: f32, rate: f32) {
    if depth <= 0.0 {
        st.contact_v0[7] = 0.0;
    } else if st.contact_v0[7] == 0.0 {
        st.contact_v0[7] = max(abs(rate), 0.01);
    }
}

// `record_common`: outcome bookkeeping shared by every phase.
fn record_common(t: f32, roll: f32, margin: f32) {
    st.margin = margin;
    st.ltr_max = max_rs(st.ltr_max, abs(st.ltr));
    st.roll_max = max_rs(st.roll_max, abs(roll));
    st.ay_max = max_rs(st.ay_max, abs(st.ay));
    if st.boundary_t < 0.0 && margin < 0.0 {
        st.boundary_t = t;
    }
}

// The by-products of the last `evaluate` (steering, the phase's auxiliary outputs), read by
// `record_evaluation` after the start-of-step evaluation.
var<private> EV_SWA: f32;
var<private> EV_AUX: Aux;
var<private> EV_LAUX: LiftedAux;
// The curb approach speed the last lifted `evaluate` used (`LiftedRecord` in step.rs).
var<private> EV_CURB_V0: f32;
var<private> EV_FB_AY: f32;

// `evaluate` in road contact.
fn evaluate_contact(y: Dyn, delta1: f32, curb_v0: f32) -> Dyn {
    var aux: Aux;
    let dy = contact_derivs(y, delta1, curb_v0, &aux);
    EV_AUX = aux;
    return dy;
}

// `evaluate` with one side lifted.
fn evaluate_lifted(y: Dyn, delta1: f32, curb_v0: f32) -> Dyn {
    var aux: LiftedAux;
    let dy = lifted_derivs(y, delta1, curb_v0, &aux);
    EV_LAUX = aux;
    EV_CURB_V0 = curb_v0;
    return dy;
}

// `evaluate`: the derivatives of the current phase at (t, y); keeps their by-products for
// `record_evaluation`. The contact kernel (`CONTACT_ONLY`) runs in road contact only.
fn evaluate(t: f32, y: Dyn) -> Dyn {
    let swa = steering_wheel_angle(t, st.maneuver_stage, st.maneuver_t_rev);
    EV_SWA = swa;
    let delta1 = road_wheel_angle(swa);
    let curb_v0 = st.contact_v0[7];
    if CONTACT_ONLY {
        return evaluate_contact(y, delta1, curb_v0);
    }
    if LIFTED_ONLY {
        return evaluate_lifted(y, delta1, curb_v0);
    }
    switch st_phase() {
        case PHASE_CONTACT: {
            return evaluate_contact(y, delta1, curb_v0);
        }
        case PHASE_LIFTED: {
            return evaluate_lifted(y, delta1, curb_v0);
        }
        default: {
            var ay = 0.0;
            let dy = freebody_derivs(y, &ay);
            EV_FB_AY = ay;
            return dy;
        }
    }
}

// The recording of a start-of-step evaluation in road contact.
fn record_contact(t: f32, y: Dyn, swa: f32) {
    let aux = EV_AUX;
    st.swa = swa;
    st.ay = aux.ay;
    st.ltr = aux.ltr;
    st.fz = aux.fz;
    store_curb_approach(aux.curb_depth, aux.curb_rate);
    let n = axle_count();
    if st.lift_off_t < 0.0 {
        var any_off = false;
        // @unroll(2*AXLES)
        for (var k = 0u; k < 2u * n; k++) {
            any_off = any_off || aux.fz[k] <= 0.0;
        }
        if any_off {
            st.lift_off_t = t;
        }
    }
    let s = select(-1.0, 1.0, y[S_PHI] >= 0.0);
    let rv = rigid_view(y, s);
    let wc = critical_roll_rate(P.total_mass_kg, rv.theta, rv.r, P.gravity_mps2, rv.alpha);
    record_common(t, y[S_PHI], wc + rv.alpha_d);
}

// The recording of a start-of-step evaluation with one side lifted.
fn record_lifted(t: f32, y: Dyn, swa: f32) {
    let aux = EV_LAUX;
    st.swa = swa;
    st.ay = aux.ay;
    // All load on the pivot side: right side (s = +1) => LTR = +1.
    st.ltr = st.pivot_side;
    let n = axle_count();
    // @unroll-lifted(AXLES)
    for (var i = 0u; i < n; i++) {
        if st.pivot_side > 0.0 {
            st.fz[2u * i] = 0.0;
            st.fz[2u * i + 1u] = aux.fz_axle[i];
        } else {
            st.fz[2u * i] = aux.fz_axle[i];
            st.fz[2u * i + 1u] = 0.0;
        }
    }
    store_curb_approach(aux.curb_depth, aux.curb_rate);
    st._pad[0] = aux.normal; // `y_normal_store`
    let wc = critical_roll_rate(
        P.total_mass_kg,
        st.pivot_inertia,
        st.pivot_radius_m,
        P.gravity_mps2,
        y[S_ALPHA],
    );
    record_common(t, lifted_body_roll(y), wc + y[S_ALPHA_D]);
}

// The recording half of the Rust `evaluate` with `record`: the run's outcomes and trace fields
// from the start-of-step evaluation at (t, y) (just made by `evaluate`). Kept out of the stage
// loop of `step`, which runs it once (a SIMD software driver runs every branch of that loop on
// each of its four trips).
fn record_evaluation(t: f32, y: Dyn) {
    let swa = EV_SWA;
    if CONTACT_ONLY {
        record_contact(t, y, swa);
        return;
    }
    if LIFTED_ONLY {
        record_lifted(t, y, swa);
        return;
    }
    switch st_phase() {
        case PHASE_CONTACT: {
            record_contact(t, y, swa);
        }
        case PHASE_LIFTED: {
            record_lifted(t, y, swa);
        }
        default: {
            let ay = EV_FB_AY;
            let cc = fb_curb_contact(y);
            store_curb_approach(cc.x, cc.y);
            st.swa = swa;
            st.ay = ay;
            st.fz = array<f32, N_FZ>();
            let phi = y[S_FB_PHI];
            let roll = fb_body_roll(y);
            st.fb_roll_max = max_rs(st.fb_roll_max, abs(roll));
            // Side-specific: the static tip angle and radius of the side the body leans to.
            let s = select(-1.0, 1.0, phi >= 0.0);
            let alpha = static_alpha(s) - s * phi;
            let wc = critical_roll_rate(
                P.total_mass_kg,
                P.rigid_roll_inertia_kgm2,
                static_radius(s),
                P.gravity_mps2,
                alpha,
            );
            record_common(t, roll, wc - s * y[S_FB_W]);
        }
    }
}

// The deflection a lifted-side tire keeps at touch-down (`touch_down`, step.rs): pressed in, its
// own; clear, its gap closed by the overshoot past α_td (about P, `t_i + t̄` away) up to touching.
fn touch_down_gap(i: u32, lifted_left: bool, over: f32) -> f32 {
    let d = tire_deflection(st.y, i, lifted_left);
    let lever = P.axles[i].half_track_m + P.mean_half_track_m;
    return max(d, min(d + over * lever, 0.0));
}

// `touch_down`: lifted -> contact. The locked configuration is still in the phase-1 slots; it is
// moved rigidly (`freeze_landed_configuration`; kept when N <= 0) so that the loaded side's tires
// carry the pivot's normal force N of the start-of-step evaluation (`st._pad[0]`) while the
// lifted side's deepest tire keeps its deflection (`touch_down_gap`), then given the velocities
// of the rigid rotation about the pivot of the moved configuration (the inverse of the lift-off
// map).
fn touch_down() {
    let s = st.pivot_side;
    let n_pivot = st._pad[0];
    if n_pivot > 0.0 {
        let lifted_left = s > 0.0;
        let over = st.y[S_ALPHA] - st.pivot_alpha_touch;
        var gap = touch_down_gap(0u, lifted_left, over);
        for (var i = 1u; i < axle_count(); i++) {
            gap = max(gap, touch_down_gap(i, lifted_left, over));
        }
        _ = freeze_landed_configuration(s, n_pivot, 0.0, gap);
    }
    let omega = -s * st.y[S_ALPHA_D];
    let j = -s;
    let w_tot = P.total_weight_n;
    let n = axle_count();
    var y_p = 0.0;
    var lever = 0.0;
    for (var i = 0u; i < n; i++) {
        let a = P.axles[i];
        let phu = st.y[s_phiu(i)];
        let share = (a.static_tire_load_left_n + a.static_tire_load_right_n) / w_tot;
        let hrc = a.roll_centre_height_m;
        let t = a.half_track_m;
        y_p = y_p + share * (j * t * cos(phu) + hrc * sin(phu));
        lever = lever + share * (hrc * cos(phu) - j * t * sin(phu));
    }
    let vp = st.y[S_V];
    st.y[S_Y] = st.y[S_Y] - y_p;
    st.y[S_V] = vp - omega * lever;
    st.y[S_PHI_D] = omega;
    st.y[S_ZS_D] = -omega * y_p;
    st.y[S_TH_D] = 0.0;
    for (var i = 0u; i < n; i++) {
        st.y[s_phiu_d(i)] = omega;
        st.y[s_zu_d(i)] = -omega * y_p;
    }
    st.phase = f32(PHASE_CONTACT);
}

// Clears the approach speeds of the free-body points (`contact_v0[..7]`; slot 7 is the curb's).
fn clear_body_contacts() {
    for (var k = 0u; k < 7u; k++) {
        st.contact_v0[k] = 0.0;
    }
}

// `to_free_body_from_contact`: both sides off, or a fixed rollover angle reached in contact;
// nothing impulsive acts, so the CG keeps its velocity and the body its angular momentum about the
// CG. `s` is the side of the roll and `rv` the rigid view about it (computed by the caller).
fn to_free_body_from_contact(s: f32, rv: RigidView) {
    let y_link = st.y[S_Y];
    place_free_body(s, rv.alpha, y_link + rv.y_p);
    st._pad[1] = s * (rv.alpha - static_alpha(s)); // `fb_roll_offset_store`
    st.y[S_FB_Y] = y_link + rv.y_g;
    st.y[S_FB_Z] = rv.z_g;
    st.y[S_FB_VY] = rv.vy_g;
    st.y[S_FB_VZ] = rv.vz_g;
    st.y[S_FB_W] = rv.omega_g;
}

// `to_free_body_from_lifted`: take-off or rollover; the body at its rigid-equivalent roll with the
// pivot wheel line where the pivot was, moving as the pivot did, turning at the lifted rate.
fn to_free_body_from_lifted() {
    let s = st.pivot_side;
    let al = st.y[S_ALPHA];
    let ald = st.y[S_ALPHA_D];
    let y_pivot = st.y[S_Y];
    let vp = st.y[S_V];
    place_free_body(s, al, y_pivot);
    st._pad[1] = s * (st.pivot_alpha_touch - static_alpha(s)); // `fb_roll_offset_store`
    // The placed wheel point at (y_k, z_k) from the CG moves at (V_P, 0).
    let o = fb_tread_offset(st.y[S_FB_PHI], wheel_point_of_side(s));
    let w = -s * ald;
    st.y[S_FB_VY] = vp + w * o.y;
    st.y[S_FB_VZ] = -w * o.x;
    st.y[S_FB_W] = w;
}

// `freeze_landed_configuration` (step.rs): the frozen phase-1 configuration moved rigidly (every
// roll by dφ, every heave by dz) so that the loaded side's tires carry `force` in total and the
// other side's `force_other` (0: its deepest tire just touches); Newton on dφ, dz(dφ) in closed
// form or by Newton. Returns dφ.
const LANDING_CONFIG_ITERATIONS: u32 = 6u;

fn moved_configuration(y: Dyn, d_phi: f32, d_z: f32) -> Dyn {
    var m = y;
    m[S_PHI] = m[S_PHI] + d_phi;
    m[S_ZS] = m[S_ZS] + d_z;
    for (var i = 0u; i < axle_count(); i++) {
        m[s_phiu(i)] = m[s_phiu(i)] + d_phi;
        m[s_zu(i)] = m[s_zu(i)] + d_z;
    }
    return m;
}

// d(deflection)/d(dφ) of axle i's tires on side j: −(j t cos φ_u − e_u sin φ_u).
fn deflection_roll_slope(y: Dyn, i: u32, j: f32) -> f32 {
    let a = P.axles[i];
    let phu = y[s_phiu(i)];
    return -(j * a.half_track_m * cos(phu) - a.unsprung_arm_m * sin(phu));
}

// dz giving the other side its load `force_other` (0: its deepest tire at deflection `gap`), and
// its rate in dφ (Newton on the convex, piecewise linear load from where every tire is pressed in).
fn landing_heave(y: Dyn, lifted_left: bool, j_in: f32, force_other: f32, k_side: f32, gap: f32) -> vec2<f32> {
    var dz = tire_deflection(y, 0u, lifted_left);
    var ddz = deflection_roll_slope(y, 0u, j_in);
    var d_min = dz;
    for (var i = 1u; i < axle_count(); i++) {
        let d = tire_deflection(y, i, lifted_left);
        if d > dz {
            dz = d;
            ddz = deflection_roll_slope(y, i, j_in);
        }
        d_min = min(d_min, d);
    }
    dz = dz - gap;
    if force_other > 0.0 {
        dz = d_min - force_other / k_side;
        for (var it = 0u; it < LANDING_CONFIG_ITERATIONS; it++) {
            var f = -force_other;
            var k_act = 0.0;
            var ks = 0.0;
            for (var i = 0u; i < axle_count(); i++) {
                let a = P.axles[i];
                let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
                let d = tire_deflection(y, i, lifted_left) - dz;
                if d > 0.0 {
                    f = f + k * d;
                    k_act = k_act + k;
                    ks = ks + k * deflection_roll_slope(y, i, j_in);
                }
            }
            if k_act > 0.0 {
                dz = dz + f / k_act;
                ddz = ks / k_act;
            }
        }
    }
    return vec2<f32>(dz, ddz);
}

fn freeze_landed_configuration(s: f32, force: f32, force_other: f32, gap: f32) -> f32 {
    let n = axle_count();
    let lifted_left = s > 0.0;
    let j_in = s;
    let j_out = -s;
    var k_side = 0.0;
    for (var i = 0u; i < n; i++) {
        k_side = k_side + P.axles[i].tire_vertical_stiffness_npm * P.axles[i].tires_per_side;
    }
    let y0 = st.y;
    var d_phi = 0.0;
    for (var it = 0u; it < LANDING_CONFIG_ITERATIONS; it++) {
        let h = landing_heave(moved_configuration(y0, d_phi, 0.0), lifted_left, j_in, force_other, k_side, gap);
        let yz = moved_configuration(y0, d_phi, h.x);
        var g = -force;
        var gp = 0.0;
        for (var i = 0u; i < n; i++) {
            let a = P.axles[i];
            let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
            let d = tire_deflection(yz, i, !lifted_left);
            if d > 0.0 {
                g = g + k * d;
                gp = gp + k * (deflection_roll_slope(yz, i, j_out) - h.y);
            }
        }
        if gp == 0.0 {
            gp = s * 2.0 * P.mean_half_track_m * k_side;
        }
        d_phi = d_phi - g / gp;
    }
    let h = landing_heave(moved_configuration(y0, d_phi, 0.0), lifted_left, j_in, force_other, k_side, gap);
    st.y = moved_configuration(y0, d_phi, h.x);
    return d_phi;
}

// `land`: free body -> lifted. Wheel line `-s` has landed and settled (`landing_settled`, in
// `switch_lifted_or_airborne`): the normal-impulse map at P (docs/model.md (1.7)). The frozen
// phase-1 configuration is moved to the one the landing actually has
// (`freeze_landed_configuration`); `α_td` maps the lifted pose onto its roll, camber and curb points.
fn land(s: f32) {
    let m = P.total_mass_kg;
    let theta = P.rigid_roll_inertia_kgm2;
    let pt = fb_point(st.y, wheel_point_of_side(s));
    let py = pt.x;
    let pz = pt.y;
    let yg = st.y[S_FB_Y];
    let zg = st.y[S_FB_Z];
    let vy = st.y[S_FB_VY];
    let vz = st.y[S_FB_VZ];
    let w = st.y[S_FB_W];
    let rho_y = yg - py;
    let rho_z = zg - pz;
    let r = sqrt(rho_y * rho_y + rho_z * rho_z);
    let alpha = atan2_f(s * rho_y, rho_z);
    let omega = (theta * w + m * rho_y * vz) / (theta + m * rho_y * rho_y);
    let v_p = vy + omega * rho_z;
    let offset = st._pad[1];
    let roll = fb_body_roll(st.y);
    // The other wheel line's spring force (0 while it is clear of the road).
    let pt_other = fb_point(st.y, wheel_point_of_side(-s));
    let d_phi = freeze_landed_configuration(s, wheel_line_normal(-pz, 0.0), wheel_line_normal(-pt_other.y, 0.0), 0.0);
    st.pivot_side = s;
    st.pivot_radius_m = r;
    st.pivot_inertia = theta;
    st.pivot_alpha_touch = alpha + s * (st.y[S_FB_PHI] + offset - d_phi);
    st.pivot_alpha0 = alpha;
    st.pivot_body_roll0 = roll;
    st.y[S_ALPHA] = alpha;
    st.y[S_ALPHA_D] = -s * omega;
    st.y[S_Y] = py;
    st.y[S_V] = v_p;
    st.phase = f32(PHASE_LIFTED);
}

// step.rs `LANDING_FORCE_TOLERANCE`, `LANDING_REST_SPEED`.
const LANDING_FORCE_TOLERANCE: f32 = 0.05;
const LANDING_REST_SPEED: f32 = 0.01;

// `wheel_leaves`: whether the free body's wheel line of side `-s` accelerates up.
fn wheel_leaves(s: f32) -> bool {
    var ay = 0.0;
    let dy = freebody_derivs(st.y, &ay);
    return fb_wheel_accel_z(st.y, dy, wheel_point_of_side(s)) > 0.0;
}

// `mark_rolled` (closure of `switch_phase`).
fn mark_rolled(t: f32) {
    st.phase = f32(PHASE_ROLLED);
    if st.rollover_t < 0.0 {
        st.rollover_t = t;
    }
}

// Whether a lifted vehicle has tipped over (its switch to the free body, rolled).
fn lifted_tipped(fixed_angle: bool) -> bool {
    if fixed_angle {
        return abs(lifted_body_roll(st.y)) >= P.rollover_angle_rad;
    }
    return st.y[S_ALPHA] <= 0.0;
}

// The lifted kernel's switch check (`LIFTED_ONLY`): whether `switch_lifted_or_airborne` may switch
// a lifted vehicle at this step, from the start-of-step evaluation alone. Each of its cases counts
// as a switch before its finer test — a take-off whose free body may not leave, a recording that
// changed the curb approach speed — so a step it lets pass is one the whole kernel would not
// switch either.
fn lifted_switch_possible(fixed_angle: bool) -> bool {
    let laux = EV_LAUX;
    return lifted_tipped(fixed_angle) || EV_CURB_V0 != st.contact_v0[7]
        || (laux.painleve > 0.0 && st.y[S_V] != 0.0) || st._pad[0] < 0.0
        || (st.y[S_ALPHA] >= st.pivot_alpha_touch && st.y[S_ALPHA_D] > 0.0);
}

// The lifted and airborne cases of `switch_phase`, in the Rust order per phase, sharing one call
// site of the lifted derivatives (the lifted phase's Painlevé check, the airborne phase's landing
// check) and one of the free-body derivatives per order of use: a SIMD software driver (lavapipe)
// runs every branch under a lane mask, so each call site costs every vehicle a whole evaluation.
fn switch_lifted_or_airborne(t: f32, fixed_angle: bool) -> bool {
    let lifted = st_phase() == PHASE_LIFTED;
    var s_land = 0.0;
    var f_wheel = 0.0;
    var saved: State;
    if lifted {
        if lifted_tipped(fixed_angle) {
            to_free_body_from_lifted();
            mark_rolled(t);
            return true;
        }
    } else {
        let phi = st.y[S_FB_PHI];
        let s = select(-1.0, 1.0, phi >= 0.0);
        var tipped: bool;
        if fixed_angle {
            tipped = abs(fb_body_roll(st.y)) >= P.rollover_angle_rad;
        } else {
            tipped = s * phi >= static_alpha(s);
        }
        if tipped {
            mark_rolled(t);
            return true;
        }
        // Compliant landing (`landing_settled` in step.rs): the tires carry the impact; the rigid
        // pivot takes over once wheel line `-side` is pressed into the road at a turning point of
        // its deflection (|v_n| <= max(v0, |a_n| dt)) with its tire force within the tolerance of
        // the pivot's normal force after `land`; else `st` is restored.
        let side = fb_wheel_contact(st.y);
        if side == 0.0 {
            return false;
        }
        s_land = -side;
        let k = wheel_point_of_side(s_land);
        let pt = fb_point(st.y, k);
        let depth = -pt.y;
        let vz = pt.w;
        if depth <= 0.0 {
            return false;
        }
        var ay = 0.0;
        let dy = freebody_derivs(st.y, &ay);
        let az = fb_wheel_accel_z(st.y, dy, k);
        if abs(vz) > max(abs(az) * P.dt_s, LANDING_REST_SPEED) {
            return false;
        }
        f_wheel = wheel_line_normal(depth, -vz);
        saved = st;
        land(s_land);
    }
    // Lifted: sliding without a consistent solution (the impact of the rigid limit sticks P),
    // read from the start-of-step evaluation of this state unless its recording changed the
    // curb approach speed (`LiftedRecord` in step.rs). Airborne: the pivot's normal force after
    // `land`.
    var laux = EV_LAUX;
    if !lifted || EV_CURB_V0 != st.contact_v0[7] {
        let swa = steering_wheel_angle(st.t, st.maneuver_stage, st.maneuver_t_rev);
        let ldy = lifted_derivs(st.y, road_wheel_angle(swa), st.contact_v0[7], &laux);
    }
    if !lifted {
        let n = laux.normal;
        if n > 0.0 && abs(f_wheel - n) <= LANDING_FORCE_TOLERANCE * n {
            return true;
        }
        st = saved;
        return false;
    }
    if laux.painleve > 0.0 && st.y[S_V] != 0.0 {
        sticking_impact();
        return true;
    }
    // Take-off: N < 0 and, mapped to the free body, the pivot wheel line accelerates up.
    if st._pad[0] < 0.0 {
        saved = st;
        let s = st.pivot_side;
        to_free_body_from_lifted();
        if wheel_leaves(s) {
            st.phase = f32(PHASE_AIRBORNE);
            return true;
        }
        st = saved;
    }
    if st.y[S_ALPHA] >= st.pivot_alpha_touch && st.y[S_ALPHA_D] > 0.0 {
        touch_down();
        return true;
    }
    return false;
}

// What `switch_phase` does to a vehicle in road contact (`contact_switch`).
const CS_NONE: u32 = 0u;
const CS_ROLLED: u32 = 1u;
const CS_AIRBORNE: u32 = 2u;
const CS_LIFT: u32 = 3u;

// The switch out of road contact the start-of-step evaluation calls for, decided as the Rust
// `switch_phase` decides it, with the side `s` and the rigid view about it the switch applies.
// The contact kernel only asks whether there is one (it hands the step to the whole kernel).
struct ContactSwitch {
    kind: u32,
    s: f32,
    rv: RigidView,
}

fn contact_switch(fixed_angle: bool) -> ContactSwitch {
    var none: ContactSwitch;
    none.kind = CS_NONE;
    let n = axle_count();
    var left_up = true;
    var right_up = true;
    // A side is off when every tire of it carries no load and is clear of the road.
    // @unroll(AXLES)
    for (var i = 0u; i < n; i++) {
        left_up = left_up && st.fz[2u * i] <= 0.0 && tire_deflection(st.y, i, true) <= 0.0;
        right_up = right_up && st.fz[2u * i + 1u] <= 0.0
            && tire_deflection(st.y, i, false) <= 0.0;
    }
    let rolled = fixed_angle && abs(st.y[S_PHI]) >= P.rollover_angle_rad;
    // The curb holds the vehicle in road contact: no rigid reduction while it touches;
    // the tip criterion is judged on the rigid view meanwhile.
    if !rolled && (left_up || right_up) && st.contact_v0[7] > 0.0 {
        let sr = select(-1.0, 1.0, st.y[S_PHI] >= 0.0);
        if !fixed_angle {
            let rvr = rigid_view(st.y, sr);
            if rvr.alpha <= 0.0 {
                return ContactSwitch(CS_ROLLED, sr, rvr);
            }
        }
        return none;
    }
    let airborne = left_up && right_up;
    if !rolled && !airborne && !(left_up || right_up) {
        return none;
    }
    // One rigid view serves every branch: the free body takes the side of the roll, the
    // lifted phase the side that stayed down (as `to_free_body_from_contact` and the lift
    // branch of the Rust choose them).
    var s: f32;
    if rolled || airborne {
        s = select(-1.0, 1.0, st.y[S_PHI] >= 0.0);
    } else {
        s = select(-1.0, 1.0, left_up);
    }
    let rv = rigid_view(st.y, s);
    if rolled {
        return ContactSwitch(CS_ROLLED, s, rv);
    }
    if airborne {
        return ContactSwitch(CS_AIRBORNE, s, rv);
    }
    // Falling back onto the side that is off: no lift-off (rule (iii)), see the Rust.
    if rv.alpha_d > 0.0 {
        return none;
    }
    return ContactSwitch(CS_LIFT, s, rv);
}

// `switch_phase`: applies at most one phase switch from the start-of-step evaluation; true if it
// switched.
fn switch_phase() -> bool {
    let t = st.t;
    let fixed_angle = P.rollover_angle_rad > 0.0;
    switch st_phase() {
        case PHASE_CONTACT: {
            let cs = contact_switch(fixed_angle);
            switch cs.kind {
                case CS_ROLLED, CS_AIRBORNE: {
                    to_free_body_from_contact(cs.s, cs.rv);
                    if cs.kind == CS_ROLLED {
                        mark_rolled(t);
                    } else {
                        st.phase = f32(PHASE_AIRBORNE);
                    }
                    return true;
                }
                case CS_LIFT: {
                    let rv = cs.rv;
                    st.pivot_side = cs.s;
                    st.pivot_radius_m = rv.r;
                    st.pivot_inertia = rv.theta;
                    st.pivot_alpha0 = rv.alpha;
                    st.pivot_alpha_touch = rv.alpha;
                    st.pivot_body_roll0 = st.y[S_PHI];
                    st.y[S_ALPHA] = rv.alpha;
                    st.y[S_ALPHA_D] = rv.alpha_d;
                    st.y[S_Y] = st.y[S_Y] + rv.y_p;
                    st.y[S_V] = rv.v_p;
                    st.phase = f32(PHASE_LIFTED);
                    return true;
                }
                default: {
                    return false;
                }
            }
        }
        case PHASE_LIFTED, PHASE_AIRBORNE: {
            return switch_lifted_or_airborne(t, fixed_angle);
        }
        default: {
            return false;
        }
    }
}

// Set by the contact kernel's `step` when the step switches out of road contact: the step is left
// unfinished, for the kernel loop to undo and hand to the whole kernel (`integrate.wgsl`).
var<private> HANDED_OVER: bool;

// `step`: advances the vehicle in `st` by one time step `P.dt_s`. Frozen runs return at once.
//
// The Rust calls `evaluate` five times in a row (k1, k1 again after a phase switch, k2, k3, k4);
// here one call site runs in a loop over the stages, so the kernel holds one copy of the model
// (compile time and code size), with the same evaluations in the same order and the same
// arithmetic per slot (`dyn_axpy`, `dyn_add`, `dyn_rk4` are the Rust loops, unrolled).
//
// The phase switch (`switch_phase`, as costly as an evaluation: it holds the lifted and free-body
// derivatives of the take-off, Painlevé and landing checks) sits outside the stage loop, in an
// outer loop that runs the stage loop twice: stage 0 (k1), then the switch check, then stages 1–3
// (or stage 0 again after a switch). A SIMD software driver (lavapipe) runs every branch of a
// loop body on every trip under a lane mask, so inside the stage loop the check cost four times
// per step; out here it runs twice (the second trip masked).
fn step() {
    if is_finished() {
        return;
    }
    let dt = P.dt_s;
    let t = st.t;
    update_maneuver();
    let half = 0.5;
    let h = half * dt;
    var y0: Dyn;
    var k1: Dyn;
    var k23: Dyn; // k2, then k2 + k3
    var yt = st.y;
    var tt = t;
    var stage = 0u;
    var switched = false;
    loop {
        loop {
            let k = evaluate(tt, yt);
            if stage == 0u {
                k1 = k;
                break;
            } else if stage == 1u {
                k23 = k;
                yt = dyn_axpy(y0, h, k);
                tt = t + half * dt;
            } else if stage == 2u {
                k23 = dyn_add(k23, k);
                yt = dyn_axpy(y0, dt, k);
                tt = t + dt;
            } else {
                st.y = dyn_rk4(y0, dt / 6.0, k1, k23, k);
                break;
            }
            stage = stage + 1u;
        }
        if stage == 3u {
            break;
        }
        // Stage 0 evaluated: record it.
        record_evaluation(tt, yt);
        if CONTACT_ONLY {
            // The contact kernel: a switch out of road contact is the whole kernel's step.
            if contact_switch(P.rollover_angle_rad > 0.0).kind != CS_NONE {
                HANDED_OVER = true;
                return;
            }
        } else if LIFTED_ONLY {
            // The lifted kernel: so is any step that may switch out of the lifted phase.
            if lifted_switch_possible(P.rollover_angle_rad > 0.0) {
                HANDED_OVER = true;
                return;
            }
        } else if !switched {
            if switch_phase() {
                // Evaluate again at the same time in the new phase (records again).
                switched = true;
                yt = st.y;
                continue;
            }
        }
        if is_finished() {
            return;
        }
        y0 = st.y;
        yt = dyn_axpy(y0, h, k1);
        tt = t + half * dt;
        stage = 1u;
    }
    st.steps = st.steps + 1.0;
    st.t = st.steps * dt;
    if !dyn_is_finite(st.y) {
        st.status = f32(STATUS_NON_FINITE);
        st.non_finite_t = st.t;
    } else if dyn_diverged(st.y) {
        st.status = f32(STATUS_DIVERGED);
        st.non_finite_t = st.t;
    }
    if !CONTACT_ONLY && !LIFTED_ONLY && (st_phase() == PHASE_AIRBORNE || st_phase() == PHASE_ROLLED) {
        fb_update_contacts();
        record_ground_contacts();
    }
}

// `record_ground_contacts`: first flight, first landing on a wheel after a flight, first body /
// roll-cage contact, first roof / roll-cage contact, at the end of a free-body step.
fn record_ground_contacts() {
    var wheel = false;
    var body = false;
    var cage = false;
    for (var k = 0u; k < N_BODY_POINTS; k++) {
        let bp = P.body_points[k];
        if bp.active_ <= 0.0 {
            continue;
        }
        let touching = fb_point(st.y, k).y < 0.0;
        if bp.is_wheel > 0.0 {
            wheel = wheel || touching;
        } else {
            body = body || touching;
            cage = cage || (touching && k >= FIRST_ROOF_POINT);
        }
    }
    let t = st.t;
    if st.flight_t < 0.0 && !wheel && !body {
        st.flight_t = t;
    }
    if st.flight_t >= 0.0 && st.wheel_contact_t < 0.0 && wheel {
        st.wheel_contact_t = t;
    }
    if st.body_contact_t < 0.0 && body {
        st.body_contact_t = t;
    }
    if st.cage_contact_t < 0.0 && cage {
        st.cage_contact_t = t;
    }
}
