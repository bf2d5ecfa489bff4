//! `src/field/`: units and the field Ω (format §3).

mod evaluation;
mod golden;
mod gradient;
pub(crate) mod larp;
mod live;
mod properties;
pub(crate) mod units;
