//! The WGSL kernels without a GPU: naga parses and validates the module (and every prefix of
//! its file order), and the structs the host shares with the kernel have the same size and the
//! same field offsets, by name, in WGSL (naga's layout) and in Rust (`offset_of!`).

use rollsweep::backend::gpu::shader::{shader_parts, shader_source, shader_source_prefix, N_FZ};

fn parse(src: &str, what: &str) -> naga::Module {
    match naga::front::wgsl::parse_str(src) {
        Ok(m) => m,
        Err(e) => panic!("{what}: WGSL parse error:\n{}", e.emit_to_string(src)),
    }
}

fn validate(module: &naga::Module, src: &str, what: &str) -> naga::valid::ModuleInfo {
    let mut v = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    );
    match v.validate(module) {
        Ok(info) => info,
        Err(e) => panic!("{what}: naga validation error:\n{}", e.emit_to_string(src)),
    }
}

#[test]
fn every_prefix_of_the_shader_files_parses_and_validates() {
    let parts = shader_parts();
    for n in 1..=parts.len() {
        let src = shader_source_prefix(n);
        let what = format!(
            "{:?}",
            parts[..n].iter().map(|f| f.0.as_str()).collect::<Vec<_>>()
        );
        let m = parse(&src, &what);
        validate(&m, &src, &what);
    }
}

// ---------------------------------------------------------------------------------------------
// Struct layouts
// ---------------------------------------------------------------------------------------------

use rollsweep::backend::gpu::layout::{Control, Counter, Outcome32, RoadEntry};
use rollsweep::model::params::{AxleParams, BodyPoint, Params, MAX_AXLES};
use rollsweep::model::state::State;
use rollsweep::model::tire::{TireCoeffs, TIRE_COEFFS};
use std::mem::size_of;

