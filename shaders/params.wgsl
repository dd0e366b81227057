// Per-vehicle parameters: the WGSL side of `src/model/params.rs`. The structs `AxleParams`,
// `BodyPoint`, `Params` (and `TireCoeffs`) are not written here: the shader header is generated
// from the Rust declarations field for field (every field one f32, or an array of f32 / of these
// structs), so the storage layout is packed with 4-byte alignment and no padding, exactly as in
// Rust; `tests/gpu/shader_layout.rs` checks every size and offset with naga.
//
// Counts and flags are small exact integers stored as f32, as in Rust. Units and meanings are
// documented on the Rust fields.

// `AxleParams`, `BodyPoint`, `Params` and `TireCoeffs` are generated into the header by
// src/backend/gpu/shader.rs from their Rust declarations (`shared_struct!` in src/model/params.rs,
// `pac2002_table!` in src/model/tire.rs).

// The parameters of this invocation's vehicle, copied from the storage buffer once per dispatch
// (the kernel, `integrate.wgsl`). Every model function reads `P` as the Rust reads `p`.
var<private> P: Params;

// The axle count this pipeline is specialized for (the host builds one pipeline per axle count in
// a batch and only gives it vehicles with that count), or 0 for any. A constant count turns every
// per-axle loop into one the driver can unroll.
override AXLES: u32 = 0u;

// Whether this pipeline is the contact kernel (`integrate.wgsl`): only the road-contact phase is
// live in it — every other phase's code is constant-false and compiled out — and a vehicle about
// to leave road contact is handed to the whole kernel (false, the default) for that step.
override CONTACT_ONLY: bool = false;

// Whether this pipeline is the lifted kernel: only the one-side-lifted phase is live in it, and a
// step that may switch out of it is handed to the whole kernel.
override LIFTED_ONLY: bool = false;

// `Params::axle_count`: the number of axles as an index bound (`n_axles as usize`; the scenario
// layer keeps it within MAX_AXLES, the `min` only keeps a broken block inside the arrays).
fn axle_count() -> u32 {
    if AXLES != 0u {
        return AXLES;
    }
    return min(u32(P.n_axles), MAX_AXLES);
}
