//! The right-hand side of one axis: the mass flows through the valves (eq. 8), the
//! chamber pressures (eq. 7), the piston (eq. 9) and the states of the optional effects,
//! with the discrete state held.
//!
//! Written in the scalar `S` ([`Real`]): `f64` to simulate, a dual number for the exact
//! directional derivatives of model exchange. The sliding acceleration of eq. (9) comes in
//! from the caller: the model's own friction law (`derivatives_supplied`) or the held
//! branch (`derivatives_held`).

use super::*;

/// An axis state in the scalar `S`.
type StateOf<S> = [S; AXIS_STATES];

impl AxisModel {
    /// Mass flow into a chamber at pressure `p` through its valve (eq. 8): from the supply
    /// when the valve is open, from the atmosphere (negative: exhaust) when it is closed.
    #[inline]
    pub(super) fn chamber_inflow(&self, valve_open: bool, p: f64) -> f64 {
        self.valve_inflow(valve_open, self.supply_pressure, p)
    }

    /// As `chamber_inflow`, with the supply at `supply` (Pa).
    #[inline]
    fn valve_inflow<S: Real>(&self, valve_open: bool, supply: S, p: S) -> S {
        let source = if valve_open {
            supply
        } else {
            S::constant(self.atmospheric_pressure)
        };
        self.orifice
            .mass_flow(S::constant(self.orifice_area), source, p)
    }

    /// Mass flow through a valve into its port at pressure `port`, and the part of it drawn
    /// from the supply at `supply`, kg/s. With `valve_dynamics` the spool at `opening`
    /// splits Ae between the supply path and the exhaust path (`spool.rs`).
    #[inline(always)]
    fn valve_flow<S: Real>(&self, open: bool, opening: S, supply: S, port: S) -> (S, S) {
        if self.effects.valve_time_constant > 0.0 {
            let xi = opening.clamp(0.0, 1.0);
            let from_supply = self.orifice.mass_flow(xi * self.orifice_area, supply, port);
            let from_atmosphere = self.orifice.mass_flow(
                (S::constant(1.0) - xi) * self.orifice_area,
                S::constant(self.atmospheric_pressure),
                port,
            );
            return (from_supply + from_atmosphere, from_supply);
        }
        let flow = self.valve_inflow(open, supply, port);
        (flow, if open { flow } else { S::constant(0.0) })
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
    /// (8), (9) and the effects that are on, the sliding friction on the model's Fig. 4
    /// law. Returns the mass flow the axis draws from the supply, kg/s (for
    /// `supply_dynamics`).
    #[inline]
    pub fn derivatives_supplied(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        dy: &mut AxisState,
    ) -> f64 {
        let acceleration = match d.mode {
            Mode::Stick => 0.0,
            Mode::Slip => self.piston_at(y).acceleration(y[V], self.drive(y, input)),
        };
        self.rates(y, d, input, supply, acceleration, dy)
    }

    /// `derivatives_supplied` with the sliding acceleration of eq. (9) taken on the held
    /// friction branch `hold` (`held_acceleration`), as an event-accurate solver integrates
    /// it, in the scalar `S`.
    #[inline]
    pub fn derivatives_held<S: Real>(
        &self,
        y: &StateOf<S>,
        d: &AxisDiscrete,
        input: AxisInput<S>,
        supply: S,
        hold: &SlipHold,
        dy: &mut StateOf<S>,
    ) -> S {
        let acceleration = self
            .held_acceleration(y, d, input, hold)
            .unwrap_or(S::constant(0.0));
        self.rates(y, d, input, supply, acceleration, dy)
    }

    /// The right-hand side for the piston's `acceleration` (0 while stuck): the paper's
    /// own short path when every effect is off. Returns the flow drawn from the supply.
    #[inline(always)]
    fn rates<S: Real>(
        &self,
        y: &StateOf<S>,
        d: &AxisDiscrete,
        input: AxisInput<S>,
        supply: S,
        acceleration: S,
        dy: &mut StateOf<S>,
    ) -> S {
        if self.effects.none {
            return self.paper_rates(y, d, input, supply, acceleration, dy);
        }
        let drawn = self.effect_chamber_rates(y, d, supply, dy);
        dy[X] = Self::velocity(y, d);
        dy[V] = acceleration;
        self.signal_rates(y, d, input, dy);
        drawn
    }

    /// dx/dt: the velocity while sliding, 0 while stuck (eq. 9's stick mode).
    #[inline(always)]
    fn velocity<S: Real>(y: &StateOf<S>, d: &AxisDiscrete) -> S {
        match d.mode {
            Mode::Stick => S::constant(0.0),
            Mode::Slip => y[V],
        }
    }

    /// Every effect off: eqs. (1), (7), (8), (9) exactly as the paper has them, the
    /// effects' states held. Returns the flow drawn from the supply.
    #[inline(always)]
    fn paper_rates<S: Real>(
        &self,
        y: &StateOf<S>,
        d: &AxisDiscrete,
        input: AxisInput<S>,
        supply: S,
        acceleration: S,
        dy: &mut StateOf<S>,
    ) -> S {
        let x = y[X];
        let velocity = Self::velocity(y, d);
        let area = self.piston.area;
        let m1 = self.valve_inflow(d.valve1.open, supply, y[P1]);
        let m2 = self.valve_inflow(d.valve2.open, supply, y[P2]);
        let v1 = chamber::volume(self.dead_volume, area, 1.0, x);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, x);
        dy[X] = velocity;
        dy[V] = acceleration;
        dy[P1] = chamber::pressure_rate(self.k, self.k_r_ts, y[P1], v1, velocity * area, m1);
        dy[P2] = chamber::pressure_rate(self.k, self.k_r_ts, y[P2], v2, velocity * -area, m2);
        dy[INTEGRAL] = self
            .controller
            .integral_rate(input.reference, self.sensed_position(y));
        dy[SENSOR..].fill(S::constant(0.0));
        let drawn = |open: bool, m: S| if open { m } else { S::constant(0.0) };
        drawn(d.valve1.open, m1) + drawn(d.valve2.open, m2)
    }

