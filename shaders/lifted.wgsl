// Phase 2, one side lifted (`src/model/lifted.rs`; Eger & Kiencke 2000, eq. 11–24): the vehicle,
// its suspension locked as at lift-off, rotates as one rigid body about the outer tire contact
// line P; α is the angle of P→G from the vertical (positive inboard), r = |PG|, s the pivot side.
//
//   (Θ + M r² sin²α) α̈ = M g r sin α − M r² sin α cos α α̇² − r cos α · sF   (slide)
//   (Θ + M r²) α̈ = M g r sin α − s M u r · r cos α + s h_c F_c               (stick, hinge)

// lifted.rs `LiftedAux`.
struct LiftedAux {
    normal: f32,
    ay: f32,
    fz_axle: array<f32, MAX_AXLES>,
    curb_depth: f32,
    curb_rate: f32,
    stick: f32,
    painleve: f32,
}

// Outputs of `outer_tires`.
struct OuterTires {
    fx: f32,
    fy: f32,
    mz: f32,
    cap: f32,
    adhesion: f32,
}

// `axle_share`: axle `i`'s share of the static weight.
fn axle_share(i: u32) -> f32 {
    let a = P.axles[i];
    return (a.static_tire_load_left_n + a.static_tire_load_right_n) / P.total_weight_n;
}

// `outer_tires`: tire forces of the loaded side at pivot load `normal`, the per-axle loads written
// to `fz_axle`; adhesion 1 when every tire's slip is on the rising branch of its curve. The
// capacity and the adhesion only with `hinge` (the hinge's test reads them at its load alone),
// else 0 and 1.
fn outer_tires(
    y: Dyn,
    delta1: f32,
    fdrive: f32,
    normal: f32,
    fz_axle: ptr<function, array<f32, MAX_AXLES>>,
    hinge: bool,
) -> OuterTires {
    let s = st.pivot_side;
    let j = -s; // the side that carries the load: right (j = −1) when s = +1
    let u = y[S_U];
    let vp = y[S_V];
    let yaw = y[S_R];
    let nn = max(normal, 0.0);
    var fx_sum = 0.0;
    var fy_sum = 0.0;
    var mz = 0.0;
    var cap = 0.0;
    var adhesion = 1.0;
    let n = axle_count();
    // @unroll-lifted(AXLES)
    for (var i = 0u; i < n; i++) {
        let a = P.axles[i];
        let fz = nn * axle_share(i);
        (*fz_axle)[i] = fz;
        var steer = 0.0;
        if a.ackermann_ratio != 0.0 {
            steer = axle_steer(a.ackermann_ratio, delta1);
        }
        let sd = sin(steer);
        let cd = cos(steer);
        let t = a.half_track_m;
        let vx = u - j * t * yaw;
        let vy = vp + a.x_m * yaw;
        let vxw = vx * cd + vy * sd;
        let vyw = -vx * sd + vy * cd;
        let alpha = atan2_f(vyw, max(abs(vxw), SLIP_SPEED_MIN));
        let roll_res = P.rolling_resistance * fz * signum(vxw);
        let fxw_cmd = 0.5 * a.drive_share * fdrive - roll_res;
        // Camber of the loaded tires: the body's roll relative to the road.
        let gamma = y[s_phiu(i)] + s * (st.pivot_alpha_touch - y[S_ALPHA]);
        let fw = tire_forces(j, a.tires_per_side, fz, alpha, gamma, fxw_cmd);
        if hinge {
            cap = cap + lateral_capacity(a.tires_per_side, fz, fxw_cmd);
            if !lateral_rising(fz / a.tires_per_side, j * alpha, j * gamma, P.road_friction_scale) {
                adhesion = 0.0;
            }
        }
        let fx = fw.x * cd - fw.y * sd;
        let fy = fw.x * sd + fw.y * cd;
        fx_sum = fx_sum + fx;
        fy_sum = fy_sum + fy;
        mz = mz + a.x_m * fy - j * t * fx;
    }
    var o: OuterTires;
    o.fx = fx_sum;
    o.fy = fy_sum;
    o.mz = mz;
    o.cap = cap;
    o.adhesion = adhesion;
    return o;
}

