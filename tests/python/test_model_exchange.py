"""Both FMUs as Model Exchange FMUs in fmpy, whose own solvers integrate the wrist and
locate its events, against the co-simulation FMU's event-accurate solver at a tight
tolerance (the same FMU, its other interface: an independent integration of the model).

The run is the Fig. 7 case of the paper: both references at 0, the default rig, 2 s; x
vibrates at its 14 Hz carrier and y at 16 Hz, each axis switching its valves twice a
carrier period and its piston reversing (sticking and breaking loose) as often.
"""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

STOP = 2.0
INTERVAL = 1e-3
AXES = ["x", "y"]
OUTPUTS = [f"{a}.{name}" for a in AXES for name in ["position", "velocity", "valve1", "valve2"]]


def model_exchange(fmu, solver="CVode", stop=STOP, interval=INTERVAL, record_events=False,
                   **options):
    return simulate_fmu(str(fmu), fmi_type="ModelExchange", solver=solver, stop_time=stop,
                        output_interval=interval, output=OUTPUTS, record_events=record_events,
                        **options)


def co_simulation(fmu, stop=STOP, interval=INTERVAL):
    # The event-accurate solver at a tolerance far below the 10 um asked of the ME run.
    return simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=stop,
                        output_interval=interval, output=OUTPUTS,
                        start_values={"tolerance": 1e-9})


def switchings(values):
    return np.count_nonzero(np.diff(values))


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_both_interfaces_are_declared_and_validate(which, request):
    fmu = request.getfixturevalue(which)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    assert md.numberOfEventIndicators == 8, "comparator, motion, end stop, plateau per axis"
    # 13 states per axis (the paper's five and the effects'), the supply pressure.
    states = [d.variable.derivative for d in md.derivatives]
    assert len(states) == 27
    assert [s.name for s in states[:4]] == ["x.state.position", "x.state.velocity",
                                            "x.state.p1", "x.state.p2"]
    assert all(d.variable.name == f"der({s.name})" for d, s in zip(md.derivatives, states))


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_cvode_reproduces_the_event_accurate_co_simulation_within_10_um(which, request):
    fmu = request.getfixturevalue(which)
    me = model_exchange(fmu, relative_tolerance=1e-6)
    cs = co_simulation(fmu)
    assert np.array_equal(me["time"], cs["time"])
    for axis in AXES:
        name = f"{axis}.position"
        dx = np.abs(me[name] - cs[name]).max()
        print(f"{which} {name}: max |ME - CS| = {dx:.2e} m over a {np.ptp(cs[name]):.2e} m swing")
        assert dx <= 10e-6, name
        assert np.ptp(cs[name]) > 1e-3, "the wrist vibrates (Fig. 7)"


def carrier_frequency(fmu, axis):
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    return float(variables[f"{axis}.carrier_frequency"].start)


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_comparator_events_per_carrier_period_equal_the_co_simulations(which, request):
    # Each comparator crossing commands both spools (eq. 3, S2 = -S1); a spool switches
    # tau_on or tau_off later, so its switchings count the crossings.
    fmu = request.getfixturevalue(which)
    me = model_exchange(fmu, relative_tolerance=1e-6)
    cs = co_simulation(fmu)
    for axis in AXES:
        f = carrier_frequency(fmu, axis)
        edges = np.arange(0.0, STOP + 1e-9, 1.0 / f)
        for valve in ["valve1", "valve2"]:
            name = f"{axis}.{valve}"
            when = lambda r: r["time"][1:][np.diff(r[name]) != 0]
            per_me = np.histogram(when(me), edges)[0]
            per_cs = np.histogram(when(cs), edges)[0]
            assert np.array_equal(per_me, per_cs), name
            # Twice per period once the vibration has set in (Fig. 7).
            assert set(per_cs[2:]) <= {1, 2, 3} and per_cs[2:].mean() == pytest.approx(2, abs=0.2)


