//! `src/raster/`: tiles and pixel grids (format §4).

mod images;
mod reference;
mod tiles;
