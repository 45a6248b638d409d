//! Drag laws for Sablier: the built-in correlations and the loader of third-party laws
//! from shared libraries.
//!
//! # Convention
//!
//! Every law returns, per grain, β (kg m⁻³ s⁻¹) such that the fluid's drag on the grain
//! is F = β V (w − v): w the interstitial fluid velocity, v the grain's, V its volume
//! (π r² per unit depth in 2D). The −V ∇p force is not part of β; the coupling adds it.
//! Each law's doc comment gives its formula, its source, its validity range and which
//! slip its Reynolds number uses: interstitial |w − v| (isolated-sphere laws, MigFlow)
//! or superficial ε |w − v| (suspension and bed laws). The normalised form of
//! ORACLES.md §3, F_d = 3π μ d U_s F with U_s = ε |w − v|, is β = 18 μ ε F / d².
//!
//! | name | law |
//! |---|---|
//! | `stokes` | [`isolated::Stokes`] |
//! | `schiller-naumann` | [`isolated::SchillerNaumann`] |
//! | `di-felice` | [`voidage::DiFelice`] |
//! | `wen-yu` | [`voidage::WenYu`] |
//! | `ergun` | [`voidage::Ergun`] |
//! | `gidaspow` | [`voidage::Gidaspow`] |
//! | `beetstra` | [`resolved::Beetstra`] |
//! | `tenneti` | [`resolved::Tenneti`] |
//! | `migflow` | [`migflow::MigFlow`] |
//!
//! # The C ABI of drag-law libraries (version 1)
//!
//! `[drag] law = { library = "path/to/libmylaws.so", name = "my-law", params = { ... } }`
//! loads a law from a shared library (a relative path starts at the case file's
//! folder). The library exports these `extern "C"` functions over plain data; the C
//! declarations are in `include/sablier_drag.h`, and `plugins/drag-example` is a
//! template in Rust.
//!
//! ```c
//! typedef struct SablierDragInput {   /* one grain, 40 bytes, no padding */
//!     double porosity;         /* ε in (0, 1] */
//!     double slip_speed;       /* interstitial |w − v| (m/s), ≥ 0 */
//!     double diameter;         /* d (m) */
//!     double fluid_density;    /* ρ_f (kg/m³) */
//!     double fluid_viscosity;  /* μ_f (Pa s) */
//! } SablierDragInput;
//!
//! uint32_t sablier_drag_abi_version(void);   /* SABLIER_DRAG_ABI_VERSION, 1 */
//! size_t   sablier_drag_input_size(void);    /* sizeof(SablierDragInput) */
//! int32_t  sablier_drag_create(const char *name, const char *params_toml,
//!                              void **law, char *error, size_t error_capacity);
//! int32_t  sablier_drag_coefficients(const void *law, const SablierDragInput *inputs,
//!                                    size_t n, double *beta,
//!                                    char *error, size_t error_capacity);
//! int32_t  sablier_drag_outside_range(const void *law, const SablierDragInput *input,
//!                                     char *message, size_t message_capacity);
//! void     sablier_drag_destroy(void *law);
//! ```
//!
//! - Sablier reads `sablier_drag_abi_version` first and refuses any other version, then
//!   refuses a library whose `sablier_drag_input_size` differs from its own row. Both
//!   are input errors (exit code 2), as are a missing file or symbol.
//! - `sablier_drag_create` gets the law's name and its `params` table as TOML text
//!   (empty when there is none), both NUL-terminated UTF-8. It returns 0 and sets
//!   `*law` to an opaque handle, or a non-zero status with a NUL-terminated message in
//!   `error` (at most `error_capacity` bytes, NUL included). An unknown name or bad
//!   parameter is refused here, and the run does not start.
//! - `sablier_drag_coefficients` writes β for `n` grains into `beta` (the convention
//!   above) and returns 0, or a non-zero status with a message: the run then stops,
//!   naming the library and the law. Sablier also stops on a β that is not finite and
//!   ≥ 0. It must not allocate per call if it is to be fast (it runs every fluid step).
//! - `sablier_drag_outside_range` returns non-zero, with a message, when the input lies
//!   outside the range the law was fitted on (the fluid warns once per run), else 0.
//! - `sablier_drag_destroy` frees the handle; Sablier calls it once. The library itself
//!   is never unloaded.
//! - Sablier calls the functions of one handle from one thread at a time, not always
//!   the same thread. No panic or C++ exception may cross these functions: catch it and
//!   return a non-zero status with its message (unwinding out of `extern "C"` aborts).

