//! Private memory of one invocation of the `integrate` kernel, counted from naga's IR of the
//! module the backend compiles: the module-scope `var<private>` variables the
//! entry point reaches, and the function-local `var`s of the entry point and of every function it
//! calls. Sizes are naga's layouts of the WGSL types.
//!
//! A `let` of a struct or array type (a whole copy, e.g. the state kept to undo a step) counts as
//! a function-local variable. What is not counted: scalar and vector `let` values and function
//! arguments (SSA values, registers or spills at the compiler's choice). What a driver really keeps per invocation can be less (dead or
//! register-allocated variables) or more (spills); this is what the kernel, as written, asks for.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use super::shader::{shader_source_with, ParamsIn, ENTRY_POINT};

/// One variable and its size.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PrivateVar {
    /// Its WGSL name.
    pub name: String,
    /// Its size, bytes.
    pub bytes: usize,
}

/// The private memory of one invocation, counted from the module.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PrivateMemory {
    /// The module-scope `var<private>` variables any function reachable from the entry point
    /// uses, largest first.
    pub module_vars: Vec<PrivateVar>,
    /// Their sum, bytes.
    pub module_bytes: usize,
    /// The function-local `var`s (and struct or array `let`s) of the entry point and every
    /// function it reaches, each counted once, summed, bytes.
    pub function_bytes_total: usize,
    /// The largest sum of function-local `var`s along one call chain from the entry point, bytes:
    /// what is live at once when no function is inlined and merged.
    pub function_bytes_deepest: usize,
    /// That call chain, from the entry point: each function with the bytes of its own locals.
    pub deepest_chain: Vec<PrivateVar>,
    /// `module_bytes + function_bytes_deepest`: the private memory one invocation asks for.
    pub per_invocation_bytes: usize,
    /// Functions reachable from the entry point (itself included).
    pub functions: usize,
}

/// What one function calls and which globals its expressions name.
fn walk_block(block: &naga::Block, calls: &mut BTreeSet<naga::Handle<naga::Function>>) {
    for stmt in block.iter() {
        match stmt {
            naga::Statement::Block(b) => walk_block(b, calls),
            naga::Statement::If { accept, reject, .. } => {
                walk_block(accept, calls);
                walk_block(reject, calls);
            }
            naga::Statement::Switch { cases, .. } => {
                for c in cases {
                    walk_block(&c.body, calls);
                }
            }
            naga::Statement::Loop {
                body, continuing, ..
            } => {
                walk_block(body, calls);
                walk_block(continuing, calls);
            }
            naga::Statement::Call { function, .. } => {
                calls.insert(*function);
            }
            _ => {}
        }
    }
}

