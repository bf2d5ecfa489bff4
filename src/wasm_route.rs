//! The JavaScript binding of routes (`checkRoute`, `planRoute`): translation only.
