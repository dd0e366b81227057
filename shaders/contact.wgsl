// Phase 1, road contact (`src/model/contact.rs`): the multibody yaw–roll–heave–pitch model with
// per-axle unsprung bodies on compliant unilateral tires, suspension and anti-roll forces, the
// friction-ellipse tire forces and the Lankarani–Nikravesh curb contact. Same equations, same
// order of operations as the Rust (derivation in docs/model.md §2). The energy function of the
// Rust is a test instrument and is not mirrored.

// contact.rs `Aux`: quantities computed alongside the derivatives.
struct Aux {
    fz: array<f32, N_FZ>,
    ay: f32,
    ltr: f32,
    curb_depth: f32,
    curb_rate: f32,
}

// `tire_forces`: (Fx_w, Fy_w) in the wheel frame of one lumped axle side of `n_t` tires, with the
// drive force `fx_w` limited by the friction ellipse; right-hand tires (`j < 0`) mirror the set.
fn tire_forces(j: f32, n_t: f32, fz: f32, alpha: f32, gamma: f32, fx_w: f32) -> vec2<f32> {
    if fz <= 0.0 {
        return vec2<f32>(0.0, 0.0);
    }
    let fz1 = fz / n_t;
    let mu = P.road_friction_scale;
    let fy = j * n_t * lateral_force_pure(fz1, j * alpha, j * gamma, mu);
    let fx_max = n_t * longitudinal_peak(fz1, mu);
    if fx_max <= 0.0 {
        return vec2<f32>(0.0, fy * 0.0);
    }
    let fx = min(max(fx_w, -fx_max), fx_max);
    let ratio = fx / fx_max;
    let scale = sqrt(max(1.0 - ratio * ratio, 0.0));
    return vec2<f32>(fx, fy * scale);
}

// `lateral_capacity`: lateral friction capacity of one lumped axle side, N — `n_t` tires at the
// Magic-Formula peak |Dy| = |μy|·Fz at zero camber, reduced by the friction ellipse of the drive
// force.
fn lateral_capacity(n_t: f32, fz: f32, fx_w: f32) -> f32 {
    if fz <= 0.0 {
        return 0.0;
    }
    let c = P.tire;
    let fz1 = limit_inputs(fz / n_t, 0.0, 0.0).x;
    let fz0 = c.fnomin * c.lfzo;
    let dfz = (fz1 - fz0) / fz0;
    let mu = P.road_friction_scale;
    let dy = abs((c.pdy1 + c.pdy2 * dfz) * c.lmuy * mu * fz1);
    let fx_max = n_t * longitudinal_peak(fz1, mu);
    if fx_max <= 0.0 {
        return 0.0;
    }
    let ratio = min(max(fx_w, -fx_max), fx_max) / fx_max;
    return n_t * dy * sqrt(max(1.0 - ratio * ratio, 0.0));
}

// `longitudinal_peak`: Dx = μx·Fz of one tire (PAC2002, γ = 0), N, at the load limited to FZMAX.
fn longitudinal_peak(fz_in: f32, mu: f32) -> f32 {
    let c = P.tire;
    let fz = limit_inputs(fz_in, 0.0, 0.0).x;
    let fz0 = c.fnomin * c.lfzo;
    let dfz = (fz - fz0) / fz0;
    return abs((c.pdx1 + c.pdx2 * dfz) * c.lmux * mu * fz);
}

// `tire_deflection`: deflection of the tires of axle `i`, side `left`, m (positive: pressed in).
fn tire_deflection(y: Dyn, i: u32, left: bool) -> f32 {
    let a = P.axles[i];
    let j = select(-1.0, 1.0, left);
    let z_u = y[s_zu(i)];
    let phu = y[s_phiu(i)];
    let su = sin(phu);
    let cu = cos(phu);
    let z_wc = a.roll_centre_height_m + z_u + j * a.half_track_m * su + a.unsprung_arm_m * cu;
    let h = road_sample(left, y[S_X] + a.x_m).x;
    let static_load = select(a.static_tire_load_right_n, a.static_tire_load_left_n, left);
    let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
    let free_radius = a.wheel_radius_m + static_load / k;
    return free_radius - (z_wc - h);
}

