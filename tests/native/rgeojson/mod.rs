//! `src/rgeojson/`: reading documents (format §1–2).

mod appendix;
mod bad_input;
mod containers;
mod limits;
mod table;
mod zones;
