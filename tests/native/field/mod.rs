//! `src/field/`: units and the field Ω (format §3).

mod golden;
mod gradient;
pub(crate) mod larp;
mod live;
mod properties;
mod units;
