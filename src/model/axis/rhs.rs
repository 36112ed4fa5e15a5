//! The right-hand side of one axis: the mass flows through the valves (eq. 8), the
//! chamber pressures (eq. 7), the piston (eq. 9) and the states of the optional effects,
//! with the discrete state held.

use super::*;

impl AxisModel {
    /// Mass flow into a chamber at pressure `p` through its valve (eq. 8): from the supply
    /// when the valve is open, from the atmosphere (negative: exhaust) when it is closed.
    #[inline]
    pub(super) fn chamber_inflow(&self, valve_open: bool, p: f64) -> f64 {
        self.valve_inflow(valve_open, self.supply_pressure, p)
    }

    /// As `chamber_inflow`, with the supply at `supply` (Pa).
    #[inline]
    fn valve_inflow(&self, valve_open: bool, supply: f64, p: f64) -> f64 {
        let source = if valve_open {
            supply
        } else {
            self.atmospheric_pressure
        };
        self.orifice.mass_flow(self.orifice_area, source, p)
    }

    /// Mass flow through a valve into its port at pressure `port`, and the part of it drawn
    /// from the supply at `supply`, kg/s. With `valve_dynamics` the spool at `opening`
    /// splits Ae between the supply path and the exhaust path (`spool.rs`).
    #[inline(always)]
    fn valve_flow(&self, open: bool, opening: f64, supply: f64, port: f64) -> (f64, f64) {
        if self.effects.valve_time_constant > 0.0 {
            let xi = opening.clamp(0.0, 1.0);
            let from_supply = self.orifice.mass_flow(xi * self.orifice_area, supply, port);
            let from_atmosphere = self.orifice.mass_flow(
                (1.0 - xi) * self.orifice_area,
                self.atmospheric_pressure,
                port,
            );
            return (from_supply + from_atmosphere, from_supply);
        }
        let flow = self.valve_inflow(open, supply, port);
        (flow, if open { flow } else { 0.0 })
    }

    /// Right-hand side of the axis with the discrete state held: eqs. (1), (7), (8), (9),
    /// with the supply at its constant Ps.
    #[inline]
    pub fn derivatives(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        dy: &mut AxisState,
    ) {
        self.derivatives_supplied(y, d, input, self.supply_pressure, dy);
    }