def start_value(fmu, name):
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    return float(variables[name].start)


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_each_stick_slip_reversal_costs_a_bounded_number_of_events(which, request):
    # Every event fmpy handles is a time event (a spool movement tau_on or tau_off after a
    # comparator crossing, a carrier corner) or a state event: the comparator's, or the
    # friction law's at a reversal (the plateau |v| <= fv reached, velocity through 0 and
    # sticking, breaking loose, the plateau left: four). Each event is classified by its
    # time: a valve output changes at a spool movement, the comparator crossing is the
    # delay before one, a corner is at an odd multiple of a quarter carrier period. What
    # is left are the friction law's events, counted around each reversal of either axis
    # (between the midpoints to the reversals before and after it). Chattering at
    # stick/slip would give dozens at one reversal.
    fmu = request.getfixturevalue(which)
    me = model_exchange(fmu, relative_tolerance=1e-6, record_events=True)
    t = me["time"]
    event = np.nonzero(np.diff(t) == 0)[0]  # rows event (before) and event + 1 (after)
    times = t[event]
    valves = [f"{a}.valve{k}" for a in AXES for k in (1, 2)]
    spool = np.any([me[v][event] != me[v][event + 1] for v in valves], axis=0)
    delays = {start_value(fmu, f"{a}.valve_delay_{d}") for a in AXES for d in ("on", "off")}
    timed = spool.copy()
    for d in delays:
        timed |= np.isclose(times[:, None] + d, times[spool][None, :], rtol=0, atol=1e-9).any(1)
    for axis in AXES:
        phase = 2 * carrier_frequency(fmu, axis) * times - 0.5
        timed |= np.abs(phase - np.round(phase)) < 1e-6
    regular = me[np.concatenate([[True], np.diff(t) != 0])]
    reversals = []
    for axis in AXES:
        moving = regular[f"{axis}.velocity"] != 0
        signs, at = np.sign(regular[f"{axis}.velocity"][moving]), regular["time"][moving]
        k = np.nonzero(np.diff(signs))[0]
        reversals.extend(0.5 * (at[k] + at[k + 1]))
        assert len(k) >= 2 * STOP * carrier_frequency(fmu, axis) - 4, f"{axis} reverses twice a period"
    reversals = np.sort(reversals)
    edges = np.concatenate([[0.0], 0.5 * (reversals[1:] + reversals[:-1]), [np.inf]])
    friction = np.histogram(times[~timed], bins=edges)[0]
    print(f"{which}: {len(times)} events, {np.count_nonzero(~timed)} of the friction law at "
          f"{len(reversals)} reversals: {friction.mean():.2f} per reversal, at most {friction.max()}")
    assert friction.max() <= 8, "twice the friction law's four transitions"
    assert friction.mean() <= 4.5


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_a_fixed_step_euler_that_ignores_the_events_timing_keeps_the_vibration(which, request):
    # fmpy's Euler takes one step per output interval (10 us here), stops on the time
    # events the FMU announces and sees a state event only at the end of the step that
    # crossed it: the PWM must survive that.
    fmu = request.getfixturevalue(which)
    stop, h = 0.5, 1e-5
    me = model_exchange(fmu, solver="Euler", stop=stop, interval=h, step_size=h)
    cs = co_simulation(fmu, stop=stop, interval=h)
    for axis in AXES:
        f = carrier_frequency(fmu, axis)
        position = me[f"{axis}.position"]
        late = me["time"] > 0.1
        swing, reference = np.ptp(position[late]), np.ptp(cs[f"{axis}.position"][late])
        print(f"{which} Euler {axis}: swing {swing:.2e} m, co-simulation {reference:.2e} m")
        assert reference > 3e-4 and swing > 0.9 * reference, f"{axis} vibrates"
        assert switchings(me[f"{axis}.valve1"]) == switchings(cs[f"{axis}.valve1"])
        assert switchings(me[f"{axis}.valve1"]) >= 2 * stop * f - 2, "twice a period"
        dx = np.abs(position - cs[f"{axis}.position"]).max()
        print(f"{which} Euler {axis}: max |dx| = {dx:.2e} m")
        assert dx <= 2e-5, "Euler's first-order error, far below the 1 mm swing"


# Effects beyond the paper whose states the master then integrates too (the states past
# the paper's five of each axis, and the supply pressure shared by the axes).
EFFECTS = {
    "sensor_lag_and_valve_dynamics": {"x.sensor_time_constant": 0.002, "x.valve_time_constant": 0.001},
    "supply_dynamics": {"supply_volume": 1e-4, "supply_orifice_area": 5e-7},
    "tube_dynamics_and_wall_heat": {"x.tube_volume": 5e-7, "x.tube_time_constant": 0.002,
                                    "y.wall_heat_conductance": 0.05},
    "leakage_and_pressure_friction": {"x.internal_leakage": 1e-10,
                                      "y.friction_pressure_coefficient": 1e-5},
}


@pytest.mark.parametrize("effects", EFFECTS.values(), ids=EFFECTS.keys())
def test_cvode_reproduces_the_co_simulation_with_effects_on(fmu2, effects):
    stop = 1.0
    me = model_exchange(fmu2, stop=stop, relative_tolerance=1e-6, start_values=effects)
    cs = simulate_fmu(str(fmu2), stop_time=stop, output_interval=INTERVAL, output=OUTPUTS,
                      start_values=dict(effects, tolerance=1e-9))
    for axis in AXES:
        name = f"{axis}.position"
        assert np.abs(me[name] - cs[name]).max() <= 10e-6, name
        assert np.ptp(cs[name]) > 3e-4, f"{name} vibrates"
