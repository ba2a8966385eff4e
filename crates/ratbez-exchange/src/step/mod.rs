//! STEP (ISO 10303-21 files of AP214): read and write.

mod curves;
mod entities;
mod faces;
pub mod part21;
mod read;
mod trims;
mod units;
mod write;

pub use read::read_step;
pub use write::{real, write_step};