pub mod isolated;
pub mod law;
pub mod library;
pub mod migflow;
pub mod resolved;
pub mod voidage;

use sablier_framework::Registry;
use sablier_framework::registry::{DRAG_LIBRARY, Factory};

use law::build;

/// Registers the built-in laws and the library loader.
pub fn register(registry: &mut Registry) {
    registry.add(
        "stokes",
        "isolated sphere, Stokes (1851): β = 18 μ/d²",
        Factory::Drag(build::<isolated::Stokes>),
    );
    registry.add(
        "schiller-naumann",
        "isolated sphere, Schiller & Naumann (1933): interstitial Re",
        Factory::Drag(build::<isolated::SchillerNaumann>),
    );
    registry.add(
        "di-felice",
        "Di Felice (1994) voidage function ε^(−χ), superficial Re",
        Factory::Drag(build::<voidage::DiFelice>),
    );
    registry.add(
        "wen-yu",
        "Wen & Yu (1966), ε^(−3.65), superficial Re",
        Factory::Drag(build::<voidage::WenYu>),
    );
    registry.add(
        "ergun",
        "Ergun (1952) packed-bed drag, superficial Re",
        Factory::Drag(build::<voidage::Ergun>),
    );
    registry.add(
        "gidaspow",
        "Gidaspow (1994): Ergun for ε < 0.8, Wen & Yu above",
        Factory::Drag(build::<voidage::Gidaspow>),
    );
    registry.add(
        "beetstra",
        "Beetstra, van der Hoef & Kuipers (2007) lattice-Boltzmann fit, superficial Re",
        Factory::Drag(build::<resolved::Beetstra>),
    );
    registry.add(
        "tenneti",
        "Tenneti, Garg & Subramaniam (2011) immersed-boundary fit, superficial Re",
        Factory::Drag(build::<resolved::Tenneti>),
    );
    registry.add(
        "migflow",
        "the 2D drag MigFlow 1.4 computes (γ = f μ/2), interstitial Re",
        Factory::Drag(build::<migflow::MigFlow>),
    );
    registry.add(
        DRAG_LIBRARY,
        "a law from a shared library: law = { library = \"...\", name = \"...\" }",
        Factory::Drag(library::build),
    );
}

#[cfg(test)]
mod tests {
    use std::mem::{offset_of, size_of};

    use sablier_framework::plugin::DragInput;

    use super::*;

    #[test]
    fn the_row_layout_is_the_one_the_header_documents() {
        assert_eq!(size_of::<DragInput>(), 40);
        assert_eq!(offset_of!(DragInput, porosity), 0);
        assert_eq!(offset_of!(DragInput, slip_speed), 8);
        assert_eq!(offset_of!(DragInput, diameter), 16);
        assert_eq!(offset_of!(DragInput, fluid_density), 24);
        assert_eq!(offset_of!(DragInput, fluid_viscosity), 32);
    }

    #[test]
    fn built_in_laws_refuse_parameters_naming_the_key() {
        let mut registry = Registry::default();
        register(&mut registry);
        let mut params = toml::Table::new();
        params.insert("exponent".into(), toml::Value::Float(2.0));
        for (name, entry) in &registry.drag {
            if *name == DRAG_LIBRARY {
                continue;
            }
            let setup = sablier_framework::registry::DragSetup {
                params: &params,
                library: None,
                case_dir: std::path::Path::new("."),
            };
            let error = (entry.factory)(&setup).err().expect("refused");
            assert_eq!(
                error.key.as_deref(),
                Some("drag.exponent"),
                "{name}: {error}"
            );
            let empty = toml::Table::new();
            let setup = sablier_framework::registry::DragSetup {
                params: &empty,
                ..setup
            };
            assert!((entry.factory)(&setup).is_ok(), "{name}");
        }
        assert_eq!(registry.drag.len(), 10);
    }
}
