<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="InductionMotorDrive" instantiationToken="{dde2c89f-7633-b26c-6c2e-b2bd156c7372}" description="Induction motor (Kloss characteristic, rotor-flux form, model-notes 4 and 4b) as a drive for the vibration table: shaft speed and supply in, torque out" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="InductionMotorDrive" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="InductionMotorDrive" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" hasEventMode="false" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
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
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.00000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="flux_X" valueReference="1" description="Rotor flux, real part (normalised to rated flux)" causality="local" variability="continuous" initial="exact" unit="1" nominal="1" start="0"/>
    <Float64 name="flux_Y" valueReference="2" description="Rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y" causality="local" variability="continuous" initial="exact" unit="1" nominal="1" start="0"/>
    <Float64 name="M" valueReference="3" description="Torque on the table&apos;s shaft (to its M_ext): the motor&apos;s less the load torque" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="M_motor" valueReference="4" description="Electromagnetic torque of the motor" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="P_shaft" valueReference="5" description="Mechanical power the motor delivers to the shaft, M_motor * shaft_speed" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="der_flux_X" valueReference="6" description="Time derivative of flux_X" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="1"/>
    <Float64 name="der_flux_Y" valueReference="7" description="Time derivative of flux_Y" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="2"/>
    <Float64 name="shaft_speed" valueReference="8" description="Speed of the shaft the motor drives (the table&apos;s phi2_dot)" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="0"/>
    <Float64 name="omega0" valueReference="9" description="Synchronous speed of the supply (2 pi f for the 2-pole motor); must be positive" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" min="0" start="314"/>
    <Float64 name="u_supply" valueReference="10" description="Supply voltage ratio: 1 rated, 0 switched off (V/f: omega0/omega_nom)" causality="input" variability="continuous" unit="1" min="0" start="1"/>
    <Float64 name="Mmax" valueReference="11" description="Breakdown (maximum) torque of the induction motor" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" start="18.7"/>
    <Float64 name="T_D" valueReference="12" description="Electromagnetic time constant of the motor" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.0072"/>
    <Float64 name="s_k" valueReference="13" description="Critical slip of the motor (Kloss) at rated frequency; default 1/(omega_nom*T_D)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.44232130219391363"/>
    <Float64 name="omega_nom" valueReference="14" description="Rated synchronous speed of the motor (rated supply frequency times 2 pi for 2 poles): s_k, Mmax and the rated flux refer to it" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0" start="314"/>
    <Float64 name="M_load" valueReference="15" description="Load torque on the shaft beside the table (a brake), switched on at t_load; 0: no load" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" start="0"/>
    <Float64 name="t_load" valueReference="16" description="Time the load torque starts to rise" causality="parameter" variability="fixed" initial="exact" unit="s" start="0"/>
    <Float64 name="t_rise" valueReference="17" description="Time the load torque takes to rise from 0 to M_load (linearly)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000000001" start="0.01"/>
    <Float64 name="tolerance" valueReference="18" description="Relative tolerance of the built-in Rodas5P stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.00000000000001" max="0.1" start="0.00000001"/>
    <Float64 name="time" valueReference="19" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies="2 9 10" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="4" dependencies="2 9 10" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="5" dependencies="2 8 9 10" dependenciesKind="dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="6" dependencies="1 2 8 9 10" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="7" dependencies="1 2 8 9" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="3" dependencies="2 9 10 11 14 15 16 17" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="4" dependencies="2 9 10 11 14" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5" dependencies="2 8 9 10 11 14" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="1 2 8 9 10 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="1 2 8 9 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
