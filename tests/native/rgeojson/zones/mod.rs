//! Zone formats: ED-318 and ED-269 (format §9); sun events are tested with `time`.

mod formats;
mod samples;
