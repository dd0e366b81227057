// The workgroup counts of the lifted and the whole kernel's indirect dispatches (a module of its
// own, one invocation): from the lengths of their lists (`integrate.wgsl`, `lists`), which the
// kernels before them have just written. The args are the dispatches' arguments, so they cannot
// be a binding of those kernels: this pass stands between (`exec.rs`).

override WORKGROUP_SIZE: u32 = 64u;

// `lists` of integrate.wgsl: element 0 counts the whole kernel's vehicles, element 1 the lifted
// kernel's.
@group(0) @binding(0) var<storage, read> lists: array<u32>;
// (x, y, z) of the whole kernel's dispatch, then of the lifted kernel's.
@group(0) @binding(1) var<storage, read_write> args: array<u32, 6>;

@compute @workgroup_size(1)
fn groups() {
    let w = (lists[0] + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE;
    let l = (lists[1] + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE;
    args = array<u32, 6>(w, 1u, 1u, l, 1u, 1u);
}
