//! Case files: structures, overrides, loading and error location.

pub mod case;
mod load;
pub mod overrides;

pub use case::*;
pub use load::{CaseSource, locate, plugin_params};
pub use overrides::Override;
