<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FrequencyConverter" instantiationToken="{749b132f-2a63-f966-bc57-5b5d4bad4077}" description="V/f frequency converter with a PI shaft-speed controller, frequency range, ramp limit and anti-windup: the supply (omega0, u_supply) of the InductionMotorDrive" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="FrequencyConverter" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="FrequencyConverter" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" hasEventMode="false" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <Category name="logStatusWarning" description="Warnings: calls that return Warning, and importer mistakes the FMU tolerates"/>
    <Category name="logStatusDiscard" description="Calls that return Discard (a step the stepper cannot complete)"/>
    <Category name="logCalls" description="Every call into the FMU, with its arguments"/>
    <Category name="logSolver" description="Work of the stepper in each communication step"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" tolerance="0.00000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="omega0" valueReference="1" description="Synchronous speed of the supply (to the drive&apos;s omega0)" causality="output" variability="continuous" initial="exact" unit="rad/s" displayUnit="rpm" nominal="300" start="10"/>
    <Float64 name="z" valueReference="2" description="Integral of the speed error (the PI controller&apos;s state)" causality="local" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="1" start="0"/>
    <Float64 name="u_supply" valueReference="3" description="Supply voltage ratio (to the drive&apos;s u_supply): omega0/omega_nom, at most 1" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="omega_command" valueReference="4" description="The PI command within the frequency range, before the ramp" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="der_omega0" valueReference="5" description="Time derivative of omega0" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="1"/>
    <Float64 name="der_z" valueReference="6" description="Time derivative of z" causality="local" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm" derivative="2"/>
    <Float64 name="speed_setpoint" valueReference="7" description="Shaft speed to reach" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="0"/>
    <Float64 name="speed" valueReference="8" description="Measured shaft speed (the table&apos;s phi2_dot)" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="0"/>
    <Float64 name="kp" valueReference="9" description="Proportional gain: synchronous-speed command per unit of speed error" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="2"/>
    <Float64 name="ki" valueReference="10" description="Integral gain of the speed controller" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="10"/>
    <Float64 name="T_f" valueReference="11" description="Time constant of the converter&apos;s frequency response" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" start="0.02"/>
    <Float64 name="ramp_rate" valueReference="12" description="Largest rate of change of the synchronous speed (the converter&apos;s ramp)" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" min="0.000001" start="300"/>
    <Float64 name="omega_min" valueReference="13" description="Lowest synchronous speed the converter gives" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0.000001" start="10"/>
    <Float64 name="omega_max" valueReference="14" description="Highest synchronous speed the converter gives" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0.000001" start="360"/>
    <Float64 name="omega_nom" valueReference="15" description="Rated synchronous speed of the motor: u_supply = omega0/omega_nom up to 1 (V/f)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0.000001" start="314"/>
    <Float64 name="tolerance" valueReference="16" description="Relative tolerance of the built-in Rodas5P stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.00000000000001" max="0.1" start="0.00000001"/>
    <Float64 name="time" valueReference="17" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="3" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="4" dependencies="2 7 8" dependenciesKind="dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="5" dependencies="1 2 7 8" dependenciesKind="dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="6" dependencies="1 2 7 8" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="3" dependencies="1 15" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="4" dependencies="2 7 8 9 10 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 2 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="1 2 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
