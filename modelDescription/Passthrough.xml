<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Passthrough"
  guid="{2de89e22-c0a7-fa87-d710-f6f75c65f75e}"
  description="Trivial FMU: 16 inputs, 4 direct-feedthrough outputs, one state (benchmark, tests)"
  generationTool="quadfmu 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Passthrough"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logCalls" description="Every call of an FMI function, with its arguments"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always logged)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable
      name="u_1"
      valueReference="0"
      description="Input summed into y_1; also drives the state x"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="u_2"
      valueReference="1"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="u_3"
      valueReference="2"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="u_4"
      valueReference="3"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="u_5"
      valueReference="4"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="u_6"
      valueReference="5"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="u_7"
      valueReference="6"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="u_8"
      valueReference="7"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="u_9"
      valueReference="8"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="u_10"
      valueReference="9"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="u_11"
      valueReference="10"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="u_12"
      valueReference="11"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="u_13"
      valueReference="12"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="u_14"
      valueReference="13"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="u_15"
      valueReference="14"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="u_16"
      valueReference="15"
      description="Input summed into an output (see y_k)"
      causality="input"
      variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="gain"
      valueReference="16"
      description="Gain applied to every output y_k"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="leak"
      valueReference="17"
      description="Leak rate of the state x (x&apos; = u_1 - leak*x); must be &gt;= 0"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="1/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="fault_injection"
      valueReference="18"
      description="Test hook: 0 none, 1 panic in do_step, 2 error in do_step, 3 error at ExitInitializationMode"
      causality="parameter"
      variability="tunable"
      initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="hold"
      valueReference="19"
      description="When true, the state x is frozen"
      causality="input"
      variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="input_count"
      valueReference="20"
      description="Number of Real inputs (informative)"
      causality="calculatedParameter"
      variability="fixed"
      initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="y_1"
      valueReference="21"
      description="gain * (u_k + u_{k+4} + u_{k+8} + u_{k+12}), direct feedthrough"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="y_2"
      valueReference="22"
      description="gain * (u_k + u_{k+4} + u_{k+8} + u_{k+12}), direct feedthrough"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="y_3"
      valueReference="23"
      description="gain * (u_k + u_{k+4} + u_{k+8} + u_{k+12}), direct feedthrough"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="y_4"
      valueReference="24"
      description="gain * (u_k + u_{k+4} + u_{k+8} + u_{k+12}), direct feedthrough"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="x"
      valueReference="25"
      description="State: explicit-Euler integral of u_1 with leak"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="steps"
      valueReference="26"
      description="Number of steps taken since initialization"
      causality="output"
      variability="discrete"
      initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="22" dependencies="1 5 9 13"/>
      <Unknown index="23" dependencies="2 6 10 14"/>
      <Unknown index="24" dependencies="3 7 11 15"/>
      <Unknown index="25" dependencies="4 8 12 16"/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies="1 5 9 13 17"/>
      <Unknown index="23" dependencies="2 6 10 14 17"/>
      <Unknown index="24" dependencies="3 7 11 15 17"/>
      <Unknown index="25" dependencies="4 8 12 16 17"/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
