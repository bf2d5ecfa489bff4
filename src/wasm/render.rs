//! `renderTile` and `renderArea`: RGBA images, with the last ramp and the scratch buffers kept
//! between calls.

use super::convert::options_from_js;
use super::Field;
use crate::call_options::CallOptionsInput;
use crate::raster::{PixelGrid, RampSpec, RenderError, RenderInput, RENDER_OPTIONS};
use crate::{Aabb, CoordMode};
use glam::DVec2;
use wasm_bindgen::prelude::*;

/// The render options, read (checked by the call that uses them).
pub(super) fn render_options(options: JsValue) -> Result<RenderInput, JsValue> {
    // Read by the options' one reader (one copy of it in the wasm), against the render's names.
    let o: CallOptionsInput = options_from_js(options, "render", RENDER_OPTIONS)?;
    Ok(o.render())
}

#[wasm_bindgen]
impl Field {
    /// Web Mercator tile `z/x/y` as straight RGBA (`size × size × 4` bytes; `size` 256 by
    /// default, 512 for devicePixelRatio 2).
    #[wasm_bindgen(js_name = renderTile, unchecked_return_type = "Uint8ClampedArray<ArrayBuffer>")]
    pub fn render_tile(
        &self,
        z: u32,
        x: u32,
        y: u32,
        #[wasm_bindgen(unchecked_optional_param_type = "TileOptions | null")] options: JsValue,
    ) -> Result<js_sys::Uint8ClampedArray, JsValue> {
        let o = render_options(options)?;
        if self.inner.mode() != CoordMode::LonLat {
            return Err(RenderError::NotLonLat.into());
        }
        let grid = PixelGrid::tile(z, x, y, o.tile_size()?)?;
        self.render(&grid, o.ramp_spec())
    }

    /// The rectangle `[minX, minY]–[maxX, maxY]` (north up) as a `width × height` RGBA image.
    #[wasm_bindgen(js_name = renderArea, unchecked_return_type = "Uint8ClampedArray<ArrayBuffer>")]
    #[allow(clippy::too_many_arguments)]
    pub fn render_area(
        &self,
        min_x: f64,
        min_y: f64,
        max_x: f64,
        max_y: f64,
        width: usize,
        height: usize,
        #[wasm_bindgen(unchecked_optional_param_type = "AreaOptions | null")] options: JsValue,
    ) -> Result<js_sys::Uint8ClampedArray, JsValue> {
        let o = render_options(options)?;
        o.check_area()?;
        let bounds = Aabb {
            min: DVec2::new(min_x, min_y),
            max: DVec2::new(max_x, max_y),
        };
        let grid = PixelGrid::area(bounds, width, height)?;
        self.render(&grid, o.ramp_spec())
    }
}

impl Field {
    /// Renders `grid` with the ramp `spec` (built once, kept while the next calls ask for it)
    /// into the kept image buffer, and returns a copy of it as a new `Uint8ClampedArray`: the
    /// one copy out of the wasm memory that the glue of a returned `Vec` makes as well, without
    /// the `Vec`'s allocation, zeroing and free per tile.
    fn render(
        &self,
        grid: &PixelGrid,
        spec: RampSpec,
    ) -> Result<js_sys::Uint8ClampedArray, JsValue> {
        let mut cache = self.cache.borrow_mut();
        let cache = &mut *cache;
        if cache.ramp.as_ref().map(|(kept, _)| kept) != Some(&spec) {
            let ramp = spec.to_ramp()?;
            cache.ramp = Some((spec, ramp));
        }
        match &cache.ramp {
            Some((_, ramp)) => {
                self.inner
                    .render_grid(grid, ramp, &mut cache.scratch, &mut cache.out);
            }
            None => cache.out.clear(),
        }
        Ok(js_sys::Uint8ClampedArray::from(&cache.out[..]))
    }
}