    /// The chamber pressures and temperatures (eq. 7, or the wall heat flow of
    /// `heat_transfer.rs`) under the net inflows of `port_flows`, and the line pressures.
    /// Returns the flow drawn from the supply.
    #[inline(always)]
    fn effect_chamber_rates<S: Real>(
        &self,
        y: &StateOf<S>,
        d: &AxisDiscrete,
        supply: S,
        dy: &mut StateOf<S>,
    ) -> S {
        let ([m1, m2], drawn) = self.port_flows(y, d, supply, dy);
        let area = self.piston.area;
        let velocity = Self::velocity(y, d);
        let v1 = chamber::volume(self.dead_volume, area, 1.0, y[X]);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, y[X]);
        if self.effects.wall_heat_conductance > 0.0 {
            (dy[P1], dy[T1]) = self.wall_rates(y[P1], y[T1], v1, velocity * area, m1);
            (dy[P2], dy[T2]) = self.wall_rates(y[P2], y[T2], v2, velocity * -area, m2);
        } else {
            let r_ts = |m: S| heat_transfer::flow_coefficient(self.flow_r_ts, m);
            dy[P1] = chamber::pressure_rate(self.k, r_ts(m1), y[P1], v1, velocity * area, m1);
            dy[P2] = chamber::pressure_rate(self.k, r_ts(m2), y[P2], v2, velocity * -area, m2);
            (dy[T1], dy[T2]) = (S::constant(0.0), S::constant(0.0));
        }
        drawn
    }

    /// The net mass flows into chambers 1 and 2 (valves, through the lines under
    /// `tube_dynamics`, less the leaks), and the flow drawn from the supply; sets the line
    /// pressure rates (eq. 7 with a rigid volume, `tube.rs`).
    #[inline(always)]
    fn port_flows<S: Real>(
        &self,
        y: &StateOf<S>,
        d: &AxisDiscrete,
        supply: S,
        dy: &mut StateOf<S>,
    ) -> ([S; 2], S) {
        let e = &self.effects;
        // The valve ports are the chambers, or the lines under `tube_dynamics`.
        let (port1, port2) = match e.line {
            Some(_) => (y[LINE1], y[LINE2]),
            None => (y[P1], y[P2]),
        };
        let (valve1, drawn1) = self.valve_flow(d.valve1.open, y[SPOOL1], supply, port1);
        let (valve2, drawn2) = self.valve_flow(d.valve2.open, y[SPOOL2], supply, port2);
        let (mut m1, mut m2) = (valve1, valve2);
        (dy[LINE1], dy[LINE2]) = (S::constant(0.0), S::constant(0.0));
        if let Some(line) = e.line {
            (m1, m2) = (line.flow(y[LINE1], y[P1]), line.flow(y[LINE2], y[P2]));
            let rate = |p: S, m: S| {
                chamber::pressure_rate(
                    self.k,
                    self.k_r_ts,
                    p,
                    S::constant(line.volume),
                    S::constant(0.0),
                    m,
                )
            };
            dy[LINE1] = rate(y[LINE1], valve1 - m1);
            dy[LINE2] = rate(y[LINE2], valve2 - m2);
        }
        if e.leaks {
            let [across, out1, out2] = self.leak_flows(y);
            m1 = m1 - (across + out1);
            m2 = m2 + (across - out2);
        }
        ([m1, m2], drawn1 + drawn2)
    }

    /// The leak flows (`leakage.rs`): across the piston from chamber 1 to 2, and from each
    /// chamber to the atmosphere, kg/s.
    #[inline(always)]
    fn leak_flows<S: Real>(&self, y: &StateOf<S>) -> [S; 3] {
        let e = &self.effects;
        let patm = S::constant(self.atmospheric_pressure);
        let law = &self.orifice;
        let across = leakage::laminar_flow(e.internal_leakage, y[P1], y[P2])
            + leakage::orifice_flow(law, e.internal_leak_area, y[P1], y[P2]);
        let out1 = leakage::laminar_flow(e.external_leakage[0], y[P1], patm)
            + leakage::orifice_flow(law, e.external_leak_area[0], y[P1], patm);
        let out2 = leakage::laminar_flow(e.external_leakage[1], y[P2], patm)
            + leakage::orifice_flow(law, e.external_leak_area[1], y[P2], patm);
        [across, out1, out2]
    }

    /// The rates of the PI integral (eq. 1, on the sensed position), of the sensor's
    /// stages (`sensor.rs`) and of the spool openings (`spool.rs`).
    #[inline(always)]
    fn signal_rates<S: Real>(
        &self,
        y: &StateOf<S>,
        d: &AxisDiscrete,
        input: AxisInput<S>,
        dy: &mut StateOf<S>,
    ) {
        let e = &self.effects;
        let zero = S::constant(0.0);
        dy[INTEGRAL] = self
            .controller
            .integral_rate(input.reference, self.sensed_position(y));
        (dy[SENSOR], dy[SENSOR_FILTER]) =
            match (e.sensor_time_constant, e.sensor_filter_time_constant) {
                (tau, 0.0) if tau > 0.0 => (sensor::reading_rate(tau, y[X], y[SENSOR]), zero),
                (tau, filter) if tau > 0.0 => (
                    sensor::reading_rate(tau, y[SENSOR_FILTER], y[SENSOR]),
                    sensor::reading_rate(filter, y[X], y[SENSOR_FILTER]),
                ),
                _ => (zero, zero),
            };
        let closing = e.valve_closing_time_constant;
        (dy[SPOOL1], dy[SPOOL2]) = match e.valve_time_constant {
            tau if tau > 0.0 => (
                spool::opening_rate(tau, closing, d.valve1.open, y[SPOOL1]),
                spool::opening_rate(tau, closing, d.valve2.open, y[SPOOL2]),
            ),
            _ => (zero, zero),
        };
    }

    /// Pressure and temperature rates of a chamber under wall heat flow (`heat_transfer.rs`).
    #[inline]
    fn wall_rates<S: Real>(&self, p: S, t: S, volume: S, volume_rate: S, m: S) -> (S, S) {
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
