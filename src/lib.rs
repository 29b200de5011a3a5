//! qmep: memory formation under cyclic shear in the quenched mesoscopic elasto-plastic model.
//!
//! Layers, each using only those above it in this list: [`model`] (the physics core).

pub mod model;
