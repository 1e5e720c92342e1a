//! Report building blocks, independent of the studies: number formatting
//! (`format`), Markdown/CSV tables (`table`), SVG line and point charts with
//! plotters' SVG backend (`plot`), particle scatter pictures (`scatter`), and the provenance stamp (`meta`: git commit
//! and date) that `index.html` states.

pub mod format;
pub mod meta;
pub mod plot;
pub mod raster;
pub mod scatter;
pub mod table;
