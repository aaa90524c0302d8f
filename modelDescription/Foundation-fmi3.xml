<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Foundation" instantiationToken="{ba3bd228-001e-3465-6435-f6f0cee0c280}" description="Rigid foundation block on soil springs and dampers (x, y, rocking), the moving base of the vibration table (model-notes 3b): isolator forces in, motion out" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="Foundation" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="Foundation" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" hasEventMode="false" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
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
    <Unit name="m2">
      <BaseUnit m="2"/>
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
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.00000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="x" valueReference="1" description="Horizontal displacement of the block (to the table&apos;s x_found)" causality="output" variability="continuous" initial="exact" unit="m" displayUnit="mm" nominal="0.00001" start="0"/>
    <Float64 name="y" valueReference="2" description="Vertical displacement of the block (to the table&apos;s y_found)" causality="output" variability="continuous" initial="exact" unit="m" displayUnit="mm" nominal="0.00001" start="0"/>
    <Float64 name="phi" valueReference="3" description="Rocking angle of the block (to the table&apos;s phi_found)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="0.00001" start="0"/>
    <Float64 name="x_dot" valueReference="4" description="Horizontal velocity of the block (to the table&apos;s x_found_dot)" causality="output" variability="continuous" initial="exact" unit="m/s" nominal="0.001" start="0"/>
    <Float64 name="y_dot" valueReference="5" description="Vertical velocity of the block (to the table&apos;s y_found_dot)" causality="output" variability="continuous" initial="exact" unit="m/s" nominal="0.001" start="0"/>
    <Float64 name="phi_dot" valueReference="6" description="Rocking rate of the block (to the table&apos;s phi_found_dot)" causality="output" variability="continuous" initial="exact" unit="rad/s" displayUnit="rpm" nominal="0.001" start="0"/>
    <Float64 name="E" valueReference="7" description="Energy of the block: kinetic plus the soil springs&apos;" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="P_soil" valueReference="8" description="Power the soil dampers dissipate" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="der_x" valueReference="9" description="Time derivative of x" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="1"/>
    <Float64 name="der_y" valueReference="10" description="Time derivative of y" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="2"/>
    <Float64 name="der_phi" valueReference="11" description="Time derivative of phi" causality="local" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm" derivative="3"/>
    <Float64 name="der_x_dot" valueReference="12" description="Time derivative of x_dot" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="4"/>
    <Float64 name="der_y_dot" valueReference="13" description="Time derivative of y_dot" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="5"/>
    <Float64 name="der_phi_dot" valueReference="14" description="Time derivative of phi_dot" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="6"/>
    <Float64 name="F_x" valueReference="15" description="Horizontal force of the table&apos;s isolators on the block (the table&apos;s F_found_x)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_y" valueReference="16" description="Vertical force of the table&apos;s isolators on the block (the table&apos;s F_found_y)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="M" valueReference="17" description="Rocking moment of the table&apos;s isolators on the block (the table&apos;s M_found)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="M_f" valueReference="18" description="Mass of the foundation block" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.000000001" start="2000"/>
    <Float64 name="J_f" valueReference="19" description="Rocking moment of inertia of the block, M_f (a^2 + b^2)/12" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.000000001" start="541.6666666666666"/>
    <Float64 name="k_soil" valueReference="20" description="Soil stiffness under the block, per axis" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.000000001" start="1000000"/>
    <Float64 name="zeta" valueReference="21" description="Damping ratio of the soil, per axis" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.05"/>
    <Float64 name="rocking_arm2" valueReference="22" description="Squared rocking arm of the soil springs, L^2/12 for a base of length L" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0.000000001" start="0.1875"/>
    <Float64 name="tolerance" valueReference="23" description="Relative tolerance of the built-in Rodas5P stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.00000000000001" max="0.1" start="0.00000001"/>
    <Float64 name="time" valueReference="24" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="2" dependencies="2" dependenciesKind="dependent"/>
    <Output valueReference="3" dependencies="3" dependenciesKind="dependent"/>
    <Output valueReference="4" dependencies="4" dependenciesKind="dependent"/>
    <Output valueReference="5" dependencies="5" dependenciesKind="dependent"/>
    <Output valueReference="6" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="8" dependencies="4 5 6" dependenciesKind="dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="9" dependencies="4" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="10" dependencies="5" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="11" dependencies="6" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="12" dependencies="1 4 15" dependenciesKind="dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="13" dependencies="2 5 16" dependenciesKind="dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="14" dependencies="3 6 17" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="1 2 3 4 5 6 18 19 20 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="4 5 6 18 19 20 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="4" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="10" dependencies="5" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="11" dependencies="6" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="12" dependencies="1 4 15 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="13" dependencies="2 5 16 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="14" dependencies="3 6 17 19 20 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