// `lankarani_nikravesh`: K δ^n (1 + 3(1 − e²)/4 · δ̇/δ̇⁻), clipped at zero.
fn lankarani_nikravesh(k: f32, n: f32, e: f32, depth: f32, depth_rate: f32, v_impact: f32) -> f32 {
    if depth <= 0.0 {
        return 0.0;
    }
    // The approach speed stored when the contact closed; in the step it closes, the current one.
    let v0 = max(select(abs(depth_rate), v_impact, v_impact > 0.0), 1e-2);
    let f = k * pow(depth, n) * (1.0 + 0.75 * (1.0 - e * e) * depth_rate / v0);
    return max(f, 0.0);
}

// `mec_beta`: β of an axle body, `m e cos φ / (I + m e² cos² φ)`.
fn mec_beta(a: AxleParams, phu: f32) -> f32 {
    let m = a.unsprung_mass_kg;
    let e = a.unsprung_arm_m;
    let c = cos(phu);
    return m * e * c / (a.unsprung_roll_inertia_kgm2 + m * e * e * c * c);
}

// `body_block`: eliminates one body's (φ̈, z̈): (α, β, rhs2, D) with `φ̈ = α + β a`,
// `z̈ = (rhs2 + m e sin ψ φ̈)/m`.
fn body_block(m: f32, e: f32, inertia: f32, s: f32, c: f32, phid: f32, q_phi: f32, q_z: f32, g: f32)
    -> vec4<f32> {
    let d = inertia + m * e * e * c * c;
    let rhs2 = q_z - m * g + m * e * c * phid * phid;
    let a_phi = q_phi + m * g * e * s;
    return vec4<f32>((a_phi + e * s * rhs2) / d, m * e * c / d, rhs2, d);
}

