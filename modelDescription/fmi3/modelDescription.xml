<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="VibratoryWrist" instantiationToken="{8ee1332d-ba20-5100-88fc-d87e0ce985d8}" description="PWM-controlled pneumatic vibratory wrist for robotic assembly (two axes: PI controller, PWM modulator, 3-way solenoid valves with delays, chambers, piston with friction)" version="0.1.0" generationTool="vibratory-wrist 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="VibratoryWrist" needsCompletedIntegratorStep="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="VibratoryWrist" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="J/(kg.K)">
      <BaseUnit m="2" s="-2" K="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="V/m">
      <BaseUnit kg="1" m="1" s="-3" A="-1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
    <Unit name="kg/(s.Pa)">
      <BaseUnit m="1" s="1"/>
    </Unit>
    <Unit name="N/Pa">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="W/K">
      <BaseUnit kg="1" m="2" s="-3" K="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="V.s">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="K/s">
      <BaseUnit s="-1" K="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Instantiation, initialization, steps, resets, state snapshots"/>
    <Category name="logStatusWarning" description="Calls that return Warning"/>
    <Category name="logStatusError" description="Calls that return Error: rejected calls and bad values"/>
    <Category name="logStatusFatal" description="Calls that return Fatal"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="1e-3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="x.ref" valueReference="0" description="reference position x_d (eq. 1)" causality="input" variability="continuous" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="x.load" valueReference="1" description="external load F_l (eq. 9), positive pushes towards +" causality="input" variability="continuous" unit="N" min="-1e5" max="1e5" start="0"/>
    <Float64 name="y.ref" valueReference="2" description="reference position x_d (eq. 1)" causality="input" variability="continuous" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="y.load" valueReference="3" description="external load F_l (eq. 9), positive pushes towards +" causality="input" variability="continuous" unit="N" min="-1e5" max="1e5" start="0"/>
    <Float64 name="x.position" valueReference="4" description="piston position x from mid-stroke" causality="output" variability="continuous" unit="m"/>
    <Float64 name="x.p1" valueReference="5" description="absolute pressure of chamber 1" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="x.p2" valueReference="6" description="absolute pressure of chamber 2" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="x.velocity" valueReference="7" description="piston velocity" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="x.control" valueReference="8" description="control input u of the PI controller (eq. 1)" causality="output" variability="continuous" unit="V"/>
    <Float64 name="x.valve1" valueReference="9" description="valve 1 spool: 1 open to supply, 0 open to atmosphere" causality="output" variability="discrete"/>
    <Float64 name="x.valve2" valueReference="10" description="valve 2 spool: 1 open to supply, 0 open to atmosphere" causality="output" variability="discrete"/>
    <Float64 name="x.friction" valueReference="11" description="friction force Fr on the piston (Fig. 4)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="y.position" valueReference="12" description="piston position x from mid-stroke" causality="output" variability="continuous" unit="m"/>
    <Float64 name="y.p1" valueReference="13" description="absolute pressure of chamber 1" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="y.p2" valueReference="14" description="absolute pressure of chamber 2" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="y.velocity" valueReference="15" description="piston velocity" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="y.control" valueReference="16" description="control input u of the PI controller (eq. 1)" causality="output" variability="continuous" unit="V"/>
    <Float64 name="y.valve1" valueReference="17" description="valve 1 spool: 1 open to supply, 0 open to atmosphere" causality="output" variability="discrete"/>
    <Float64 name="y.valve2" valueReference="18" description="valve 2 spool: 1 open to supply, 0 open to atmosphere" causality="output" variability="discrete"/>
    <Float64 name="y.friction" valueReference="19" description="friction force Fr on the piston (Fig. 4)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="supply_pressure" valueReference="20" description="supply pressure Ps, absolute (Table 1)" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="1" max="1e8" start="588399"/>
    <Float64 name="atmospheric_pressure" valueReference="21" description="atmospheric pressure Patm, absolute (Table 1)" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="1" max="1e8" start="98066.5"/>
    <Float64 name="supply_temperature" valueReference="22" description="stagnation temperature Ts of the air (section 3)" causality="parameter" variability="fixed" initial="exact" unit="K" min="1" max="1e4" start="298.15"/>
    <Float64 name="heat_capacity_ratio" valueReference="23" description="specific heat ratio k of the air (section 3)" causality="parameter" variability="fixed" initial="exact" min="1.0001" max="2" start="1.4"/>
    <Float64 name="gas_constant" valueReference="24" description="gas constant R of the air" causality="parameter" variability="fixed" initial="exact" unit="J/(kg.K)" min="1" max="1e5" start="287.05"/>
    <Float64 name="step_size" valueReference="25" description="step of the paper's fixed-step RK4 (section 3: 0.2 ms)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-7" max="0.1" start="2e-4"/>
    <Int32 name="solver" valueReference="26" description="integrator: 0 = event-accurate Dormand-Prince 5(4) (default), 1 = the paper's fixed-step RK4" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="tolerance" valueReference="27" description="relative tolerance of the event-accurate solver (default 1e-4)" causality="parameter" variability="fixed" initial="exact" min="1e-14" max="0.1" start="1e-4"/>
    <Float64 name="x.mass" valueReference="28" description="moving mass M (eq. 9, Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="kg" min="1e-3" max="1e3" start="2.15"/>
    <Float64 name="x.orifice_area" valueReference="29" description="effective orifice area Ae of the flow control valve, supply and exhaust paths (eq. 8)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-4" start="5.089e-8"/>
    <Float64 name="x.carrier_frequency" valueReference="30" description="PWM carrier frequency 1/Tc (eq. 2)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="1e-3" max="1e3" start="14"/>
    <Float64 name="x.kp" valueReference="31" description="proportional gain Kp (eq. 1)" causality="parameter" variability="fixed" initial="exact" min="0" max="1e3" start="1.54"/>
    <Float64 name="x.ki" valueReference="32" description="integral gain Ki (eq. 1)" causality="parameter" variability="fixed" initial="exact" min="0" max="1e3" start="0"/>
    <Float64 name="x.tau_i" valueReference="33" description="integral time constant tau_i (eq. 1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="1e6" start="0.25"/>
    <Float64 name="x.sensor_gain" valueReference="34" description="gap sensor gain Ks (eq. 1; not in the paper, 10 V/cm assumed)" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="1e-3" max="1e7" start="1e3"/>
    <Float64 name="x.piston_area" valueReference="35" description="piston area A (eqs. 7, 9; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="1e-7" max="0.1" start="1.1310000000000001e-4"/>
    <Float64 name="x.dead_volume" valueReference="36" description="chamber volume at mid-stroke V0, line included (eq. 7; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="1e-9" max="0.1" start="1.806e-6"/>
    <Float64 name="x.stroke" valueReference="37" description="stroke; end stops at +-stroke/2 (ADV-12-10: 10 mm)" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-4" max="1" start="0.01"/>
    <Float64 name="x.viscous_friction" valueReference="38" description="viscous friction coefficient B (eq. 9; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="1e6" start="73.549875"/>
    <Float64 name="x.coulomb_friction" valueReference="39" description="Coulomb friction Fcoul (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0" max="1e4" start="3.6284604999999996"/>
    <Float64 name="x.stiction_friction" valueReference="40" description="stiction Fstic above Coulomb (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0" max="1e4" start="2.6477955"/>
    <Float64 name="x.stribeck_rate" valueReference="41" description="decay rate fs of the stiction (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="s/m" min="0" max="1e6" start="350"/>
    <Float64 name="x.stribeck_velocity" valueReference="42" description="plateau velocity fv of the breakaway force (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" max="10" start="0.0054"/>
    <Float64 name="x.valve_delay_on" valueReference="43" description="solenoid valve opening delay tau_on (Table 1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="5e-3"/>
    <Float64 name="x.valve_delay_off" valueReference="44" description="solenoid valve closing delay tau_off (Table 1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0.01"/>
    <Float64 name="x.carrier_amplitude" valueReference="45" description="carrier amplitude Em (eq. 2; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="V" min="1e-6" max="1e3" start="10"/>
    <Float64 name="x.p1_initial" valueReference="46" description="initial absolute pressure of chamber 1" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="1" max="1e8" start="343232.75"/>
    <Float64 name="x.p2_initial" valueReference="47" description="initial absolute pressure of chamber 2" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="1" max="1e8" start="343232.75"/>
    <Float64 name="y.mass" valueReference="48" description="moving mass M (eq. 9, Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="kg" min="1e-3" max="1e3" start="1.7"/>
    <Float64 name="y.orifice_area" valueReference="49" description="effective orifice area Ae of the flow control valve, supply and exhaust paths (eq. 8)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-4" start="8.461e-8"/>
    <Float64 name="y.carrier_frequency" valueReference="50" description="PWM carrier frequency 1/Tc (eq. 2)" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="1e-3" max="1e3" start="16"/>
    <Float64 name="y.kp" valueReference="51" description="proportional gain Kp (eq. 1)" causality="parameter" variability="fixed" initial="exact" min="0" max="1e3" start="1.54"/>
    <Float64 name="y.ki" valueReference="52" description="integral gain Ki (eq. 1)" causality="parameter" variability="fixed" initial="exact" min="0" max="1e3" start="0"/>
    <Float64 name="y.tau_i" valueReference="53" description="integral time constant tau_i (eq. 1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="1e6" start="0.25"/>
    <Float64 name="y.sensor_gain" valueReference="54" description="gap sensor gain Ks (eq. 1; not in the paper, 10 V/cm assumed)" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="1e-3" max="1e7" start="1e3"/>
    <Float64 name="y.piston_area" valueReference="55" description="piston area A (eqs. 7, 9; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="1e-7" max="0.1" start="1.1310000000000001e-4"/>
    <Float64 name="y.dead_volume" valueReference="56" description="chamber volume at mid-stroke V0, line included (eq. 7; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="1e-9" max="0.1" start="1.806e-6"/>
    <Float64 name="y.stroke" valueReference="57" description="stroke; end stops at +-stroke/2 (ADV-12-10: 10 mm)" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-4" max="1" start="0.01"/>
    <Float64 name="y.viscous_friction" valueReference="58" description="viscous friction coefficient B (eq. 9; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="1e6" start="83.356525"/>
    <Float64 name="y.coulomb_friction" valueReference="59" description="Coulomb friction Fcoul (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0" max="1e4" start="7.7472535"/>
    <Float64 name="y.stiction_friction" valueReference="60" description="stiction Fstic above Coulomb (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0" max="1e4" start="4.118792999999999"/>
    <Float64 name="y.stribeck_rate" valueReference="61" description="decay rate fs of the stiction (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="s/m" min="0" max="1e6" start="350"/>
    <Float64 name="y.stribeck_velocity" valueReference="62" description="plateau velocity fv of the breakaway force (Fig. 4)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" max="10" start="0.0054"/>
    <Float64 name="y.valve_delay_on" valueReference="63" description="solenoid valve opening delay tau_on (Table 1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="5e-3"/>
    <Float64 name="y.valve_delay_off" valueReference="64" description="solenoid valve closing delay tau_off (Table 1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0.01"/>
    <Float64 name="y.carrier_amplitude" valueReference="65" description="carrier amplitude Em (eq. 2; Table 1)" causality="parameter" variability="fixed" initial="exact" unit="V" min="1e-6" max="1e3" start="10"/>
    <Float64 name="y.p1_initial" valueReference="66" description="initial absolute pressure of chamber 1" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="1" max="1e8" start="343232.75"/>
    <Float64 name="y.p2_initial" valueReference="67" description="initial absolute pressure of chamber 2" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="1" max="1e8" start="343232.75"/>
    <Float64 name="x.sensor_position" valueReference="68" description="gap sensor reading: the position, lagging under sensor_lag (what a rig records)" causality="output" variability="continuous" unit="m"/>
    <Float64 name="x.p_supply" valueReference="69" description="absolute pressure at the valves' supply ports: supply_pressure, or the supply volume's under supply_dynamics" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="y.sensor_position" valueReference="70" description="gap sensor reading: the position, lagging under sensor_lag (what a rig records)" causality="output" variability="continuous" unit="m"/>
    <Float64 name="y.p_supply" valueReference="71" description="absolute pressure at the valves' supply ports: supply_pressure, or the supply volume's under supply_dynamics" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="supply_volume" valueReference="72" description="effect supply_dynamics: volume behind the regulator shared by all valves (0: ideal supply)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="0" max="1" start="0"/>
    <Float64 name="supply_orifice_area" valueReference="73" description="effect supply_dynamics: effective orifice area of the regulator refilling the supply volume" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-6" start="1e-6"/>
    <Float64 name="x.internal_leakage" valueReference="74" description="effect internal_leakage: laminar conductance of the piston seal, chamber 1 to 2 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="x.external_leakage" valueReference="75" description="effect external_leakage: laminar conductance of each chamber to the atmosphere (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="x.polytropic_exponent" valueReference="76" description="effect heat_transfer: polytropic exponent n in eq. 7, 1 (isothermal) to k (0: adiabatic k, the paper)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="x.tube_volume" valueReference="77" description="effect tube_dynamics: volume of each valve-chamber line, taken out of V0 (0: lumped, the paper)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="0" max="1e-3" start="0"/>
    <Float64 name="x.tube_time_constant" valueReference="78" description="effect tube_dynamics: time constant of each line against its resistance (used when tube_volume &gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="1e-3"/>
    <Float64 name="x.valve_time_constant" valueReference="79" description="effect valve_dynamics: first-order spool travel time constant after the delay (0: instantaneous)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="x.sensor_time_constant" valueReference="80" description="effect sensor_lag: first-order time constant of the gap sensor (0: ideal sensor)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="x.constant_load" valueReference="81" description="effect constant_load: undeclared steady force added to the load, positive pushes towards +" causality="parameter" variability="fixed" initial="exact" unit="N" min="-1e3" max="1e3" start="0"/>
    <Float64 name="x.friction_pressure_coefficient" valueReference="82" description="effect pressure_dependent_friction: Coulomb friction growth per Pa of chamber gauge pressure (sum of both chambers)" causality="parameter" variability="fixed" initial="exact" unit="N/Pa" min="0" max="1e-4" start="0"/>
    <Float64 name="x.wall_heat_conductance" valueReference="83" description="effect heat_transfer, wall form: heat conductance hA of each chamber's air to its walls (0: adiabatic)" causality="parameter" variability="fixed" initial="exact" unit="W/K" min="0" max="1" start="0"/>
    <Float64 name="y.internal_leakage" valueReference="84" description="effect internal_leakage: laminar conductance of the piston seal, chamber 1 to 2 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="y.external_leakage" valueReference="85" description="effect external_leakage: laminar conductance of each chamber to the atmosphere (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="y.polytropic_exponent" valueReference="86" description="effect heat_transfer: polytropic exponent n in eq. 7, 1 (isothermal) to k (0: adiabatic k, the paper)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="y.tube_volume" valueReference="87" description="effect tube_dynamics: volume of each valve-chamber line, taken out of V0 (0: lumped, the paper)" causality="parameter" variability="fixed" initial="exact" unit="m3" min="0" max="1e-3" start="0"/>
    <Float64 name="y.tube_time_constant" valueReference="88" description="effect tube_dynamics: time constant of each line against its resistance (used when tube_volume &gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="1e-3"/>
    <Float64 name="y.valve_time_constant" valueReference="89" description="effect valve_dynamics: first-order spool travel time constant after the delay (0: instantaneous)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="y.sensor_time_constant" valueReference="90" description="effect sensor_lag: first-order time constant of the gap sensor (0: ideal sensor)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="y.constant_load" valueReference="91" description="effect constant_load: undeclared steady force added to the load, positive pushes towards +" causality="parameter" variability="fixed" initial="exact" unit="N" min="-1e3" max="1e3" start="0"/>
    <Float64 name="y.friction_pressure_coefficient" valueReference="92" description="effect pressure_dependent_friction: Coulomb friction growth per Pa of chamber gauge pressure (sum of both chambers)" causality="parameter" variability="fixed" initial="exact" unit="N/Pa" min="0" max="1e-4" start="0"/>
    <Float64 name="y.wall_heat_conductance" valueReference="93" description="effect heat_transfer, wall form: heat conductance hA of each chamber's air to its walls (0: adiabatic)" causality="parameter" variability="fixed" initial="exact" unit="W/K" min="0" max="1" start="0"/>
    <Float64 name="x.stiction_pressure_coefficient" valueReference="94" description="effect pressure_dependent_friction: stiction excess growth per Pa of chamber gauge pressure (sum of both chambers)" causality="parameter" variability="fixed" initial="exact" unit="N/Pa" min="0" max="1e-4" start="0"/>
    <Float64 name="y.stiction_pressure_coefficient" valueReference="95" description="effect pressure_dependent_friction: stiction excess growth per Pa of chamber gauge pressure (sum of both chambers)" causality="parameter" variability="fixed" initial="exact" unit="N/Pa" min="0" max="1e-4" start="0"/>
    <Float64 name="x.external_leakage_1" valueReference="96" description="effect external_leakage, one-chamber form: laminar conductance of chamber 1 alone to the atmosphere (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="x.external_leakage_2" valueReference="97" description="effect external_leakage, one-chamber form: laminar conductance of chamber 2 alone to the atmosphere (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="y.external_leakage_1" valueReference="98" description="effect external_leakage, one-chamber form: laminar conductance of chamber 1 alone to the atmosphere (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="y.external_leakage_2" valueReference="99" description="effect external_leakage, one-chamber form: laminar conductance of chamber 2 alone to the atmosphere (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-8" start="0"/>
    <Float64 name="x.charging_exponent" valueReference="100" description="effect heat_transfer, charging/discharging form: exponent of the air let in, 1 to k (0: polytropic_exponent or k)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="x.discharging_exponent" valueReference="101" description="effect heat_transfer, charging/discharging form: exponent of the air let out, 1 to k (0: polytropic_exponent or k)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="y.charging_exponent" valueReference="102" description="effect heat_transfer, charging/discharging form: exponent of the air let in, 1 to k (0: polytropic_exponent or k)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="y.discharging_exponent" valueReference="103" description="effect heat_transfer, charging/discharging form: exponent of the air let out, 1 to k (0: polytropic_exponent or k)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="x.load_stiffness" valueReference="104" description="effect constant_load, spring form: stiffness of an undeclared pull towards the stroke's centre (0: none)" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="-1e5" max="1e5" start="0"/>
    <Float64 name="y.load_stiffness" valueReference="105" description="effect constant_load, spring form: stiffness of an undeclared pull towards the stroke's centre (0: none)" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="-1e5" max="1e5" start="0"/>
    <Float64 name="x.friction_pressure_exponent" valueReference="106" description="effect pressure_dependent_friction, power-law form: exponent m of each chamber's gauge pressure, c (g1^m + g2^m) (1 bar)^(1-m) (1: linear in the gauge sum)" causality="parameter" variability="fixed" initial="exact" min="0.2" max="3" start="1"/>
    <Float64 name="y.friction_pressure_exponent" valueReference="107" description="effect pressure_dependent_friction, power-law form: exponent m of each chamber's gauge pressure, c (g1^m + g2^m) (1 bar)^(1-m) (1: linear in the gauge sum)" causality="parameter" variability="fixed" initial="exact" min="0.2" max="3" start="1"/>
    <Float64 name="supply_regulator_conductance" valueReference="108" description="effect supply_dynamics, pressure-regulator form: delivery per Pa of the supply volume's droop below Ps (0: none; with supply_orifice_area 0)" causality="parameter" variability="fixed" initial="exact" unit="kg/(s.Pa)" min="0" max="1e-7" start="0"/>
    <Float64 name="x.internal_leak_area" valueReference="109" description="effect internal_leakage, orifice form: effective area of a leak across the piston, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="y.internal_leak_area" valueReference="110" description="effect internal_leakage, orifice form: effective area of a leak across the piston, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="x.external_leak_area" valueReference="111" description="effect external_leakage, orifice form: effective area of the leak of each chamber to the atmosphere, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="y.external_leak_area" valueReference="112" description="effect external_leakage, orifice form: effective area of the leak of each chamber to the atmosphere, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="x.external_leak_area_1" valueReference="113" description="effect external_leakage, one-chamber orifice form: effective area of a leak of chamber 1 alone to the atmosphere, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="y.external_leak_area_1" valueReference="114" description="effect external_leakage, one-chamber orifice form: effective area of a leak of chamber 1 alone to the atmosphere, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="x.external_leak_area_2" valueReference="115" description="effect external_leakage, one-chamber orifice form: effective area of a leak of chamber 2 alone to the atmosphere, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="y.external_leak_area_2" valueReference="116" description="effect external_leakage, one-chamber orifice form: effective area of a leak of chamber 2 alone to the atmosphere, flowing as eq. 8 (0: sealed)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1e-7" start="0"/>
    <Float64 name="x.valve_closing_time_constant" valueReference="117" description="effect valve_dynamics, opening/closing form: time constant of the spool's travel back to closed (0: valve_time_constant's)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="y.valve_closing_time_constant" valueReference="118" description="effect valve_dynamics, opening/closing form: time constant of the spool's travel back to closed (0: valve_time_constant's)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="x.sensor_filter_time_constant" valueReference="119" description="effect sensor_lag, second-order form: time constant of a filter stage before the sensor's own lag (0: first order)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="y.sensor_filter_time_constant" valueReference="120" description="effect sensor_lag, second-order form: time constant of a filter stage before the sensor's own lag (0: first order)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1" start="0"/>
    <Float64 name="x.state.position" valueReference="121" description="continuous state: piston position x (eq. 9)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="x.state.velocity" valueReference="122" description="continuous state: piston velocity v (eq. 9)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="x.state.p1" valueReference="123" description="continuous state: absolute pressure of chamber 1 (eq. 7)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="x.state.p2" valueReference="124" description="continuous state: absolute pressure of chamber 2 (eq. 7)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="x.state.integral" valueReference="125" description="continuous state: PI integral of Ks (x_d - x) (eq. 1)" causality="local" variability="continuous" unit="V.s"/>
    <Float64 name="x.state.sensor" valueReference="126" description="continuous state: gap sensor reading, effect sensor_lag (constant while off)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="x.state.sensor_filter" valueReference="127" description="continuous state: sensor filter stage, effect sensor_lag second-order form (constant while off)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="x.state.line1" valueReference="128" description="continuous state: pressure of the line to chamber 1, effect tube_dynamics (constant while off)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="x.state.line2" valueReference="129" description="continuous state: pressure of the line to chamber 2, effect tube_dynamics (constant while off)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="x.state.spool1" valueReference="130" description="continuous state: opening of valve 1's spool, effect valve_dynamics (constant while off)" causality="local" variability="continuous"/>
    <Float64 name="x.state.spool2" valueReference="131" description="continuous state: opening of valve 2's spool, effect valve_dynamics (constant while off)" causality="local" variability="continuous"/>
    <Float64 name="x.state.t1" valueReference="132" description="continuous state: air temperature of chamber 1, effect heat_transfer wall form (constant while off)" causality="local" variability="continuous" unit="K"/>
    <Float64 name="x.state.t2" valueReference="133" description="continuous state: air temperature of chamber 2, effect heat_transfer wall form (constant while off)" causality="local" variability="continuous" unit="K"/>
    <Float64 name="y.state.position" valueReference="134" description="continuous state: piston position x (eq. 9)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="y.state.velocity" valueReference="135" description="continuous state: piston velocity v (eq. 9)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="y.state.p1" valueReference="136" description="continuous state: absolute pressure of chamber 1 (eq. 7)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="y.state.p2" valueReference="137" description="continuous state: absolute pressure of chamber 2 (eq. 7)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="y.state.integral" valueReference="138" description="continuous state: PI integral of Ks (x_d - x) (eq. 1)" causality="local" variability="continuous" unit="V.s"/>
    <Float64 name="y.state.sensor" valueReference="139" description="continuous state: gap sensor reading, effect sensor_lag (constant while off)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="y.state.sensor_filter" valueReference="140" description="continuous state: sensor filter stage, effect sensor_lag second-order form (constant while off)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="y.state.line1" valueReference="141" description="continuous state: pressure of the line to chamber 1, effect tube_dynamics (constant while off)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="y.state.line2" valueReference="142" description="continuous state: pressure of the line to chamber 2, effect tube_dynamics (constant while off)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="y.state.spool1" valueReference="143" description="continuous state: opening of valve 1's spool, effect valve_dynamics (constant while off)" causality="local" variability="continuous"/>
    <Float64 name="y.state.spool2" valueReference="144" description="continuous state: opening of valve 2's spool, effect valve_dynamics (constant while off)" causality="local" variability="continuous"/>
    <Float64 name="y.state.t1" valueReference="145" description="continuous state: air temperature of chamber 1, effect heat_transfer wall form (constant while off)" causality="local" variability="continuous" unit="K"/>
    <Float64 name="y.state.t2" valueReference="146" description="continuous state: air temperature of chamber 2, effect heat_transfer wall form (constant while off)" causality="local" variability="continuous" unit="K"/>
    <Float64 name="state.supply_pressure" valueReference="147" description="continuous state: pressure of the supply volume, effect supply_dynamics (Ps while off)" causality="local" variability="continuous" unit="Pa"/>
    <Float64 name="der(x.state.position)" valueReference="148" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s" derivative="121"/>
    <Float64 name="der(x.state.velocity)" valueReference="149" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s2" derivative="122"/>
    <Float64 name="der(x.state.p1)" valueReference="150" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="123"/>
    <Float64 name="der(x.state.p2)" valueReference="151" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="124"/>
    <Float64 name="der(x.state.integral)" valueReference="152" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="V" derivative="125"/>
    <Float64 name="der(x.state.sensor)" valueReference="153" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s" derivative="126"/>
    <Float64 name="der(x.state.sensor_filter)" valueReference="154" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s" derivative="127"/>
    <Float64 name="der(x.state.line1)" valueReference="155" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="128"/>
    <Float64 name="der(x.state.line2)" valueReference="156" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="129"/>
    <Float64 name="der(x.state.spool1)" valueReference="157" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="1/s" derivative="130"/>
    <Float64 name="der(x.state.spool2)" valueReference="158" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="1/s" derivative="131"/>
    <Float64 name="der(x.state.t1)" valueReference="159" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="K/s" derivative="132"/>
    <Float64 name="der(x.state.t2)" valueReference="160" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="K/s" derivative="133"/>
    <Float64 name="der(y.state.position)" valueReference="161" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s" derivative="134"/>
    <Float64 name="der(y.state.velocity)" valueReference="162" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s2" derivative="135"/>
    <Float64 name="der(y.state.p1)" valueReference="163" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="136"/>
    <Float64 name="der(y.state.p2)" valueReference="164" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="137"/>
    <Float64 name="der(y.state.integral)" valueReference="165" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="V" derivative="138"/>
    <Float64 name="der(y.state.sensor)" valueReference="166" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s" derivative="139"/>
    <Float64 name="der(y.state.sensor_filter)" valueReference="167" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="m/s" derivative="140"/>
    <Float64 name="der(y.state.line1)" valueReference="168" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="141"/>
    <Float64 name="der(y.state.line2)" valueReference="169" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="142"/>
    <Float64 name="der(y.state.spool1)" valueReference="170" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="1/s" derivative="143"/>
    <Float64 name="der(y.state.spool2)" valueReference="171" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="1/s" derivative="144"/>
    <Float64 name="der(y.state.t1)" valueReference="172" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="K/s" derivative="145"/>
    <Float64 name="der(y.state.t2)" valueReference="173" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="K/s" derivative="146"/>
    <Float64 name="der(state.supply_pressure)" valueReference="174" description="time derivative of the state of the same name (model exchange)" causality="local" variability="continuous" unit="Pa/s" derivative="147"/>
    <Float64 name="x.indicator.comparator" valueReference="175" description="event indicator: PWM comparator (eq. 3): u - E(t) while S1 = +1, E(t) - u while S1 = -1; an event where it falls below 0" causality="local" variability="continuous"/>
    <Float64 name="x.indicator.motion" valueReference="176" description="event indicator: sliding: v in the direction of the held friction branch (stick or reversal, Fig. 4); stuck: breakaway force minus the freeing force" causality="local" variability="continuous"/>
    <Float64 name="x.indicator.end_stop" valueReference="177" description="event indicator: sliding: half stroke minus |x| (end stop); stuck: 1" causality="local" variability="continuous"/>
    <Float64 name="x.indicator.plateau" valueReference="178" description="event indicator: sliding: distance of |v| from the plateau velocity fv of Fig. 4 on the held side; stuck: 1" causality="local" variability="continuous"/>
    <Float64 name="y.indicator.comparator" valueReference="179" description="event indicator: PWM comparator (eq. 3): u - E(t) while S1 = +1, E(t) - u while S1 = -1; an event where it falls below 0" causality="local" variability="continuous"/>
    <Float64 name="y.indicator.motion" valueReference="180" description="event indicator: sliding: v in the direction of the held friction branch (stick or reversal, Fig. 4); stuck: breakaway force minus the freeing force" causality="local" variability="continuous"/>
    <Float64 name="y.indicator.end_stop" valueReference="181" description="event indicator: sliding: half stroke minus |x| (end stop); stuck: 1" causality="local" variability="continuous"/>
    <Float64 name="y.indicator.plateau" valueReference="182" description="event indicator: sliding: distance of |v| from the plateau velocity fv of Fig. 4 on the held side; stuck: 1" causality="local" variability="continuous"/>
    <Float64 name="x.sensor_scale" valueReference="183" description="position sensor's reading per metre of piston travel over the declared Ks: the reading is sensor_scale x + sensor_offset (1: as declared)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="2" start="1"/>
    <Float64 name="y.sensor_scale" valueReference="184" description="position sensor's reading per metre of piston travel over the declared Ks: the reading is sensor_scale x + sensor_offset (1: as declared)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="2" start="1"/>
    <Float64 name="x.sensor_offset" valueReference="185" description="position sensor's reading with the piston at mid-stroke (0: zeroed at the stroke's centre)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-5e-3" max="5e-3" start="0"/>
    <Float64 name="y.sensor_offset" valueReference="186" description="position sensor's reading with the piston at mid-stroke (0: zeroed at the stroke's centre)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-5e-3" max="5e-3" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4"/>
    <Output valueReference="5"/>
    <Output valueReference="6"/>
    <Output valueReference="7"/>
    <Output valueReference="8"/>
    <Output valueReference="9"/>
    <Output valueReference="10"/>
    <Output valueReference="11"/>
    <Output valueReference="12"/>
    <Output valueReference="13"/>
    <Output valueReference="14"/>
    <Output valueReference="15"/>
    <Output valueReference="16"/>
    <Output valueReference="17"/>
    <Output valueReference="18"/>
    <Output valueReference="19"/>
    <Output valueReference="68"/>
    <Output valueReference="69"/>
    <Output valueReference="70"/>
    <Output valueReference="71"/>
    <ContinuousStateDerivative valueReference="148"/>
    <ContinuousStateDerivative valueReference="149"/>
    <ContinuousStateDerivative valueReference="150"/>
    <ContinuousStateDerivative valueReference="151"/>
    <ContinuousStateDerivative valueReference="152"/>
    <ContinuousStateDerivative valueReference="153"/>
    <ContinuousStateDerivative valueReference="154"/>
    <ContinuousStateDerivative valueReference="155"/>
    <ContinuousStateDerivative valueReference="156"/>
    <ContinuousStateDerivative valueReference="157"/>
    <ContinuousStateDerivative valueReference="158"/>
    <ContinuousStateDerivative valueReference="159"/>
    <ContinuousStateDerivative valueReference="160"/>
    <ContinuousStateDerivative valueReference="161"/>
    <ContinuousStateDerivative valueReference="162"/>
    <ContinuousStateDerivative valueReference="163"/>
    <ContinuousStateDerivative valueReference="164"/>
    <ContinuousStateDerivative valueReference="165"/>
    <ContinuousStateDerivative valueReference="166"/>
    <ContinuousStateDerivative valueReference="167"/>
    <ContinuousStateDerivative valueReference="168"/>
    <ContinuousStateDerivative valueReference="169"/>
    <ContinuousStateDerivative valueReference="170"/>
    <ContinuousStateDerivative valueReference="171"/>
    <ContinuousStateDerivative valueReference="172"/>
    <ContinuousStateDerivative valueReference="173"/>
    <ContinuousStateDerivative valueReference="174"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="125"/>
    <InitialUnknown valueReference="126"/>
    <InitialUnknown valueReference="127"/>
    <InitialUnknown valueReference="128"/>
    <InitialUnknown valueReference="129"/>
    <InitialUnknown valueReference="130"/>
    <InitialUnknown valueReference="131"/>
    <InitialUnknown valueReference="132"/>
    <InitialUnknown valueReference="133"/>
    <InitialUnknown valueReference="134"/>
    <InitialUnknown valueReference="135"/>
    <InitialUnknown valueReference="136"/>
    <InitialUnknown valueReference="137"/>
    <InitialUnknown valueReference="138"/>
    <InitialUnknown valueReference="139"/>
    <InitialUnknown valueReference="140"/>
    <InitialUnknown valueReference="141"/>
    <InitialUnknown valueReference="142"/>
    <InitialUnknown valueReference="143"/>
    <InitialUnknown valueReference="144"/>
    <InitialUnknown valueReference="145"/>
    <InitialUnknown valueReference="146"/>
    <InitialUnknown valueReference="147"/>
    <InitialUnknown valueReference="148"/>
    <InitialUnknown valueReference="149"/>
    <InitialUnknown valueReference="150"/>
    <InitialUnknown valueReference="151"/>
    <InitialUnknown valueReference="152"/>
    <InitialUnknown valueReference="153"/>
    <InitialUnknown valueReference="154"/>
    <InitialUnknown valueReference="155"/>
    <InitialUnknown valueReference="156"/>
    <InitialUnknown valueReference="157"/>
    <InitialUnknown valueReference="158"/>
    <InitialUnknown valueReference="159"/>
    <InitialUnknown valueReference="160"/>
    <InitialUnknown valueReference="161"/>
    <InitialUnknown valueReference="162"/>
    <InitialUnknown valueReference="163"/>
    <InitialUnknown valueReference="164"/>
    <InitialUnknown valueReference="165"/>
    <InitialUnknown valueReference="166"/>
    <InitialUnknown valueReference="167"/>
    <InitialUnknown valueReference="168"/>
    <InitialUnknown valueReference="169"/>
    <InitialUnknown valueReference="170"/>
    <InitialUnknown valueReference="171"/>
    <InitialUnknown valueReference="172"/>
    <InitialUnknown valueReference="173"/>
    <InitialUnknown valueReference="174"/>
    <EventIndicator valueReference="175"/>
    <EventIndicator valueReference="176"/>
    <EventIndicator valueReference="177"/>
    <EventIndicator valueReference="178"/>
    <EventIndicator valueReference="179"/>
    <EventIndicator valueReference="180"/>
    <EventIndicator valueReference="181"/>
    <EventIndicator valueReference="182"/>
  </ModelStructure>
</fmiModelDescription>