/// One Rust field: name, byte offset, byte size.
type Field = (&'static str, usize, usize);

/// `(size_of::<T>(), [(field, offset_of!, size_of_val)])` for the listed fields of `T`.
macro_rules! rust_layout {
    ($t:ty; $($f:ident),+ $(,)?) => {{
        let v: $t = Default::default();
        let fields: Vec<Field> = vec![
            $((stringify!($f), std::mem::offset_of!($t, $f), std::mem::size_of_val(&v.$f))),+
        ];
        (std::mem::size_of::<$t>(), fields)
    }};
}

/// WGSL names that are Rust names plus a trailing underscore (reserved words in WGSL).
fn rust_name(wgsl: &str) -> &str {
    match wgsl {
        "active_" => "active",
        other => other,
    }
}

/// Size of a naga type in bytes (from the module's own layouter).
fn wgsl_size(
    module: &naga::Module,
    layouter: &naga::proc::Layouter,
    ty: naga::Handle<naga::Type>,
) -> usize {
    let _ = module;
    layouter[ty].size as usize
}

fn check_struct(
    module: &naga::Module,
    layouter: &naga::proc::Layouter,
    name: &str,
    rust: (usize, Vec<Field>),
) {
    let (ty, inner) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .map(|(h, t)| (h, &t.inner))
        .unwrap_or_else(|| panic!("WGSL struct `{name}` not found"));
    let naga::TypeInner::Struct { members, span } = inner else {
        panic!("WGSL `{name}` is not a struct");
    };
    let (rust_size, rust_fields) = rust;
    let wgsl_fields: Vec<(String, usize, usize)> = members
        .iter()
        .map(|m| {
            (
                rust_name(m.name.as_deref().unwrap_or("?")).to_string(),
                m.offset as usize,
                wgsl_size(module, layouter, m.ty),
            )
        })
        .collect();
    let wgsl_names: Vec<&str> = wgsl_fields.iter().map(|f| f.0.as_str()).collect();
    let rust_names: Vec<&str> = rust_fields.iter().map(|f| f.0).collect();
    assert_eq!(
        wgsl_names, rust_names,
        "`{name}`: field names / order differ between WGSL and Rust"
    );
    for ((wn, wo, ws), (rn, ro, rs)) in wgsl_fields.iter().zip(&rust_fields) {
        assert_eq!(wo, ro, "`{name}.{rn}`: WGSL offset {wo}, Rust offset {ro}");
        assert_eq!(ws, rs, "`{name}.{wn}`: WGSL size {ws}, Rust size {rs}");
    }
    assert_eq!(
        *span as usize, rust_size,
        "`{name}`: WGSL size {span}, Rust size {rust_size}"
    );
    assert_eq!(
        layouter[ty].size as usize, rust_size,
        "`{name}`: WGSL array stride differs"
    );
    // The last field must end where the struct ends: no trailing padding anywhere.
    let (_, lo, ls) = rust_fields.last().unwrap();
    assert_eq!(lo + ls, rust_size, "`{name}`: trailing padding");
}

#[test]
fn shared_structs_have_the_rust_layout_field_by_field() {
    let src = shader_source();
    let module = parse(&src, "module");
    validate(&module, &src, "module");
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("naga layouter");

    // The parameter structs are generated into the WGSL header from their Rust field lists
    // (`shared_struct!`): naga's offsets and sizes of the WGSL must be the compiler's of the Rust.
    check_struct(
        &module,
        &layouter,
        "AxleParams",
        (size_of::<AxleParams<f32>>(), AxleParams::<f32>::layout()),
    );
    check_struct(
        &module,
        &layouter,
        "BodyPoint",
        (size_of::<BodyPoint<f32>>(), BodyPoint::<f32>::layout()),
    );
    // The tire struct is generated from the coefficient table: its fields are the table's names,
    // each one f32 at its position.
    let tire_fields: Vec<Field> = TIRE_COEFFS
        .iter()
        .enumerate()
        .map(|(i, c)| (c.name, 4 * i, 4))
        .collect();
    check_struct(
        &module,
        &layouter,
        "TireCoeffs",
        (std::mem::size_of::<TireCoeffs<f32>>(), tire_fields),
    );
    // … and the Rust struct's fields are at those positions too.
    let c = TireCoeffs::<f32>::from_fn(|line| {
        TIRE_COEFFS.iter().position(|l| l == line).unwrap() as f32
    });
    let words: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&c));
    assert!(words.iter().enumerate().all(|(i, w)| *w == i as f32));
    check_struct(
        &module,
        &layouter,
        "Params",
        (size_of::<Params<f32>>(), Params::<f32>::layout()),
    );
    check_struct(
        &module,
        &layouter,
        "State",
        rust_layout!(State<f32>;
            y, t, phase, pivot_side, pivot_radius_m, pivot_alpha_touch, pivot_body_roll0,
            pivot_alpha0, pivot_inertia, maneuver_stage, maneuver_t_rev, contact_v0, ltr_max,
            roll_max, ay_max, lift_off_t, rollover_t, boundary_t, fb_roll_max, status,
            non_finite_t, ay, ltr, margin, fz, swa, steps, flight_t, wheel_contact_t, body_contact_t,
            _pad, calm_steps, ttr_warning_t, cage_contact_t),
    );
    check_struct(
        &module,
        &layouter,
        "Control",
        rust_layout!(Control; k_steps, trace_every, trace_vehicle, trace_capacity, probe_len, whole_listed, lifted_kernel, _pad2),
    );
    check_struct(
        &module,
        &layouter,
        "Counter",
        rust_layout!(Counter; done, total, rows, base, mode, hold, handovers, _pad),
    );
    check_struct(
        &module,
        &layouter,
        "RoadEntry",
        rust_layout!(RoadEntry; offset_left, offset_right, len, dx),
    );
    check_struct(
        &module,
        &layouter,
        "Outcome32",
        rust_layout!(Outcome32; ltr_max, roll_max, ay_max, lift_off_t, rollover_t, boundary_t,
            fb_roll_max, phase, status, non_finite_t, calm_steps, ttr_warning_t, wheel_contact_t,
            body_contact_t, steps, flight_t, cage_contact_t),
    );
}