// `contact_offset`: lateral offset of axle `i`'s contact point of side `j` from the pivot (their
// load-weighted mean) in the frozen phase-1 configuration, m.
fn contact_point_y(y: Dyn, j: f32, k: u32) -> f32 {
    let a = P.axles[k];
    let phu = y[s_phiu(k)];
    return j * a.half_track_m * cos(phu) + a.roll_centre_height_m * sin(phu);
}
fn contact_offset(y: Dyn, j: f32, i: u32) -> f32 {
    var mean = 0.0;
    let n = axle_count();
    // @unroll-lifted(AXLES)
    for (var k = 0u; k < n; k++) {
        mean = mean + axle_share(k) * contact_point_y(y, j, k);
    }
    return contact_point_y(y, j, i) - mean;
}

// Outputs of `lifted_curb`.
struct LiftedCurb {
    fc: f32,
    hc_fc: f32,
    mz: f32,
    depth: f32,
    rate: f32,
}

// `curb`: the curb law of the lifted phase, per axle at the wheel point at curb height rotated
// with the body, with yaw.
fn lifted_curb(y: Dyn, curb_v0: f32) -> LiftedCurb {
    let s = st.pivot_side;
    let j = -s;
    var o: LiftedCurb;
    o.fc = 0.0;
    o.hc_fc = 0.0;
    o.mz = 0.0;
    o.depth = 0.0;
    o.rate = 0.0;
    if P.curb_active <= 0.0 || signum(P.curb_y_m) != j {
        return o;
    }
    let hc = P.curb_height_m;
    let n = axle_count();
    // @unroll-lifted(AXLES)
    for (var i = 0u; i < n; i++) {
        let a = P.axles[i];
        let ang = y[s_phiu(i)] + s * (st.pivot_alpha_touch - y[S_ALPHA]);
        let sn = sin(ang);
        let cs = cos(ang);
        let y_q = y[S_Y] + contact_offset(y, j, i) + a.x_m * y[S_PSI] - hc * sn;
        let v_q = y[S_V] + a.x_m * y[S_R] + s * hc * cs * y[S_ALPHA_D];
        let depth = j * (y_q - P.curb_y_m);
        let depth_d = j * v_q;
        let f = -j * lankarani_nikravesh(
            P.curb_stiffness,
            P.curb_exponent,
            P.curb_restitution,
            depth,
            depth_d,
            curb_v0,
        );
        if depth > o.depth {
            o.depth = depth;
            o.rate = depth_d;
        }
        o.fc = o.fc + f;
        o.hc_fc = o.hc_fc + hc * cs * f;
        o.mz = o.mz + a.x_m * f;
    }
    return o;
}

// `sticking_impact`: Painlevé's inconsistency resolved by the tangential impact that sticks P.
fn sticking_impact() {
    let s = st.pivot_side;
    let m = P.total_mass_kg;
    let r = st.pivot_radius_m;
    let th = st.pivot_inertia;
    let omega = -s * st.y[S_ALPHA_D];
    let omega2 = omega - m * r * cos(st.y[S_ALPHA]) * st.y[S_V] / (th + m * r * r);
    st.y[S_ALPHA_D] = -s * omega2;
    st.y[S_V] = 0.0;
}

