//! The FEM fluid's tests against analytical flows and independent computations. They
//! live inside the crate because they reach its internals (the assembly, the LU, the
//! projection, the remeshing), which the crate does not expose.

mod cavity;
mod common;
mod coupling_side;
mod jacobian_reuse;
mod kernel;
mod newton_stop;
mod poiseuille;
mod porous;
mod projection;
mod remesh;
