<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="QuadrotorPlant"
  guid="{7b48af3e-6529-52ce-ca32-b2cfc60d94cf}"
  description="6-DOF quadrotor of Li et al. (2026), eqs. (1)-(3), with input saturation and the section-4 disturbance"
  generationTool="quadfmu 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="QuadrotorPlant"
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable
      name="U1"
      valueReference="0"
      description="Commanded total thrust (saturated by the plant, eq. (2))"
      causality="input"
      variability="continuous">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable
      name="U_phi"
      valueReference="1"
      description="Commanded roll torque (saturated by the plant)"
      causality="input"
      variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable
      name="U_theta"
      valueReference="2"
      description="Commanded pitch torque (saturated by the plant)"
      causality="input"
      variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable
      name="U_psi"
      valueReference="3"
      description="Commanded yaw torque (saturated by the plant)"
      causality="input"
      variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable
      name="x"
      valueReference="4"
      description="Position x"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable
      name="y"
      valueReference="5"
      description="Position y"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable
      name="z"
      valueReference="6"
      description="Altitude z (up)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable
      name="phi"
      valueReference="7"
      description="Roll angle"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable
      name="theta"
      valueReference="8"
      description="Pitch angle"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable
      name="psi"
      valueReference="9"
      description="Yaw angle"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable
      name="dx"
      valueReference="10"
      description="Velocity dx/dt"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable
      name="dy"
      valueReference="11"
      description="Velocity dy/dt"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable
      name="dz"
      valueReference="12"
      description="Velocity dz/dt"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable
      name="dphi"
      valueReference="13"
      description="Roll rate dphi/dt"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable
      name="dtheta"
      valueReference="14"
      description="Pitch rate dtheta/dt"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable
      name="dpsi"
      valueReference="15"
      description="Yaw rate dpsi/dt"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable
      name="U1_applied"
      valueReference="16"
      description="sat(U1) applied over the last step (0 before the first)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable
      name="U_phi_applied"
      valueReference="17"
      description="sat(U_phi) applied over the last step"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable
      name="U_theta_applied"
      valueReference="18"
      description="sat(U_theta) applied over the last step"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable
      name="U_psi_applied"
      valueReference="19"
      description="sat(U_psi) applied over the last step"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable
      name="disturbance"
      valueReference="20"
      description="Section-4 disturbance at the current time, the same on all six axes (m/s2 on x, y, z; rad/s2 on phi, theta, psi)"
      causality="output"
      variability="continuous"
      initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable
      name="m"
      valueReference="21"
      description="Mass (section 4: 2 kg)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="2" unit="kg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable
      name="g"
      valueReference="22"
      description="Gravitational acceleration"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="9.8" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable
      name="I_x"
      valueReference="23"
      description="Moment of inertia about x"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0.002" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable
      name="I_y"
      valueReference="24"
      description="Moment of inertia about y"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0.002" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable
      name="I_z"
      valueReference="25"
      description="Moment of inertia about z"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0.004" unit="kg.m2"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable
      name="U1_min"
      valueReference="26"
      description="Lower thrust limit (eq. (2); paper prints -20, see docs/paper-notes.md)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable
      name="U1_max"
      valueReference="27"
      description="Upper thrust limit (eq. (2); paper prints 20)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="40" unit="N"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable
      name="U_phi_min"
      valueReference="28"
      description="Lower roll torque limit"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="-2" unit="N.m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable
      name="U_phi_max"
      valueReference="29"
      description="Upper roll torque limit"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="2" unit="N.m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable
      name="U_theta_min"
      valueReference="30"
      description="Lower pitch torque limit"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="-2" unit="N.m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable
      name="U_theta_max"
      valueReference="31"
      description="Upper pitch torque limit"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="2" unit="N.m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable
      name="U_psi_min"
      valueReference="32"
      description="Lower yaw torque limit"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="-2" unit="N.m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable
      name="U_psi_max"
      valueReference="33"
      description="Upper yaw torque limit"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="2" unit="N.m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable
      name="disturbance_enabled"
      valueReference="34"
      description="Apply the section-4 disturbance"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable
      name="disturbance_scale"
      valueReference="35"
      description="Scale of the section-4 disturbance (1 = paper)"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable
      name="max_substep"
      valueReference="36"
      description="Largest internal RK4 step; each communication step is split into equal substeps"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0.0001" unit="s"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable
      name="x_0"
      valueReference="37"
      description="Initial x"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable
      name="y_0"
      valueReference="38"
      description="Initial y"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable
      name="z_0"
      valueReference="39"
      description="Initial z"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable
      name="phi_0"
      valueReference="40"
      description="Initial roll"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable
      name="theta_0"
      valueReference="41"
      description="Initial pitch"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable
      name="psi_0"
      valueReference="42"
      description="Initial yaw"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable
      name="dx_0"
      valueReference="43"
      description="Initial dx/dt"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable
      name="dy_0"
      valueReference="44"
      description="Initial dy/dt"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable
      name="dz_0"
      valueReference="45"
      description="Initial dz/dt"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable
      name="dphi_0"
      valueReference="46"
      description="Initial roll rate"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable
      name="dtheta_0"
      valueReference="47"
      description="Initial pitch rate"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable
      name="dpsi_0"
      valueReference="48"
      description="Initial yaw rate"
      causality="parameter"
      variability="fixed"
      initial="exact">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