// `derivs`: time derivatives of the lifted-phase slots (reads the pivot fields of `st`): the pivot
// sticks (hinge, v̇_P = 0) or slides with the Magic-Formula force (docs/model.md §3.3–3.5).
fn lifted_derivs(y: Dyn, delta1: f32, curb_v0: f32, aux: ptr<function, LiftedAux>) -> Dyn {
    var dy: Dyn;
    let g = P.gravity_mps2;
    let m = P.total_mass_kg;
    let s = st.pivot_side;
    let rr = st.pivot_radius_m;
    let theta = st.pivot_inertia;
    let u = y[S_U];
    let vp = y[S_V];
    let yaw = y[S_R];
    let al = y[S_ALPHA];
    let ald = y[S_ALPHA_D];
    let sa = sin(al);
    let ca = cos(al);
    let ctl = pid(u, y[S_PID_I], y[S_PID_F]);
    let fdrive = ctl.x;
    // Curb on the pivot side: one contact per axle at the wheel point at curb height (`curb`).
    let cb = lifted_curb(y, curb_v0);
    let fc = cb.fc;
    let curb_depth = cb.depth;
    if curb_depth > 0.0 {
        (*aux).curb_rate = cb.rate;
    }
    let fcs = s * fc;
    let om2 = ald * ald;

    // Hinge: a_P = u r, eq. (3.9).
    let a_p = u * yaw;
    let add_h = (m * g * rr * sa - s * m * a_p * rr * ca + s * cb.hc_fc) / (theta + m * rr * rr);
    let n_h = m * (g - rr * sa * add_h - rr * ca * om2);
    let f_h = m * (a_p + s * (rr * ca * add_h - rr * sa * om2)) - fc;
    var fz_h: array<f32, MAX_AXLES>;
    let th = outer_tires(y, delta1, fdrive, n_h, &fz_h, true);
    (*aux).fz_axle = fz_h;

    // Slide: F = Magic-Formula force, N linear in F to first order (F = k N at the hinge's load).
    let den = theta + m * rr * rr * sa * sa;
    let a0 = m * g * rr * sa - m * rr * rr * sa * ca * om2 - rr * ca * fcs + s * cb.hc_fc;
    let b = m * (g - rr * ca * om2);
    let n_ref = max(n_h, m * g * 1e-3);
    var fy0 = th.fy;
    if !(n_h > 0.0) {
        var fz_r: array<f32, MAX_AXLES>;
        fy0 = outer_tires(y, delta1, fdrive, n_ref, &fz_r, false).fy;
        (*aux).fz_axle = fz_r;
    }
    let lin = 1.0 - m * rr * rr * sa * ca * (s * fy0 / n_ref) / den;
    let consistent = lin > 0.0;
    var fx_sum = th.fx;
    var fy_sum = th.fy;
    var mz = th.mz;
    var alpha_dd = add_h;
    var normal = n_h;
    var stick = !consistent;
    if consistent {
        let n_s = (b - m * rr * sa * a0 / den) / lin;
        var fz_s: array<f32, MAX_AXLES>;
        let ts = outer_tires(y, delta1, fdrive, n_s, &fz_s, false);
        // The hinge holds the pivot when the sliding force would push it in the tipping direction
        // beyond the holding force, and that force lies inside the friction cone.
        stick = n_h > 0.0 && th.adhesion > 0.0 && s * ts.fy > s * f_h && abs(f_h) < th.cap;
        if !stick {
            fx_sum = ts.fx;
            fy_sum = ts.fy;
            mz = ts.mz;
            (*aux).fz_axle = fz_s;
            alpha_dd = (a0 - rr * ca * s * fy_sum) / den;
            normal = b - m * rr * sa * alpha_dd;
        }
    }
    let n = axle_count();
    if stick {
        // The hinge force replaces the Magic-Formula sum; the difference spread by load share.
        let df = f_h - fy_sum;
        // @unroll-lifted(AXLES)
        for (var i = 0u; i < n; i++) {
            mz = mz + P.axles[i].x_m * axle_share(i) * df;
        }
        fy_sum = f_h;
        alpha_dd = add_h;
        normal = n_h;
        // @unroll-lifted(AXLES)
        for (var i = 0u; i < n; i++) {
            (*aux).fz_axle[i] = max(n_h, 0.0) * axle_share(i);
        }
    }
    let yrel_dd = s * (rr * ca * alpha_dd - rr * sa * om2);
    dy[S_X] = u;
    dy[S_Y] = vp;
    dy[S_PSI] = yaw;
    dy[S_U] = fx_sum / m + vp * yaw;
    dy[S_V] = select((fy_sum + fc) / m - u * yaw - yrel_dd, 0.0, stick);
    dy[S_R] = (mz + cb.mz) / P.yaw_inertia_kgm2;
    dy[S_ALPHA] = ald;
    dy[S_ALPHA_D] = alpha_dd;
    dy[S_PID_I] = ctl.y;
    dy[S_PID_F] = ctl.z;
    (*aux).normal = normal;
    (*aux).ay = (fy_sum + fc) / m;
    (*aux).curb_depth = curb_depth;
    (*aux).stick = select(0.0, 1.0, stick);
    (*aux).painleve = select(1.0, 0.0, consistent);
    return dy;
}

// `body_roll` (lifted): roll at lift-off plus the rigid rotation since, rad.
fn lifted_body_roll(y: Dyn) -> f32 {
    return st.pivot_body_roll0 + st.pivot_side * (st.pivot_alpha0 - y[S_ALPHA]);
}

// `roll_rate` (lifted), rad/s, positive right side down.
fn lifted_roll_rate(y: Dyn) -> f32 {
    return -st.pivot_side * y[S_ALPHA_D];
}