#[test]
fn the_kernel_has_one_entry_point_with_the_rust_workgroup_size() {
    use rollsweep::backend::gpu::shader::{ENTRY_POINT, WORKGROUP_SIZE};
    let src = shader_source();
    let module = parse(&src, "module");
    assert_eq!(module.entry_points.len(), 1);
    let ep = &module.entry_points[0];
    assert_eq!(ep.name, ENTRY_POINT);
    assert_eq!(ep.stage, naga::ShaderStage::Compute);
    // `@workgroup_size(WORKGROUP_SIZE)`: a pipeline override whose default is the Rust value.
    let sizes = ep
        .workgroup_size_overrides
        .expect("the workgroup size is an override");
    let x = sizes[0].expect("x is the override");
    assert!(sizes[1].is_none() && sizes[2].is_none());
    assert_eq!(ep.workgroup_size[1..], [1, 1]);
    let (_, o) = module
        .overrides
        .iter()
        .find(|(_, o)| o.name.as_deref() == Some("WORKGROUP_SIZE"))
        .expect("override WORKGROUP_SIZE");
    let init = o.init.expect("a default");
    assert!(matches!(
        module.global_expressions[init],
        naga::Expression::Literal(naga::Literal::U32(v)) if v == WORKGROUP_SIZE
    ));
    assert!(matches!(
        module.global_expressions[x],
        naga::Expression::Override(_)
    ));
}

/// The trace code is behind a pipeline override that is off unless the host builds the tracing
/// pipeline (`Gpu::trace`): the sweep kernel holds one inlined copy of `step`, not two.
#[test]
fn the_trace_code_is_an_override_off_by_default() {
    let src = shader_source();
    let module = parse(&src, "module");
    let (_, o) = module
        .overrides
        .iter()
        .find(|(_, o)| o.name.as_deref() == Some("TRACING"))
        .expect("override TRACING");
    let init = o.init.expect("a default");
    assert!(matches!(
        module.global_expressions[init],
        naga::Expression::Literal(naga::Literal::Bool(false))
    ));
    // `step` has one call site outside the trace branch (the driver loop) and one inside it.
    assert_eq!(
        src.matches("step();").count(),
        2,
        "each call site of `step` is a whole inlined step that lavapipe runs masked"
    );
    assert!(src.contains("let tracing = TRACING && vid == control.trace_vehicle;"));
}

#[test]
fn the_private_memory_count_is_the_struct_sizes() {
    use rollsweep::backend::gpu::private_mem::of_kernel;
    use rollsweep::backend::gpu::shader::ParamsIn;
    use rollsweep::model::state::N_DYN;
    let pm = of_kernel(ParamsIn::Private);
    let mut vars: Vec<(&str, usize)> = pm
        .module_vars
        .iter()
        .map(|v| (v.name.as_str(), v.bytes))
        .collect();
    vars.sort();
    // Besides the parameters, the road entry and the state: the by-products of the last
    // evaluation (`evaluate` in step.wgsl keeps them for `record_evaluation`): the steering, the
    // contact phase's `Aux`, the lifted phase's `LiftedAux` and the curb approach speed it was
    // evaluated with (the lifted switch reads its Painlevé flag), the free body's a_y; and the
    // contact kernel's flag of a step it hands to the whole kernel.
    assert_eq!(
        vars,
        vec![
            ("EV_AUX", 4 * (N_FZ + 4)),
            ("EV_CURB_V0", 4),
            ("EV_FB_AY", 4),
            ("EV_LAUX", 4 * (MAX_AXLES + 6)),
            ("EV_SWA", 4),
            ("HANDED_OVER", 1),
            ("P", std::mem::size_of::<Params<f32>>()),
            ("ROAD", std::mem::size_of::<RoadEntry>()),
            ("st", std::mem::size_of::<State<f32>>()),
        ]
    );
    assert_eq!(pm.module_bytes, vars.iter().map(|v| v.1).sum::<usize>());
    assert_eq!(
        pm.per_invocation_bytes,
        pm.module_bytes + pm.function_bytes_deepest
    );
    assert!(pm.function_bytes_deepest <= pm.function_bytes_total);
    // The entry point keeps a copy of the state (`before`, undo after a cut step) and RK4 builds
    // its stage vectors in locals: at least one State and one Dyn are on the deepest chain.
    assert_eq!(pm.deepest_chain[0].name, "integrate");
    assert_eq!(
        pm.deepest_chain.iter().map(|v| v.bytes).sum::<usize>(),
        pm.function_bytes_deepest
    );
    assert!(
        pm.function_bytes_deepest >= std::mem::size_of::<State<f32>>() + 4 * N_DYN,
        "{pm:?}"
    );
}

