//! `src/rgeojson/`: reading documents (format §1–2).

mod appendix;
mod bad_input;
mod containers;
mod export;
mod limits;
mod repeats;
mod rings;
mod table;
mod zones;
