//! The paper's studies: Fig. 6 (vibration magnitude against carrier frequency) and Fig. 7
//! (x-y trajectory with different carrier frequencies), plus the signal analysis they need.

pub mod fig6;
pub mod fig7;
pub mod signal;
