<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="VibrationTable" instantiationToken="{d5280574-485b-4215-9219-cc72376ffa41}" description="Eccentric-pendulum vibration table (Lanets et al. 2020): 5-DOF mechanics, induction motor, built-in Rosenbrock stepper" author="vibtable-fmu developers" version="0.1.0" generationTool="vibtable-fmu 0.1.0 build_fmu" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="VibrationTable" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="VibrationTable" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" hasEventMode="false" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return Error or Fatal"/>
    <Category name="logStatusWarning" description="Calls that return Warning"/>
    <Category name="logStatusDiscard" description="Calls that return Discard (a step the stepper cannot complete)"/>
    <Category name="logCalls" description="Every call into the FMU, with its arguments"/>
    <Category name="logSolver" description="Work of the Rosenbrock stepper in each communication step"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="65" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="x1" valueReference="0" description="Horizontal displacement of the working body" causality="output" variability="continuous" initial="exact" unit="m" displayUnit="mm" nominal="0.0001" start="0"/>
    <Float64 name="y1" valueReference="1" description="Vertical displacement of the working body" causality="output" variability="continuous" initial="exact" unit="m" displayUnit="mm" nominal="0.0003" start="0"/>
    <Float64 name="phi1" valueReference="2" description="Rocking angle of the working body" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="0.0002" start="0"/>
    <Float64 name="phi2" valueReference="3" description="Absolute angle of the eccentric shaft (grows without bound)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="1" start="0"/>
    <Float64 name="phi3" valueReference="4" description="Swing angle of the pendulum" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="0.003" start="0"/>
    <Float64 name="x1_dot" valueReference="5" description="Horizontal velocity of the working body" causality="output" variability="continuous" initial="exact" unit="m/s" derivative="0" nominal="0.03" start="0"/>
    <Float64 name="y1_dot" valueReference="6" description="Vertical velocity of the working body" causality="output" variability="continuous" initial="exact" unit="m/s" derivative="1" nominal="0.1" start="0"/>
    <Float64 name="phi1_dot" valueReference="7" description="Rocking rate of the working body" causality="output" variability="continuous" initial="exact" unit="rad/s" displayUnit="rpm" derivative="2" nominal="0.07" start="0"/>
    <Float64 name="phi2_dot" valueReference="8" description="Shaft speed" causality="output" variability="continuous" initial="exact" unit="rad/s" displayUnit="rpm" derivative="3" nominal="1" start="0"/>
    <Float64 name="phi3_dot" valueReference="9" description="Swing rate of the pendulum" causality="output" variability="continuous" initial="exact" unit="rad/s" displayUnit="rpm" derivative="4" nominal="0.7" start="0"/>
    <Float64 name="M" valueReference="10" description="Torque on the shaft (motor&apos;s, or M_ext)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="x1_ddot" valueReference="11" description="Horizontal acceleration of the working body" causality="output" variability="continuous" initial="calculated" unit="m/s2" derivative="5"/>
    <Float64 name="y1_ddot" valueReference="12" description="Vertical acceleration of the working body" causality="output" variability="continuous" initial="calculated" unit="m/s2" derivative="6"/>
    <Float64 name="phi1_ddot" valueReference="13" description="Rocking acceleration of the working body" causality="output" variability="continuous" initial="calculated" unit="rad/s2" derivative="7"/>
    <Float64 name="phi2_ddot" valueReference="14" description="Shaft acceleration" causality="output" variability="continuous" initial="calculated" unit="rad/s2" derivative="8"/>
    <Float64 name="phi3_ddot" valueReference="15" description="Swing acceleration of the pendulum" causality="output" variability="continuous" initial="calculated" unit="rad/s2" derivative="9"/>
    <Float64 name="overload" valueReference="16" description="Vertical acceleration in units of g: y1_ddot/g" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="F_found_x" valueReference="17" description="Horizontal force on the foundation through the isolators" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="F_found_y" valueReference="18" description="Vertical force on the foundation through the isolators" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="M_found" valueReference="19" description="Moment on the foundation through the isolators" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="P_motor" valueReference="20" description="Mechanical power delivered to the shaft: M*phi2_dot" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_dissipated" valueReference="21" description="Power dissipated in isolators and bearings" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_loss_isolators_x" valueReference="22" description="Dissipation of the isolators, horizontal" causality="local" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_loss_isolators_y" valueReference="23" description="Dissipation of the isolators, vertical" causality="local" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_loss_rocking" valueReference="24" description="Dissipation of the isolators in rocking" causality="local" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_loss_bearing_12" valueReference="25" description="Friction loss of the table-shaft bearing" causality="local" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_loss_bearing_23" valueReference="26" description="Friction loss of the shaft-pendulum bearing" causality="local" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="E_mech" valueReference="27" description="Kinetic plus potential energy (consistent gravity)" causality="local" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="flux_X" valueReference="30" description="Motor rotor flux, real part (normalised)" causality="local" variability="continuous" initial="exact" unit="1" nominal="1" start="0"/>
    <Float64 name="flux_Y" valueReference="31" description="Motor rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y with psi = u_supply*omega_nom/omega0" causality="local" variability="continuous" initial="exact" unit="1" nominal="1" start="0"/>
    <Float64 name="der_flux_X" valueReference="28" description="Time derivative of flux_X" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="30"/>
    <Float64 name="der_flux_Y" valueReference="29" description="Time derivative of flux_Y" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="31"/>
    <Float64 name="omega0" valueReference="32" description="Synchronous speed of the supply (2 pi f for the 2-pole motor); a frequency converter sets it" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="314"/>
    <Float64 name="u_supply" valueReference="33" description="Supply voltage ratio: 1 rated, 0 switched off; the stator flux ratio is u_supply*omega_nom/omega0 (V/f drive: u_supply = omega0/omega_nom)" causality="input" variability="continuous" unit="1" start="1"/>
    <Float64 name="M_ext" valueReference="34" description="External drive torque on the shaft, used when external_torque is true" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="x_found" valueReference="59" description="Horizontal displacement of the foundation under the isolators" causality="input" variability="continuous" unit="m" displayUnit="mm" start="0"/>
    <Float64 name="y_found" valueReference="60" description="Vertical displacement of the foundation under the isolators" causality="input" variability="continuous" unit="m" displayUnit="mm" start="0"/>
    <Float64 name="phi_found" valueReference="61" description="Rocking angle of the foundation under the isolators" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="x_found_dot" valueReference="62" description="Horizontal velocity of the foundation (its model&apos;s output; not derived from x_found)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="y_found_dot" valueReference="63" description="Vertical velocity of the foundation (its model&apos;s output; not derived from y_found)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="phi_found_dot" valueReference="64" description="Rocking rate of the foundation (its model&apos;s output; not derived from phi_found)" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="0"/>
    <Float64 name="cx" valueReference="35" description="Horizontal stiffness of each of the two vibration isolators" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="17500"/>
    <Float64 name="cy" valueReference="36" description="Vertical stiffness of each of the two vibration isolators" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="22500"/>
    <Float64 name="mux" valueReference="37" description="Horizontal viscous damping of each isolator" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="15000"/>
    <Float64 name="muy" valueReference="38" description="Vertical viscous damping of each isolator" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="15000"/>
    <Float64 name="mu2" valueReference="39" description="Bearing friction between table and eccentric shaft" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="0.007"/>
    <Float64 name="mu3" valueReference="40" description="Bearing friction between eccentric shaft and pendulum" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="0.0035"/>
    <Float64 name="eps" valueReference="41" description="Eccentricity of the shaft" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.001"/>
    <Float64 name="H12" valueReference="42" description="Distance from the table&apos;s centre of mass down to the shaft axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.125"/>
    <Float64 name="H23" valueReference="43" description="Distance from the eccentric down to the pendulum&apos;s centre of mass" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.41"/>
    <Float64 name="Hi3" valueReference="44" description="Horizontal distance of each isolator from the table&apos;s centre of mass" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.32"/>
    <Float64 name="m1" valueReference="45" description="Mass of the working body (table) without load" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" start="293"/>
    <Float64 name="m2" valueReference="46" description="Mass of the eccentric shaft" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" start="20"/>
    <Float64 name="m3" valueReference="47" description="Mass of the pendulum" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" start="153.8"/>
    <Float64 name="J1" valueReference="48" description="Moment of inertia of the working body" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" start="13.54"/>
    <Float64 name="J2" valueReference="49" description="Moment of inertia of the shaft including the motor rotor" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" start="0.03"/>
    <Float64 name="J3" valueReference="50" description="Moment of inertia of the pendulum" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" start="7.8"/>
    <Float64 name="g" valueReference="51" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" start="9.81"/>
    <Float64 name="Mmax" valueReference="52" description="Breakdown (maximum) torque of the induction motor" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" start="18.7"/>
    <Float64 name="T_D" valueReference="53" description="Electromagnetic time constant of the motor" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.0072"/>
    <Float64 name="s_k" valueReference="54" description="Critical slip of the motor (Kloss) at rated frequency; default 1/(omega_nom*T_D)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.44232130219391363"/>
    <Float64 name="m_load" valueReference="55" description="Mass of the load on the table" causality="parameter" variability="tunable" initial="exact" unit="kg" min="0" start="0"/>
    <Float64 name="k_load" valueReference="56" description="Share of the load mass that moves with the table" causality="parameter" variability="tunable" initial="exact" unit="1" min="0" max="1" start="1"/>
    <Float64 name="omega_nom" valueReference="58" description="Rated synchronous speed of the motor (rated supply frequency times 2 pi for 2 poles): s_k, Mmax and the rated flux refer to it" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0" start="314"/>
    <Float64 name="tolerance" valueReference="57" description="Relative tolerance of the built-in Rosenbrock stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.00000000000001" max="0.1" start="0.000001"/>
    <Int32 name="solver_method" valueReference="1000" description="Rosenbrock method: 0 Rodas5P (default), 1 Rodas4, 2 Rodas4P" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Boolean name="gravity_as_printed" valueReference="2000" description="Use the paper&apos;s printed gravity terms (2.20) instead of the consistent ones" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="external_torque" valueReference="2001" description="Drive the shaft with the input M_ext instead of the built-in induction motor" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="interpolate_communication_points" valueReference="2002" description="Let the stepper take its natural steps past communication points and answer there from its dense output (faster for communication steps shorter than the natural step); default: steps land exactly on every communication point" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="exact_kinematics" valueReference="2003" description="Use the un-linearised kinematics (2.3) of the paper instead of the small-angle mass matrix (beyond the paper; the fast amplitudes agree to about 0.03 %)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <UInt64 name="solver_steps" valueReference="1001" description="Accepted steps of the stepper since initialization" causality="local" variability="discrete" initial="calculated"/>
    <UInt64 name="solver_rejected_steps" valueReference="1002" description="Rejected steps of the stepper since initialization" causality="local" variability="discrete" initial="calculated"/>
    <UInt64 name="solver_rhs_evaluations" valueReference="1003" description="Evaluations of the right-hand side f(t, y) since initialization" causality="local" variability="discrete" initial="calculated"/>
    <UInt64 name="solver_jacobians" valueReference="1004" description="Evaluations of the exact Jacobian since initialization" causality="local" variability="discrete" initial="calculated"/>
    <UInt64 name="solver_lu_decompositions" valueReference="1005" description="LU decompositions of the iteration matrix since initialization" causality="local" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="1" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="2" dependencies="2" dependenciesKind="dependent"/>
    <Output valueReference="3" dependencies="3" dependenciesKind="dependent"/>
    <Output valueReference="4" dependencies="4" dependenciesKind="dependent"/>
    <Output valueReference="5" dependencies="5" dependenciesKind="dependent"/>
    <Output valueReference="6" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="7" dependenciesKind="dependent"/>
    <Output valueReference="8" dependencies="8" dependenciesKind="dependent"/>
    <Output valueReference="9" dependencies="9" dependenciesKind="dependent"/>
    <Output valueReference="10" dependencies="31 32 33 34" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="11" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="12" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="13" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="14" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="15" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="16" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="17" dependencies="0 5 59 62" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="18" dependencies="1 6 60 63" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="19" dependencies="2 7 61 64" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="20" dependencies="8 31 32 33 34" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="21" dependencies="5 6 7 8 9 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="5" dependencies="5" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="6" dependencies="6" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="7" dependencies="7" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="8" dependencies="8" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="9" dependencies="9" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="11" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="12" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="13" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="14" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="15" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="28" dependencies="8 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="29" dependencies="8 30 31 32" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="31 32 33 34 52 58 2001" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 55 56 58 2000 2001 2003" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="12" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 55 56 58 2000 2001 2003" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="13" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 55 56 58 2000 2001 2003" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="14" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 55 56 58 2000 2001 2003" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="15" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 55 56 58 2000 2001 2003" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="16" dependencies="0 1 2 3 4 5 6 7 8 9 31 32 33 34 59 60 61 62 63 64 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 55 56 58 2000 2001 2003" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="17" dependencies="0 5 59 62 35 37" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="18" dependencies="1 6 60 63 36 38" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="19" dependencies="2 7 61 64 36 38 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="20" dependencies="8 31 32 33 34 52 58 2001" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="21" dependencies="5 6 7 8 9 62 63 64 37 38 39 40 44" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="28" dependencies="8 30 31 32 33 53 54 58 2001" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="29" dependencies="8 30 31 32 53 54 58 2001" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
