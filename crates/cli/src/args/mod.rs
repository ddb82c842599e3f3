//! The flag groups shared by several subcommands, each in its own file.
//! A subcommand file imports from here (and from `io`), never from another
//! subcommand; each group only translates flags into the library's spec
//! types ([`envsim::setup::SimulationSpec`], [`envsim::envelope::EnvelopeSpec`]).

pub mod envelope;
pub mod flags;
pub mod grid;
pub mod inplane;
pub mod plot;
pub mod refused;
pub mod run;
pub mod tyre;
