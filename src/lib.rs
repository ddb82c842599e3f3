//! # envsim
//!
//! Tyre terrain-envelope filtering (single contact point, rigid wheel follower,
//! Schmeitz's tandem elliptical cam) and vertical rigid-ring tyre response.
//!
//! This facade re-exports the library crates, so Rust users need one
//! dependency, and holds the composition (pipelines, the reference study) that
//! both the command-line tool and the Python module call.
#![deny(missing_docs)]

pub use envsim_comfort as comfort;
pub use envsim_envelope as envelope;
pub use envsim_fatigue as fatigue;
pub use envsim_formats as formats;
pub use envsim_ringmodel as ringmodel;
pub use envsim_road as road;
pub use envsim_spectral as spectral;
pub use envsim_vehicle as vehicle;
pub mod car;
pub mod iri;
pub mod output;
pub mod pipeline;
pub mod pipeline3d;
pub mod plots;
pub mod setup;
pub mod study;
pub mod tir;
pub mod tir_inplane;