// `derivs`: time derivatives of the phase-1 slots. `delta1` is the first-axle road-wheel angle,
// `curb_v0` the curb impact velocity stored at first contact.
fn contact_derivs(y: Dyn, delta1: f32, curb_v0: f32, aux: ptr<function, Aux>) -> Dyn {
    var dy: Dyn;
    let g = P.gravity_mps2;
    let u = y[S_U];
    let v = y[S_V];
    let r = y[S_R];
    let phi = y[S_PHI];
    let phid = y[S_PHI_D];
    let zs = y[S_ZS];
    let zsd = y[S_ZS_D];
    let th = y[S_TH];
    let thd = y[S_TH_D];
    let ctl = pid(u, y[S_PID_I], y[S_PID_F]);
    let fdrive = ctl.x;

    let sphi = sin(phi);
    let cphi = cos(phi);
    var q_y = 0.0;
    var fx_sum = 0.0;
    var mz = 0.0;
    var q_phis = 0.0;
    var q_zs = 0.0;
    var q_th = 0.0;
    var fz_left = 0.0;
    var fz_right = 0.0;

    // Block-elimination accumulators of the lateral and yaw equations.
    var mu_sum = 0.0;
    var mux_sum = 0.0;
    var mux2_sum = 0.0;
    var kap_sum = 0.0;
    var kapx_sum = 0.0;

    let n = axle_count();
    let curb_side = signum(P.curb_y_m);
    var curb_depth = 0.0;
    // The axle and side loops are written out by shader.rs (`unroll_loops`) in the pipelines of
    // up to UNROLL_AXLES axles: every index of `P.axles`, `y`, `dy` and `fz` a constant.
    // @unroll(AXLES)
    for (var i = 0u; i < n; i++) {
        let a = P.axles[i];
        let z_u = y[s_zu(i)];
        let zud = y[s_zu_d(i)];
        let phu = y[s_phiu(i)];
        let phud = y[s_phiu_d(i)];
        let su = sin(phu);
        let cu = cos(phu);
        var q_zu = 0.0;
        var q_phu = 0.0;
        let b = a.spring_half_spacing_m;
        let t = a.half_track_m;
        let eu = a.unsprung_arm_m;
        let hrc = a.roll_centre_height_m;
        let n_t = a.tires_per_side;
        var steer = 0.0;
        if a.ackermann_ratio != 0.0 {
            steer = axle_steer(a.ackermann_ratio, delta1);
        }
        let sd = sin(steer);
        let cd = cos(steer);
        // @unroll(2)
        for (var side = 0u; side < 2u; side++) {
            let left = side == 0u;
            let j = select(-1.0, 1.0, left);
            // Suspension.
            let top = zs - a.x_m * th + j * b * sphi;
            let top_d = zsd - a.x_m * thd + j * b * cphi * phid;
            let bot = z_u + j * b * su;
            let bot_d = zud + j * b * cu * phud;
            let f0 = select(a.static_spring_right_n, a.static_spring_left_n, left);
            let gx0 = select(a.gas_static_x_right_m, a.gas_static_x_left_m, left);
            let fs = suspension_force(a, bot - top, bot_d - top_d, f0, gx0);
            q_zs = q_zs + fs;
            q_th = q_th - a.x_m * fs;
            q_phis = q_phis + fs * j * b * cphi;
            q_zu = q_zu - fs;
            q_phu = q_phu - fs * j * b * cu;

            // Tire vertical force: wheel centre height vs road, unilateral.
            let lever_z = j * t * cu - eu * su;
            let z_wc = hrc + z_u + j * t * su + eu * cu;
            let hs = road_sample(left, y[S_X] + a.x_m);
            let h = hs.x;
            let slope = hs.y;
            let static_load = select(a.static_tire_load_right_n, a.static_tire_load_left_n, left);
            let k = a.tire_vertical_stiffness_npm * n_t;
            let c = a.tire_vertical_damping_nspm * n_t;
            let free_radius = a.wheel_radius_m + static_load / k;
            let defl = free_radius - (z_wc - h);
            let defl_d = slope * u - (zud + lever_z * phud);
            let fz = max(k * defl + c * defl_d, 0.0);
            q_zu = q_zu + fz;
            q_phu = q_phu + fz * lever_z;
            (*aux).fz[2u * i + side] = fz;
            if left {
                fz_left = fz_left + fz;
            } else {
                fz_right = fz_right + fz;
            }

            // Tire horizontal forces at the contact material point (j t, −h_rc) from the roll
            // centre.
            let lever_y = hrc * cu - j * t * su;
            let vx = u - j * t * r;
            let vy = v + a.x_m * r + lever_y * phud;
            let vxw = vx * cd + vy * sd;
            let vyw = -vx * sd + vy * cd;
            let alpha = atan2_f(vyw, max(abs(vxw), SLIP_SPEED_MIN));
            let roll_res = P.rolling_resistance * fz * signum(vxw);
            let fxw_cmd = 0.5 * a.drive_share * fdrive - roll_res;
            let fw = tire_forces(j, n_t, fz, alpha, phu, fxw_cmd);
            let fx = fw.x * cd - fw.y * sd;
            let fy = fw.x * sd + fw.y * cd;
            fx_sum = fx_sum + fx;
            q_y = q_y + fy;
            mz = mz + a.x_m * fy - j * t * fx;
            q_phu = q_phu + fy * lever_y;

            // Curb: lateral Lankarani–Nikravesh force on the wheel of the side facing the curb.
            if P.curb_active > 0.0 && j == curb_side {
                // The wheel point at curb height carries the force: depth, rate and virtual work
                // all at that point (small yaw: lateral offset x_i ψ).
                let dh = P.curb_height_m - hrc;
                let lever_c = -j * t * su - dh * cu;
                let y_k = y[S_Y] + a.x_m * y[S_PSI] + j * t * cu - dh * su;
                let depth = j * (y_k - P.curb_y_m);
                let depth_d = j * (v + a.x_m * r + lever_c * phud);
                let fc = lankarani_nikravesh(
                    P.curb_stiffness,
                    P.curb_exponent,
                    P.curb_restitution,
                    depth,
                    depth_d,
                    curb_v0,
                );
                if depth > curb_depth {
                    curb_depth = depth;
                    (*aux).curb_rate = depth_d;
                }
                let f = -j * fc; // pushes away from the curb
                q_y = q_y + f;
                mz = mz + a.x_m * f;
                q_phu = q_phu + f * lever_c;
            }
        }
        // Anti-roll bar.
        let m_arb = a.arb_nmprad * (phi - phu);
        q_phis = q_phis - m_arb;
        q_phu = q_phu + m_arb;

        // Axle body block.
        let blk = body_block(
            a.unsprung_mass_kg,
            eu,
            a.unsprung_roll_inertia_kgm2,
            su,
            cu,
            phud,
            q_phu,
            q_zu,
            g,
        );
        let alpha_i = blk.x;
        let beta_i = blk.y;
        let rhs2 = blk.z;
        let mu_i = a.unsprung_mass_kg - a.unsprung_mass_kg * eu * cu * beta_i;
        let kap_i = a.unsprung_mass_kg * eu * (su * phud * phud - cu * alpha_i);
        mu_sum = mu_sum + mu_i;
        mux_sum = mux_sum + mu_i * a.x_m;
        mux2_sum = mux2_sum + mu_i * a.x_m * a.x_m;
        kap_sum = kap_sum + kap_i;
        kapx_sum = kapx_sum + kap_i * a.x_m;
        // Partial results; finished once `a` is known.
        dy[s_zu(i)] = zud;
        dy[s_phiu(i)] = phud;
        dy[s_phiu_d(i)] = alpha_i;
        dy[s_zu_d(i)] = rhs2;
    }

    // Sprung block.
    let ms = P.sprung_mass_kg;
    let es = P.sprung_arm_m;
    let psi = phi + P.sprung_arm_angle_rad;
    let ss = sin(psi);
    let cs = cos(psi);
    let blk_s = body_block(ms, es, P.sprung_roll_inertia_kgm2, ss, cs, phid, q_phis, q_zs, g);
    let alpha_s = blk_s.x;
    let beta_s = blk_s.y;
    let rhs2_s = blk_s.z;
    mu_sum = mu_sum + ms - ms * es * cs * beta_s;
    kap_sum = kap_sum + ms * es * (ss * phid * phid - cs * alpha_s);

    // Lateral and yaw about the reference point (x = 0 at the sprung CG).
    let a11 = mu_sum;
    let a12 = mux_sum;
    let a22 = P.yaw_inertia_own_kgm2 + mux2_sum;
    let b1 = q_y - kap_sum;
    let b2 = mz - kapx_sum;
    let det = a11 * a22 - a12 * a12;
    let acc = (b1 * a22 - a12 * b2) / det;
    let yaw_acc = (a11 * b2 - a12 * b1) / det;

    let phidd = alpha_s + beta_s * acc;
    dy[S_PHI] = phid;
    dy[S_PHI_D] = phidd;
    dy[S_ZS] = zsd;
    dy[S_ZS_D] = (rhs2_s + ms * es * ss * phidd) / ms;
    dy[S_TH] = thd;
    dy[S_TH_D] = q_th / P.sprung_pitch_inertia_kgm2;
    // @unroll(AXLES)
    for (var i = 0u; i < n; i++) {
        let a = P.axles[i];
        let phu = y[s_phiu(i)];
        let pdd = dy[s_phiu_d(i)] + mec_beta(a, phu) * (acc + a.x_m * yaw_acc);
        dy[s_phiu_d(i)] = pdd;
        dy[s_zu_d(i)] = (dy[s_zu_d(i)] + a.unsprung_mass_kg * a.unsprung_arm_m * sin(phu) * pdd)
            / a.unsprung_mass_kg;
    }
    dy[S_X] = u;
    dy[S_Y] = v;
    dy[S_PSI] = r;
    dy[S_U] = fx_sum / P.total_mass_kg + v * r;
    dy[S_V] = acc - u * r;
    dy[S_R] = yaw_acc;
    dy[S_PID_I] = ctl.y;
    dy[S_PID_F] = ctl.z;

    let fz_tot = fz_left + fz_right;
    (*aux).ay = q_y / P.total_mass_kg;
    if fz_tot > 0.0 {
        (*aux).ltr = (fz_right - fz_left) / fz_tot;
    } else {
        (*aux).ltr = 0.0;
    }
    (*aux).curb_depth = curb_depth;
    return dy;
}
