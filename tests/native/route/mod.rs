//! `src/route/`: route checks and planning (format §5).

mod check;
mod plan;
