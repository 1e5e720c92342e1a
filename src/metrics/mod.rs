//! Metrics over particle states and time series: plain functions, unit-tested on
//! hand-made data. `hydrostatic` (eq. 26 and Table 2's relative error), `curve`
//! (L1/L2/L∞ against a reference curve), `delay` (how late a series follows one),
//! `ripple` (its frame-to-frame jitter), `convergence` (observed order),
//! `side_support` (the vertical support of the water beside a side wall).

pub mod convergence;
pub mod grid_convergence;
pub mod gaussian;
pub mod bubble_front;
pub mod colour;
pub mod colour_contour;
pub mod curve;
pub mod delay;
pub mod ripple;
pub mod hydrostatic;
pub mod side_support;
pub mod wall_load;