    /// Right-hand side of the axis with the valves fed at `supply` (Pa): eqs. (1), (7),
    /// (8), (9) and the effects that are on. Returns the mass flow the axis draws from the
    /// supply, kg/s (for `supply_dynamics`).
    #[inline]
    pub fn derivatives_supplied(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        dy: &mut AxisState,
    ) -> f64 {
        if self.effects.none {
            return self.paper_derivatives(y, d, input, supply, None, dy);
        }
        let e = &self.effects;
        let (x, v) = (y[X], y[V]);
        let (acceleration, velocity) = match d.mode {
            Mode::Stick => (0.0, 0.0),
            Mode::Slip => (self.piston_at(y).acceleration(v, self.drive(y, input)), v),
        };
        let area = self.piston.area;
        // The valve ports are the chambers, or the lines under `tube_dynamics`.
        let (port1, port2) = match e.line {
            Some(_) => (y[LINE1], y[LINE2]),
            None => (y[P1], y[P2]),
        };
        let (valve1, drawn1) = self.valve_flow(d.valve1.open, y[SPOOL1], supply, port1);
        let (valve2, drawn2) = self.valve_flow(d.valve2.open, y[SPOOL2], supply, port2);
        let (mut m1, mut m2) = (valve1, valve2);
        (dy[LINE1], dy[LINE2]) = (0.0, 0.0);
        if let Some(line) = e.line {
            (m1, m2) = (line.flow(y[LINE1], y[P1]), line.flow(y[LINE2], y[P2]));
            dy[LINE1] = chamber::pressure_rate(
                self.k,
                self.k_r_ts,
                y[LINE1],
                line.volume,
                0.0,
                valve1 - m1,
            );
            dy[LINE2] = chamber::pressure_rate(
                self.k,
                self.k_r_ts,
                y[LINE2],
                line.volume,
                0.0,
                valve2 - m2,
            );
        }
        if e.leaks {
            let patm = self.atmospheric_pressure;
            let law = &self.orifice;
            let across = leakage::laminar_flow(e.internal_leakage, y[P1], y[P2])
                + leakage::orifice_flow(law, e.internal_leak_area, y[P1], y[P2]);
            let out1 = leakage::laminar_flow(e.external_leakage[0], y[P1], patm)
                + leakage::orifice_flow(law, e.external_leak_area[0], y[P1], patm);
            let out2 = leakage::laminar_flow(e.external_leakage[1], y[P2], patm)
                + leakage::orifice_flow(law, e.external_leak_area[1], y[P2], patm);
            m1 -= across + out1;
            m2 += across - out2;
        }
        let v1 = chamber::volume(self.dead_volume, area, 1.0, x);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, x);
        dy[X] = velocity;
        dy[V] = acceleration;
        if e.wall_heat_conductance > 0.0 {
            (dy[P1], dy[T1]) = self.wall_rates(y[P1], y[T1], v1, area * velocity, m1);
            (dy[P2], dy[T2]) = self.wall_rates(y[P2], y[T2], v2, -area * velocity, m2);
        } else {
            let r_ts = |m: f64| heat_transfer::flow_coefficient(self.flow_r_ts, m);
            dy[P1] = chamber::pressure_rate(self.k, r_ts(m1), y[P1], v1, area * velocity, m1);
            dy[P2] = chamber::pressure_rate(self.k, r_ts(m2), y[P2], v2, -area * velocity, m2);
            (dy[T1], dy[T2]) = (0.0, 0.0);
        }
        dy[INTEGRAL] = self
            .controller
            .integral_rate(input.reference, self.sensed_position(y));
        (dy[SENSOR], dy[SENSOR_FILTER]) =
            match (e.sensor_time_constant, e.sensor_filter_time_constant) {
                (tau, 0.0) if tau > 0.0 => (sensor::reading_rate(tau, x, y[SENSOR]), 0.0),
                (tau, filter) if tau > 0.0 => (
                    sensor::reading_rate(tau, y[SENSOR_FILTER], y[SENSOR]),
                    sensor::reading_rate(filter, x, y[SENSOR_FILTER]),
                ),
                _ => (0.0, 0.0),
            };
        let closing = e.valve_closing_time_constant;
        (dy[SPOOL1], dy[SPOOL2]) = match e.valve_time_constant {
            tau if tau > 0.0 => (
                spool::opening_rate(tau, closing, d.valve1.open, y[SPOOL1]),
                spool::opening_rate(tau, closing, d.valve2.open, y[SPOOL2]),
            ),
            _ => (0.0, 0.0),
        };
        drawn1 + drawn2
    }

    /// `derivatives_supplied` with the sliding acceleration of eq. (9) taken on the held
    /// friction branch `hold` (`held_acceleration`), as an event-accurate solver integrates
    /// it: computed once on that branch rather than on the model's and then replaced.
    #[inline]
    pub fn derivatives_held(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        hold: &SlipHold,
        dy: &mut AxisState,
    ) -> f64 {
        if self.effects.none {
            return self.paper_derivatives(y, d, input, supply, Some(hold), dy);
        }
        let drawn = self.derivatives_supplied(y, d, input, supply, dy);
        if let Some(a) = self.held_acceleration(y, d, input, hold) {
            dy[V] = a;
        }
        drawn
    }

    /// `derivatives_supplied` with every effect off: eqs. (1), (7), (8), (9) exactly as the
    /// paper has them, the effects' states held; the sliding acceleration on the held
    /// friction branch when `hold` is given. Returns the flow drawn from the supply.
    #[inline(always)]
    fn paper_derivatives(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        hold: Option<&SlipHold>,
        dy: &mut AxisState,
    ) -> f64 {
        let (x, v) = (y[X], y[V]);
        let (acceleration, velocity) = match (d.mode, hold) {
            (Mode::Stick, _) => (0.0, 0.0),
            (Mode::Slip, Some(hold)) => {
                let p = &self.piston;
                let friction = Self::held_friction(&p.friction, v, hold);
                let drive = self.drive(y, input);
                ((drive - p.viscous * v - friction) / p.mass, v)
            }
            (Mode::Slip, None) => {
                let drive = self.piston.drive(y[P1], y[P2], input.load);
                (self.piston.acceleration(v, drive), v)
            }
        };
        let area = self.piston.area;
        let m1 = self.valve_inflow(d.valve1.open, supply, y[P1]);
        let m2 = self.valve_inflow(d.valve2.open, supply, y[P2]);
        let v1 = chamber::volume(self.dead_volume, area, 1.0, x);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, x);
        dy[X] = velocity;
        dy[V] = acceleration;
        dy[P1] = chamber::pressure_rate(self.k, self.k_r_ts, y[P1], v1, area * velocity, m1);
        dy[P2] = chamber::pressure_rate(self.k, self.k_r_ts, y[P2], v2, -area * velocity, m2);
        dy[INTEGRAL] = self.controller.integral_rate(input.reference, x);
        dy[SENSOR..].fill(0.0);
        let drawn = |open: bool, m: f64| if open { m } else { 0.0 };
        drawn(d.valve1.open, m1) + drawn(d.valve2.open, m2)
    }

    /// Pressure and temperature rates of a chamber under wall heat flow (`heat_transfer.rs`).
    #[inline]
    fn wall_rates(&self, p: f64, t: f64, volume: f64, volume_rate: f64, m: f64) -> (f64, f64) {
        heat_transfer::wall_rates(
            self.k,
            self.gas_constant,
            self.temperature,
            self.effects.wall_heat_conductance,
            p,
            t,
            volume,
            volume_rate,
            m,
        )
    }
}
