<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AmplitudeController" instantiationToken="{d2dc78e3-252d-912d-b4fa-18bfc9f6489b}" description="Outer loop of a vibration test: sets the speed the FrequencyConverter holds so that the table&apos;s vertical acceleration amplitude reaches a target (mean-square estimate, PI with anti-windup)" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="AmplitudeController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="AmplitudeController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" hasEventMode="false" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2/s4">
      <BaseUnit m="2" s="-4"/>
    </Unit>
    <Unit name="m2/s5">
      <BaseUnit m="2" s="-5"/>
    </Unit>
    <Unit name="rad.s/m">
      <BaseUnit m="-1" s="1" rad="1"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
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
  <DefaultExperiment startTime="0" stopTime="4" tolerance="0.00000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="mean_square" valueReference="1" description="Low-pass of the squared acceleration" causality="local" variability="continuous" initial="exact" unit="m2/s4" nominal="300" start="0"/>
    <Float64 name="z" valueReference="2" description="Integral of the amplitude error (the PI controller&apos;s state)" causality="local" variability="continuous" initial="exact" unit="m/s" nominal="1" start="0"/>
    <Float64 name="speed_setpoint" valueReference="3" description="Speed the converter is to hold (to its speed_setpoint)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="amplitude" valueReference="4" description="Estimated acceleration amplitude" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="der_mean_square" valueReference="5" description="Time derivative of mean_square" causality="local" variability="continuous" initial="calculated" unit="m2/s5" derivative="1"/>
    <Float64 name="der_z" valueReference="6" description="Time derivative of z" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="2"/>
    <Float64 name="acceleration" valueReference="7" description="Measured vertical acceleration (the table&apos;s y1_ddot)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="target" valueReference="8" description="Acceleration amplitude to reach" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" start="24.5"/>
    <Float64 name="kp" valueReference="9" description="Proportional gain: speed per unit of amplitude error" causality="parameter" variability="fixed" initial="exact" unit="rad.s/m" min="0" start="1"/>
    <Float64 name="ki" valueReference="10" description="Integral gain of the amplitude loop" causality="parameter" variability="fixed" initial="exact" unit="rad/m" min="0" start="8"/>
    <Float64 name="tau" valueReference="11" description="Time constant of the mean-square estimate (a few shaft revolutions)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" start="0.1"/>
    <Float64 name="speed_nominal" valueReference="12" description="Speed setpoint without amplitude error and integral" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0" start="275"/>
    <Float64 name="speed_min" valueReference="13" description="Lowest speed setpoint" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0" start="50"/>
    <Float64 name="speed_max" valueReference="14" description="Highest speed setpoint" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="rpm" min="0" start="340"/>
    <Float64 name="tolerance" valueReference="15" description="Relative tolerance of the built-in Rodas5P stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.00000000000001" max="0.1" start="0.00000001"/>
    <Float64 name="time" valueReference="16" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="4" dependencies="1" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="5" dependencies="1 7" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="6" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="3" dependencies="1 2 8 9 10 12 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="4" dependencies="1" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 7 11" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="1 2 8 9 10 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