#[test]
fn the_kernel_reading_parameters_in_place_validates_and_keeps_no_parameter_copy() {
    use rollsweep::backend::gpu::private_mem::count;
    use rollsweep::backend::gpu::shader::{shader_source_with, ParamsIn};
    let src = shader_source_with(ParamsIn::Storage, None);
    let m = parse(&src, "params in storage");
    validate(&m, &src, "params in storage");
    let pm = count(&src).unwrap();
    let mut vars: Vec<(&str, usize)> = pm
        .module_vars
        .iter()
        .map(|v| (v.name.as_str(), v.bytes))
        .collect();
    vars.sort();
    assert_eq!(
        vars,
        vec![
            ("EV_AUX", 4 * (N_FZ + 4)),
            ("EV_CURB_V0", 4),
            ("EV_FB_AY", 4),
            ("EV_LAUX", 4 * (MAX_AXLES + 6)),
            ("EV_SWA", 4),
            ("HANDED_OVER", 1),
            ("ROAD", std::mem::size_of::<RoadEntry>()),
            ("VID", 4),
            ("st", std::mem::size_of::<State<f32>>()),
        ]
    );
    let private = count(&shader_source()).unwrap();
    assert_eq!(
        private.module_bytes - pm.module_bytes,
        std::mem::size_of::<Params<f32>>() - 4
    );
    // No `P.` is left: every parameter read goes to the binding.
    assert!(!src.contains(" P.") && !src.contains("(P."));
}

// ---------------------------------------------------------------------------------------------
// Unrolled loops
// ---------------------------------------------------------------------------------------------

