//! `src/route/`: route checks and planning (format §5).

mod check;
mod layers;
mod plan;
mod space_time;
mod space_time_filed;
