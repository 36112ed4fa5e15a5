//! The model against independent facts: the paper's equations and conclusions, the stick band, the optional effects, and the event solver.
//! One test binary, a module per file.

mod directional_derivatives;
mod effects;
mod event_solver;
mod paper_conclusions;
mod paper_equations;
mod stick_slip;
