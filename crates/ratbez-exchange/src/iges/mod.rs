//! IGES 5.3 (fixed format): read and write.

mod brep;
mod entries;
pub mod file;
mod read;
mod spline;
mod write;

pub use read::read_iges;
pub use write::write_iges;