/// Why a module's private memory could not be counted.
#[derive(Debug, thiserror::Error)]
pub enum PrivateMemError {
    /// The WGSL does not parse; `rendered` is naga's report with the source lines.
    #[error("{rendered}")]
    Parse {
        rendered: String,
        #[source]
        source: naga::front::wgsl::ParseError,
    },
    /// naga cannot lay out its types.
    #[error("naga layouter: {0}")]
    Layout(#[source] naga::proc::LayoutError),
    /// The module does not validate; `rendered` is naga's report with the source lines.
    #[error("{rendered}")]
    Invalid {
        rendered: String,
        #[source]
        source: Box<naga::WithSpan<naga::valid::ValidationError>>,
    },
    /// The module has no kernel entry point.
    #[error("no entry point {}", ENTRY_POINT)]
    NoEntryPoint,
}

/// Counts the private memory of `ENTRY_POINT` in the WGSL `source`.
pub fn count(source: &str) -> Result<PrivateMemory, PrivateMemError> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| PrivateMemError::Parse {
        rendered: e.emit_to_string(source),
        source: e,
    })?;
    let mut layouter = naga::proc::Layouter::default();
    layouter
        .update(module.to_ctx())
        .map_err(PrivateMemError::Layout)?;
    let size = |ty: naga::Handle<naga::Type>| layouter[ty].size as usize;
    let valid = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| PrivateMemError::Invalid {
        rendered: e.emit_to_string(source),
        source: Box::new(e),
    })?;
    let ep_index = module
        .entry_points
        .iter()
        .position(|e| e.name == ENTRY_POINT)
        .ok_or(PrivateMemError::NoEntryPoint)?;
    // Bytes of the struct and array `let`s of a function.
    let let_bytes = |f: &naga::Function, fi: &naga::valid::FunctionInfo| -> usize {
        f.named_expressions
            .keys()
            .map(|&e| fi[e].ty.inner_with(&module.types))
            .filter(|t| {
                matches!(
                    t,
                    naga::TypeInner::Struct { .. } | naga::TypeInner::Array { .. }
                )
            })
            .map(|t| t.size(module.to_ctx()) as usize)
            .sum()
    };
    let ep = &module.entry_points[ep_index];

    // A function: its name, its locals' bytes, its callees, the globals it names.
    type Node = naga::Handle<naga::Function>;
    struct Info {
        name: String,
        local_bytes: usize,
        calls: BTreeSet<Node>,
        globals: BTreeSet<naga::Handle<naga::GlobalVariable>>,
    }
    let info_of = |f: &naga::Function, fi: &naga::valid::FunctionInfo, name: String| {
        let mut calls = BTreeSet::new();
        walk_block(&f.body, &mut calls);
        let globals = f
            .expressions
            .iter()
            .filter_map(|(_, e)| match e {
                naga::Expression::GlobalVariable(g) => Some(*g),
                _ => None,
            })
            .collect();
        Info {
            local_bytes: f
                .local_variables
                .iter()
                .map(|(_, v)| size(v.ty))
                .sum::<usize>()
                + let_bytes(f, fi),
            name,
            calls,
            globals,
        }
    };
    let entry = info_of(
        &ep.function,
        valid.get_entry_point(ep_index),
        ep.name.clone(),
    );
    let mut infos: BTreeMap<Node, Info> = BTreeMap::new();
    let mut todo: Vec<Node> = entry.calls.iter().copied().collect();
    while let Some(h) = todo.pop() {
        if infos.contains_key(&h) {
            continue;
        }
        let f = &module.functions[h];
        let i = info_of(
            f,
            &valid[h],
            f.name.clone().unwrap_or_else(|| format!("{h:?}")),
        );
        todo.extend(i.calls.iter().copied());
        infos.insert(h, i);
    }

    // Module-scope privates used anywhere reachable.
    let mut used: BTreeSet<naga::Handle<naga::GlobalVariable>> = entry.globals.clone();
    for i in infos.values() {
        used.extend(i.globals.iter().copied());
    }
    let mut module_vars: Vec<PrivateVar> = used
        .iter()
        .map(|&g| &module.global_variables[g])
        .filter(|g| g.space == naga::AddressSpace::Private)
        .map(|g| PrivateVar {
            name: g.name.clone().unwrap_or_default(),
            bytes: size(g.ty),
        })
        .collect();
    module_vars.sort_by(|a, b| b.bytes.cmp(&a.bytes).then(a.name.cmp(&b.name)));
    let module_bytes = module_vars.iter().map(|v| v.bytes).sum();

    // Deepest call chain (WGSL forbids recursion, so the call graph is a DAG).
    fn deepest(
        h: Node,
        infos: &BTreeMap<Node, Info>,
        memo: &mut BTreeMap<Node, (usize, Vec<Node>)>,
    ) -> (usize, Vec<Node>) {
        if let Some(m) = memo.get(&h) {
            return m.clone();
        }
        let i = &infos[&h];
        let mut best = (0, Vec::new());
        for &c in &i.calls {
            let d = deepest(c, infos, memo);
            if d.0 > best.0 {
                best = d;
            }
        }
        let mut chain = vec![h];
        chain.extend(best.1);
        let r = (i.local_bytes + best.0, chain);
        memo.insert(h, r.clone());
        r
    }
    let mut memo = BTreeMap::new();
    let mut best = (0, Vec::new());
    for &c in &entry.calls {
        let d = deepest(c, &infos, &mut memo);
        if d.0 > best.0 {
            best = d;
        }
    }
    let function_bytes_deepest = entry.local_bytes + best.0;
    let mut deepest_chain = vec![PrivateVar {
        name: entry.name.clone(),
        bytes: entry.local_bytes,
    }];
    deepest_chain.extend(best.1.iter().map(|h| PrivateVar {
        name: infos[h].name.clone(),
        bytes: infos[h].local_bytes,
    }));
    let function_bytes_total =
        entry.local_bytes + infos.values().map(|i| i.local_bytes).sum::<usize>();
    Ok(PrivateMemory {
        module_vars,
        module_bytes,
        function_bytes_total,
        function_bytes_deepest,
        deepest_chain,
        per_invocation_bytes: module_bytes + function_bytes_deepest,
        functions: 1 + infos.len(),
    })
}

/// [`count`] of the module the backend compiles with the parameters read from `params_in`.
pub fn of_kernel(params_in: ParamsIn) -> PrivateMemory {
    count(&shader_source_with(params_in, None))
        .expect("the kernel's own module parses (tests/gpu/shader_layout.rs)")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_module_without_the_kernel_is_refused() {
        assert_eq!(
            count("fn f() {}").unwrap_err().to_string(),
            format!("no entry point {ENTRY_POINT}")
        );
        assert!(matches!(
            count("fn f( {").unwrap_err(),
            PrivateMemError::Parse { .. }
        ));
        assert_eq!(
            super::super::shader::params_in_storage("")
                .unwrap_err()
                .to_string(),
            "expected `var<private> P: Params;` once in the module, found it 0 times"
        );
    }
}
