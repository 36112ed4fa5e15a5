//! The model against independent facts: the paper's equations and conclusions, the stick band, the optional effects, the event solver, and a plain C reference of the paper's RK4.
//! One test binary, a module per file.

mod c_reference;
mod directional_derivatives;
mod effects;
mod event_solver;
mod paper_conclusions;
mod paper_equations;
mod stick_slip;
