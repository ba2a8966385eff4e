//! Surface criteria: minimum-energy twist weights (ch. 4, closed form), the plate criterion at the corners
//! or at boundary points (ch. 5.2-5.3), jointly over a grid of patches (§5.4), and the stiffness criterion
//! of triangular patches (ch. 6).

mod corner_plate;
mod fair;
mod plate;
mod plate_nodes;
mod triangle;
mod twist;

pub use fair::{
    default_spec, energy_patch, energy_surface, energy_surface_each, fair_patch, fair_surface, faired_as,
    grid_has_nothing_to_fair, FairedAs,
};
pub use plate::{PlateCriterion, PlateNormalisation};
pub use triangle::{triangle_stiffness, TRIANGLE_DIRECTIONS};
pub use twist::{twist_weights, twist_weights_in_grid, TwistCorner, TwistRefusal};
