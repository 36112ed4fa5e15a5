//! The air the wrist works with: its properties, the paper's values as defaults.

/// Properties of the air (section 3, "Simulation Procedure").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    /// k, the paper's nominal 1.4.
    pub heat_capacity_ratio: f64,
    /// R, J/(kg K). The paper gives no value; 287.05 is dry air, which with k = 1.4
    /// reproduces eq. (8)'s constants 0.3965 and 1.532.
    pub gas_constant: f64,
    /// Ts, K: stagnation temperature of all air, 298.15 K as in the paper.
    pub supply_temperature: f64,
}

impl Default for Gas {
    fn default() -> Self {
        Self {
            heat_capacity_ratio: 1.4,
            gas_constant: 287.05,
            supply_temperature: 298.15,
        }
    }
}
