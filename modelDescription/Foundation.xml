<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Foundation" guid="{ba3bd228-001e-3465-6435-f6f0cee0c280}" description="Rigid foundation block on soil springs and dampers (x, y, rocking), the moving base of the vibration table (model-notes 3b): isolator forces in, motion out" author="vibtable-fmu developers" version="0.2.0" generationTool="vibtable-fmu 0.2.0 build_fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Foundation" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="Foundation" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.00000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="1" description="Horizontal displacement of the block (to the table&apos;s x_found)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="0.00001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="2" description="Vertical displacement of the block (to the table&apos;s y_found)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="0.00001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi" valueReference="3" description="Rocking angle of the block (to the table&apos;s phi_found)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" nominal="0.00001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x_dot" valueReference="4" description="Horizontal velocity of the block (to the table&apos;s x_found_dot)" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" nominal="0.001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_dot" valueReference="5" description="Vertical velocity of the block (to the table&apos;s y_found_dot)" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" nominal="0.001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi_dot" valueReference="6" description="Rocking rate of the block (to the table&apos;s phi_found_dot)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" nominal="0.001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="E" valueReference="7" description="Energy of the block: kinetic plus the soil springs&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="P_soil" valueReference="8" description="Power the soil dampers dissipate" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="der_x" valueReference="9" description="Time derivative of x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="1"/>
    </ScalarVariable>
    <ScalarVariable name="der_y" valueReference="10" description="Time derivative of y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="2"/>
    </ScalarVariable>
    <ScalarVariable name="der_phi" valueReference="11" description="Time derivative of phi" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="3"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_dot" valueReference="12" description="Time derivative of x_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="4"/>
    </ScalarVariable>
    <ScalarVariable name="der_y_dot" valueReference="13" description="Time derivative of y_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="5"/>
    </ScalarVariable>
    <ScalarVariable name="der_phi_dot" valueReference="14" description="Time derivative of phi_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="6"/>
    </ScalarVariable>
    <ScalarVariable name="F_x" valueReference="15" description="Horizontal force of the table&apos;s isolators on the block (the table&apos;s F_found_x)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="F_y" valueReference="16" description="Vertical force of the table&apos;s isolators on the block (the table&apos;s F_found_y)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="M" valueReference="17" description="Rocking moment of the table&apos;s isolators on the block (the table&apos;s M_found)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="M_f" valueReference="18" description="Mass of the foundation block" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.000000001" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="J_f" valueReference="19" description="Rocking moment of inertia of the block, M_f (a^2 + b^2)/12" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.000000001" start="541.6666666666666"/>
    </ScalarVariable>
    <ScalarVariable name="k_soil" valueReference="20" description="Soil stiffness under the block, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.000000001" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="zeta" valueReference="21" description="Damping ratio of the soil, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="rocking_arm2" valueReference="22" description="Squared rocking arm of the soil springs, L^2/12 for a base of length L" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.000000001" start="0.1875"/>
    </ScalarVariable>
    <ScalarVariable name="tolerance" valueReference="23" description="Relative tolerance of the built-in Rodas5P stepper, used when the master defines none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.00000000000001" max="0.1" start="0.00000001"/>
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
      <Unknown index="7" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="4 5 6" dependenciesKind="dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="9" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="1 4 15" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="13" dependencies="2 5 16" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="14" dependencies="3 6 17" dependenciesKind="dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="7" dependencies="1 2 3 4 5 6 18 19 20 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="4 5 6 18 19 20 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="1 4 15 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="2 5 16 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="3 6 17 19 20 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
