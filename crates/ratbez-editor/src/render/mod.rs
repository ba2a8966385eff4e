//! What the views draw, as screen-space primitives: painted by egui ([`paint`]), written as SVG and
//! rasterised to PNG ([`export`]), so an export is exactly what is on screen. Colours live in [`palette`].

pub mod export;
pub mod legend;
pub mod paint;
pub mod palette;

pub use palette::BACKGROUND;

/// RGBA, 8 bits each.
pub type Rgba = [u8; 4];

/// One primitive, in screen pixels.
#[derive(Debug, Clone, PartialEq)]
pub enum Prim {
    Polyline {
        points: Vec<[f32; 2]>,
        width: f32,
        colour: Rgba,
    },
    /// Disjoint line segments (teeth, ticks, grid) sharing one stroke.
    Lines {
        lines: Vec<[[f32; 2]; 2]>,
        width: f32,
        colour: Rgba,
    },
    Disc {
        centre: [f32; 2],
        radius: f32,
        colour: Rgba,
    },
    Square {
        centre: [f32; 2],
        half: f32,
        colour: Rgba,
    },
    /// Filled triangles with a colour per vertex (the 3-D view's shaded surface, back to front).
    Triangles {
        points: Vec<[f32; 2]>,
        colours: Vec<Rgba>,
        indices: Vec<u32>,
    },
}

/// A built scene: a rectangle of the screen and what is drawn in it, back to front.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Where the GPU-rendered surface image goes among the primitives (3-D view), if it is drawn so.
    pub image_at: Option<usize>,
    pub min: [f32; 2],
    pub size: [f32; 2],
    pub background: Rgba,
    pub prims: Vec<Prim>,
}