#[test]
fn a_marked_loop_is_written_out_as_guarded_copies_in_order() {
    use rollsweep::backend::gpu::shader::{unroll_loops, UNROLL_AXLES};
    let src = "fn f() {\n    // @unroll(2)\n    for (var i = 0u; i < n; i++) {\n        \
               // {not a brace}\n        // @unroll(2)\n        for (var s = 0u; s < 2u; s++) {\n            \
               x[2u * i + s] = 1.0;\n        }\n    }\n}\n";
    let expected = "fn f() {\n    // unrolled (2 copies): for (var i = 0u; i < n; i++) {\n    \
                    if 0u < n {\n        let i = 0u;\n        // {not a brace}\n        \
                    // unrolled (2 copies): for (var s = 0u; s < 2u; s++) {\n        \
                    if 0u < 2u {\n            let s = 0u;\n            x[2u * i + s] = 1.0;\n        }\n        \
                    if 1u < 2u {\n            let s = 1u;\n            x[2u * i + s] = 1.0;\n        }\n    }\n    \
                    if 1u < n {\n        let i = 1u;\n        // {not a brace}\n        \
                    // unrolled (2 copies): for (var s = 0u; s < 2u; s++) {\n        \
                    if 0u < 2u {\n            let s = 0u;\n            x[2u * i + s] = 1.0;\n        }\n        \
                    if 1u < 2u {\n            let s = 1u;\n            x[2u * i + s] = 1.0;\n        }\n    }\n}\n";
    assert_eq!(unroll_loops(src, true).unwrap(), expected);
    // Text without markers is kept as it is.
    let plain = "fn g() {\n    for (var i = 0u; i < n; i++) {\n        x[i] = 0.0;\n    }\n}\n";
    assert_eq!(unroll_loops(plain, true).unwrap(), plain);
    // An axle loop: `UNROLL_AXLES` copies for the pipelines of that many axles at most, the
    // loop itself (inner markers dropped, inner loops kept) for the others.
    let axles = "// @unroll(AXLES)\nfor (var i = 0u; i < n; i++) {\n    // @unroll(2)\n    \
                 for (var s = 0u; s < 2u; s++) {\n        x[2u * i + s] = 0.0;\n    }\n}\n";
    let out = unroll_loops(axles, true).unwrap();
    let (copies, kept) = out.split_once("} else {\n").unwrap();
    assert!(copies.contains(&format!("if AXLES != 0u && AXLES <= {UNROLL_AXLES}u {{\n")));
    for c in 0..UNROLL_AXLES {
        assert!(copies.contains(&format!("    if {c}u < n {{\n        let i = {c}u;\n")));
    }
    assert_eq!(
        copies.matches("let s = ").count(),
        2 * UNROLL_AXLES as usize
    );
    assert_eq!(
        kept,
        "for (var i = 0u; i < n; i++) {\n    for (var s = 0u; s < 2u; s++) {\n        \
         x[2u * i + s] = 0.0;\n    }\n}\n}\n"
    );
    let breaks = "// @unroll(2)\nfor (var i = 0u; i < n; i++) {\n    if x[i] > 0.0 {\n        break;\n    }\n}\n";
    assert_eq!(unroll_loops(breaks, true).unwrap_err().line, 2);
    assert!(unroll_loops("// @unroll(2)\nlet x = 0u;\n", true).is_err());
    // Not expanded (the default kernel): the loops as written, only the markers dropped.
    let kept = src
        .replace("        // @unroll(2)\n", "")
        .replace("    // @unroll(2)\n", "");
    assert_eq!(unroll_loops(src, false).unwrap(), kept);
    assert_eq!(unroll_loops(breaks, false).unwrap_err().line, 2);
    // The axles and the sprung body (`AXLES+1`), the axle sides (`2*AXLES`): one and two copies
    // more per axle, each under its loop's own bound.
    use rollsweep::backend::gpu::shader::unroll_loops_to;
    let bodies = "// @unroll(AXLES+1)\nfor (var b = 0u; b < n + 1u; b++) {\n    x[b] = 0.0;\n}\n";
    let out = unroll_loops_to(bodies, Some(3)).unwrap();
    assert!(out.contains("if AXLES != 0u && AXLES <= 3u {\n"), "{out}");
    assert_eq!(out.matches("let b = ").count(), 4);
    assert!(
        out.contains("    if 3u < n + 1u {\n        let b = 3u;\n"),
        "{out}"
    );
    let sides = "// @unroll(2*AXLES)\nfor (var k = 0u; k < 2u * n; k++) {\n    x[k] = 0.0;\n}\n";
    let out = unroll_loops_to(sides, Some(3)).unwrap();
    assert_eq!(out.matches("let k = ").count(), 6);
    assert!(
        out.contains("    if 5u < 2u * n {\n        let k = 5u;\n"),
        "{out}"
    );
    assert!(unroll_loops_to(
        "// @unroll(AXLES*2)\nfor (var k = 0u; k < n; k++) {\n}\n",
        Some(2)
    )
    .is_err());
    // Kept: the loop as written.
    assert_eq!(
        unroll_loops_to(bodies, None).unwrap(),
        "for (var b = 0u; b < n + 1u; b++) {\n    x[b] = 0.0;\n}\n"
    );
}

#[test]
fn the_contact_kernels_module_validates_and_writes_out_every_loop_of_the_road_contact_path() {
    use rollsweep::backend::gpu::shader::shader_source_contact;
    let src = shader_source_contact();
    assert!(!src.contains("@unroll("), "a marker left in the module");
    let m = parse(&src, "the contact kernel's module");
    validate(&m, &src, "the contact kernel's module");
    assert!(src.contains("override CONTACT_ONLY: bool = false;"));
    // Every loop the contact kernel runs per step (the contact derivatives' axle loops, the
    // rigid view's axle and body loops, the recording's side loop, the switch check's axle
    // loop) written out for up to MAX_AXLES axles: in those pipelines no private array is
    // indexed with a variable.
    let guard = format!("if AXLES != 0u && AXLES <= {MAX_AXLES}u {{");
    for (f, loops) in [
        ("contact_derivs", 2),
        ("rigid_view", 3),
        ("record_contact", 1),
        ("contact_switch", 1),
    ] {
        let (_, body) = src
            .split_once(&format!("fn {f}("))
            .unwrap_or_else(|| panic!("{f} in the module"));
        let (body, _) = body.split_once("\n}\n").expect("its end");
        assert_eq!(
            body.matches(&guard).count(),
            loops,
            "{f}: written-out axle loops"
        );
        let last = MAX_AXLES - 1;
        assert!(
            body.contains(&format!("= {last}u;")),
            "{f}: no copy for axle {last}"
        );
    }
}

