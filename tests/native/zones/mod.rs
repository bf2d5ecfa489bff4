//! Zone formats: ED-318 and ED-269 (format §9), sun events against an almanac.

pub mod almanac;
mod formats;
mod samples;
mod sun;
