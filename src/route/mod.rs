//! Routes through the field: exact compliance checks and low-cost planning (DESIGN §5).