/// Written-out axle loops (the unroll guard for `axles`) in function `f` of `src`.
fn written_out_loops(src: &str, f: &str, axles: usize) -> usize {
    let (_, body) = src
        .split_once(&format!("fn {f}("))
        .unwrap_or_else(|| panic!("{f} in the module"));
    let (body, _) = body.split_once("\n}\n").expect("its end");
    body.matches(&format!("if AXLES != 0u && AXLES <= {axles}u {{"))
        .count()
}

#[test]
fn the_lifted_kernels_module_writes_out_the_lifted_phase_loops_and_the_contact_kernels_does_not() {
    use rollsweep::backend::gpu::shader::{
        shader_source_contact, shader_source_lifted, ParamsIn, UNROLL_LIFTED_MARKER,
    };
    // The lifted phase's loops: the outer tires' and the curb's axle loops, the load-weighted
    // contact offset, the hinge's two, the recording's.
    let lifted_loops = [
        ("outer_tires", 1),
        ("contact_offset", 1),
        ("lifted_curb", 1),
        ("lifted_derivs", 2),
        ("record_lifted", 1),
    ];
    for axles in [2usize, MAX_AXLES] {
        for params_in in [ParamsIn::Private, ParamsIn::Storage] {
            let src = shader_source_lifted(params_in, axles as u32);
            assert!(
                !src.contains("@unroll"),
                "a marker left in the lifted module"
            );
            let m = parse(&src, "the lifted kernel's module");
            validate(&m, &src, "the lifted kernel's module");
            assert!(src.contains("override LIFTED_ONLY: bool = false;"));
            for (f, loops) in lifted_loops.iter().chain(&[("contact_derivs", 2)]) {
                assert_eq!(
                    written_out_loops(&src, f, axles),
                    *loops,
                    "{f}, {axles} axles"
                );
            }
        }
    }
    // The contact kernel's module keeps them as loops (no dead copies for the driver to inline),
    // and no marker of either kind is left in it or in the default module.
    let contact = shader_source_contact();
    for (f, _) in lifted_loops {
        assert_eq!(
            written_out_loops(&contact, f, MAX_AXLES),
            0,
            "{f} in the contact module"
        );
    }
    for src in [contact, shader_source()] {
        assert!(!src.contains(UNROLL_LIFTED_MARKER) && !src.contains("@unroll("));
    }
}

#[test]
fn the_workgroup_count_module_validates() {
    let src = include_str!("../../shaders/groups.wgsl");
    let m = parse(src, "shaders/groups.wgsl");
    validate(&m, src, "shaders/groups.wgsl");
    assert!(m.entry_points.iter().any(|e| e.name == "groups"));
}

#[test]
fn the_unrolled_kernel_validates_and_writes_out_the_contact_derivatives_axle_loops() {
    use rollsweep::backend::gpu::shader::{shader_source_unrolled, UNROLL_AXLES};
    // The default kernel keeps its loops.
    let default = shader_source();
    assert!(!default.contains("@unroll(") && !default.contains("// unrolled"));
    let src = shader_source_unrolled();
    assert!(!src.contains("@unroll("), "a marker left in the module");
    let m = parse(&src, "the unrolled kernel");
    validate(&m, &src, "the unrolled kernel");
    // Two axle loops, each written out for the pipelines of up to UNROLL_AXLES axles and kept as
    // a loop for the others; the side loop of the first written out in each of its copies.
    let (_, contact) = src
        .split_once("fn contact_derivs(")
        .expect("contact_derivs in the module");
    let (contact, _) = contact.split_once("\n}\n").expect("its end");
    assert_eq!(
        contact
            .matches(&format!("if AXLES != 0u && AXLES <= {UNROLL_AXLES}u {{"))
            .count(),
        2
    );
    assert_eq!(
        contact.matches("// unrolled (2 copies)").count(),
        UNROLL_AXLES as usize
    );
    let loops = contact
        .lines()
        .filter(|l| l.trim().starts_with("for (var"))
        .count();
    assert_eq!(
        loops, 3,
        "the two axle loops and the side loop, kept for many axles"
    );
}
