<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FrequencyConverter" guid="{749b132f-2a63-f966-bc57-5b5d4bad4077}" description="V/f frequency converter with a PI shaft-speed controller, frequency range, ramp limit and anti-windup: the supply (omega0, u_supply) of the InductionMotorDrive" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="FrequencyConverter" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="FrequencyConverter" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" tolerance="0.00000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="omega0" valueReference="1" description="Synchronous speed of the supply (to the drive&apos;s omega0)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" nominal="300" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="2" description="Integral of the speed error (the PI controller&apos;s state)" causality="local" variability="continuous" initial="exact">
      <Real unit="rad" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_supply" valueReference="3" description="Supply voltage ratio (to the drive&apos;s u_supply): omega0/omega_nom, at most 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_command" valueReference="4" description="The PI command within the frequency range, before the ramp" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_omega0" valueReference="5" description="Time derivative of omega0" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="1"/>
    </ScalarVariable>
    <ScalarVariable name="der_z" valueReference="6" description="Time derivative of z" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="2"/>
    </ScalarVariable>
    <ScalarVariable name="speed_setpoint" valueReference="7" description="Shaft speed to reach" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="speed" valueReference="8" description="Measured shaft speed (the table&apos;s phi2_dot)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="kp" valueReference="9" description="Proportional gain: synchronous-speed command per unit of speed error" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="ki" valueReference="10" description="Integral gain of the speed controller" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="T_f" valueReference="11" description="Time constant of the converter&apos;s frequency response" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.000001" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="ramp_rate" valueReference="12" description="Largest rate of change of the synchronous speed (the converter&apos;s ramp)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0.000001" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="omega_min" valueReference="13" description="Lowest synchronous speed the converter gives" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.000001" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="omega_max" valueReference="14" description="Highest synchronous speed the converter gives" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.000001" start="360"/>
    </ScalarVariable>
    <ScalarVariable name="omega_nom" valueReference="15" description="Rated synchronous speed of the motor: u_supply = omega0/omega_nom up to 1 (V/f)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.000001" start="314"/>
    </ScalarVariable>
    <ScalarVariable name="tolerance" valueReference="16" description="Relative tolerance of the built-in Rodas5P stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.00000000000001" max="0.1" start="0.00000001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="3" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="4" dependencies="2 7 8" dependenciesKind="dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="5" dependencies="1 2 7 8" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 7 8" dependenciesKind="dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="1 15" dependenciesKind="dependent dependent"/>
      <Unknown index="4" dependencies="2 7 8 9 10 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="5" dependencies="1 2 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
