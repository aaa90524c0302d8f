<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="VibrationTable" guid="{6fc38e45-b819-c28f-9688-72ce59a74ee2}" description="Eccentric-pendulum vibration table (Lanets et al. 2020): 5-DOF mechanics, induction motor, built-in Rosenbrock stepper" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="VibrationTable" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="VibrationTable" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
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
    <Category name="logStatusWarning" description="Warnings: calls that return Warning, and importer mistakes the FMU tolerates"/>
    <Category name="logStatusDiscard" description="Calls that return Discard (a step the stepper cannot complete)"/>
    <Category name="logCalls" description="Every call into the FMU, with its arguments"/>
    <Category name="logSolver" description="Work of the stepper in each communication step"/>
    <Category name="logStepperSwitch" description="solver_method auto: each hand-over between DOP853 and Rodas5P, with the time and the |h lambda| that decided it"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="x1" valueReference="1" description="Horizontal displacement of the working body" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="0.0001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y1" valueReference="2" description="Vertical displacement of the working body" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="0.0003" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi1" valueReference="3" description="Rocking angle of the working body" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" nominal="0.0002" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi2" valueReference="4" description="Absolute angle of the eccentric shaft (grows without bound)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi3" valueReference="5" description="Swing angle of the pendulum" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" nominal="0.003" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x1_dot" valueReference="6" description="Horizontal velocity of the working body" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" derivative="1" nominal="0.03" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y1_dot" valueReference="7" description="Vertical velocity of the working body" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" derivative="2" nominal="0.1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi1_dot" valueReference="8" description="Rocking rate of the working body" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" derivative="3" nominal="0.07" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi2_dot" valueReference="9" description="Shaft speed" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" derivative="4" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi3_dot" valueReference="10" description="Swing rate of the pendulum" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" derivative="5" nominal="0.7" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="M" valueReference="11" description="Torque on the shaft (motor&apos;s, or M_ext)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="x1_ddot" valueReference="12" description="Horizontal acceleration of the working body" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="6"/>
    </ScalarVariable>
    <ScalarVariable name="y1_ddot" valueReference="13" description="Vertical acceleration of the working body" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="7"/>
    </ScalarVariable>
    <ScalarVariable name="phi1_ddot" valueReference="14" description="Rocking acceleration of the working body" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="8"/>
    </ScalarVariable>
    <ScalarVariable name="phi2_ddot" valueReference="15" description="Shaft acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="9"/>
    </ScalarVariable>
    <ScalarVariable name="phi3_ddot" valueReference="16" description="Swing acceleration of the pendulum" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="10"/>
    </ScalarVariable>
    <ScalarVariable name="overload" valueReference="17" description="Vertical acceleration in units of g: y1_ddot/g" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="F_found_x" valueReference="18" description="Horizontal force on the foundation through the isolators" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_found_y" valueReference="19" description="Vertical force on the foundation through the isolators" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="M_found" valueReference="20" description="Moment on the foundation through the isolators" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="P_motor" valueReference="21" description="Mechanical power delivered to the shaft: M*phi2_dot" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="P_dissipated" valueReference="22" description="Power dissipated in isolators and bearings" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="P_loss_isolators_x" valueReference="23" description="Dissipation of the isolators, horizontal" causality="local" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="P_loss_isolators_y" valueReference="24" description="Dissipation of the isolators, vertical" causality="local" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="P_loss_rocking" valueReference="25" description="Dissipation of the isolators in rocking" causality="local" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="P_loss_bearing_12" valueReference="26" description="Friction loss of the table-shaft bearing" causality="local" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="P_loss_bearing_23" valueReference="27" description="Friction loss of the shaft-pendulum bearing" causality="local" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="E_mech" valueReference="28" description="Kinetic plus potential energy (consistent gravity)" causality="local" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="flux_X" valueReference="29" description="Motor rotor flux, real part (normalised)" causality="local" variability="continuous" initial="exact">
      <Real unit="1" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="flux_Y" valueReference="30" description="Motor rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y with psi = u_supply*omega_nom/omega0" causality="local" variability="continuous" initial="exact">
      <Real unit="1" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="der_flux_X" valueReference="31" description="Time derivative of flux_X" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="29"/>
    </ScalarVariable>
    <ScalarVariable name="der_flux_Y" valueReference="32" description="Time derivative of flux_Y" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="30"/>
    </ScalarVariable>
    <ScalarVariable name="omega0" valueReference="33" description="Synchronous speed of the supply (2 pi f for the 2-pole motor); a frequency converter sets it" causality="input" variability="continuous">
      <Real unit="rad/s" start="314"/>
    </ScalarVariable>
    <ScalarVariable name="u_supply" valueReference="34" description="Supply voltage ratio: 1 rated, 0 switched off; the stator flux ratio is u_supply*omega_nom/omega0 (V/f drive: u_supply = omega0/omega_nom)" causality="input" variability="continuous">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="M_ext" valueReference="35" description="External drive torque on the shaft, used when external_torque is true" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x_found" valueReference="36" description="Horizontal displacement of the foundation under the isolators" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_found" valueReference="37" description="Vertical displacement of the foundation under the isolators" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi_found" valueReference="38" description="Rocking angle of the foundation under the isolators" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x_found_dot" valueReference="39" description="Horizontal velocity of the foundation (its model&apos;s output; not derived from x_found)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_found_dot" valueReference="40" description="Vertical velocity of the foundation (its model&apos;s output; not derived from y_found)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi_found_dot" valueReference="41" description="Rocking rate of the foundation (its model&apos;s output; not derived from phi_found)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="cx" valueReference="42" description="Horizontal stiffness of each of the two vibration isolators" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="17500"/>
    </ScalarVariable>
    <ScalarVariable name="cy" valueReference="43" description="Vertical stiffness of each of the two vibration isolators" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="22500"/>
    </ScalarVariable>
    <ScalarVariable name="mux" valueReference="44" description="Horizontal viscous damping of each isolator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="15000"/>
    </ScalarVariable>
    <ScalarVariable name="muy" valueReference="45" description="Vertical viscous damping of each isolator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="15000"/>
    </ScalarVariable>
    <ScalarVariable name="mu2" valueReference="46" description="Bearing friction between table and eccentric shaft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0.007"/>
    </ScalarVariable>
    <ScalarVariable name="mu3" valueReference="47" description="Bearing friction between eccentric shaft and pendulum" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0.0035"/>
    </ScalarVariable>
    <ScalarVariable name="eps" valueReference="48" description="Eccentricity of the shaft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="H12" valueReference="49" description="Distance from the table&apos;s centre of mass down to the shaft axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.125"/>
    </ScalarVariable>
    <ScalarVariable name="H23" valueReference="50" description="Distance from the eccentric down to the pendulum&apos;s centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.41"/>
    </ScalarVariable>
    <ScalarVariable name="Hi3" valueReference="51" description="Horizontal distance of each isolator from the table&apos;s centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="m1" valueReference="52" description="Mass of the working body (table) without load" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="293"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="53" description="Mass of the eccentric shaft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="m3" valueReference="54" description="Mass of the pendulum" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="153.8"/>
    </ScalarVariable>
    <ScalarVariable name="J1" valueReference="55" description="Moment of inertia of the working body" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="13.54"/>
    </ScalarVariable>
    <ScalarVariable name="J2" valueReference="56" description="Moment of inertia of the shaft including the motor rotor" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="J3" valueReference="57" description="Moment of inertia of the pendulum" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="7.8"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="58" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="Mmax" valueReference="59" description="Breakdown (maximum) torque of the induction motor" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="18.7"/>
    </ScalarVariable>
    <ScalarVariable name="T_D" valueReference="60" description="Electromagnetic time constant of the motor" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.0072"/>
    </ScalarVariable>
    <ScalarVariable name="s_k" valueReference="61" description="Critical slip of the motor (Kloss) at rated frequency; default 1/(omega_nom*T_D)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" start="0.44232130219391363"/>
    </ScalarVariable>
    <ScalarVariable name="m_load" valueReference="62" description="Mass of the load on the table" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_load" valueReference="63" description="Share of the load mass that moves with the table" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_nom" valueReference="64" description="Rated synchronous speed of the motor (rated supply frequency times 2 pi for 2 poles): s_k, Mmax and the rated flux refer to it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="314"/>
    </ScalarVariable>
    <ScalarVariable name="tolerance" valueReference="65" description="Relative tolerance of the built-in Rosenbrock stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.00000000000001" max="0.1" start="0.000001"/>
    </ScalarVariable>
    <ScalarVariable name="solver_method" valueReference="66" description="Stepper: 0 Rodas5P (default), 1 Rodas4, 2 Rodas4P (Rosenbrock methods), 3 auto: the explicit DOP853 where the problem is not stiff, switching to Rodas5P where it is (faster at the paper&apos;s parameters)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity_as_printed" valueReference="67" description="Use the paper&apos;s printed gravity terms (2.20) instead of the consistent ones" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="external_torque" valueReference="68" description="Drive the shaft with the input M_ext instead of the built-in induction motor" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="interpolate_communication_points" valueReference="69" description="Let the stepper take its natural steps past communication points and answer there from its dense output (faster for communication steps shorter than the natural step); default: steps land exactly on every communication point" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="exact_kinematics" valueReference="70" description="Use the un-linearised kinematics (2.3) of the paper instead of the small-angle mass matrix (beyond the paper; the fast amplitudes agree to about 0.03 %)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="solver_steps" valueReference="71" description="Accepted steps of the stepper since initialization" causality="local" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver_rejected_steps" valueReference="72" description="Rejected steps of the stepper since initialization" causality="local" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver_rhs_evaluations" valueReference="73" description="Evaluations of the right-hand side f(t, y) since initialization" causality="local" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver_jacobians" valueReference="74" description="Evaluations of the exact Jacobian since initialization" causality="local" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver_lu_decompositions" valueReference="75" description="LU decompositions of the iteration matrix since initialization" causality="local" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="2" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="3" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="4" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="5" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="7" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="9" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="10" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="30 33 34 35" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 6 36 39" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="2 7 37 40" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="3 8 38 41" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="9 30 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="6 7 8 9 10 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="6" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="7" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="9" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="10" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="9 29 30 33 34" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="9 29 30 33" dependenciesKind="dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="11" dependencies="30 33 34 35 59 64 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 62 63 64 67 68 70" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 62 63 64 67 68 70" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 62 63 64 67 68 70" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 62 63 64 67 68 70" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 62 63 64 67 68 70" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 30 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 62 63 64 67 68 70" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 6 36 39 42 44" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="2 7 37 40 43 45" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="3 8 38 41 43 45 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="9 30 33 34 35 59 64 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="6 7 8 9 10 39 40 41 44 45 46 47 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="9 29 30 33 34 60 61 64 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="9 29 30 33 60 61 64 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
