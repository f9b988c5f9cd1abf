<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BouncingBall" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00002}"
  description="Bouncing ball with a state event, FMI 2.0 Model Exchange and Co-Simulation" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="bouncing_ball" canNotUseMemoryManagementFunctions="true"/>
  <CoSimulation modelIdentifier="bouncing_ball" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Height"><Real quantity="Length" unit="m"/></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" tolerance="1e-8" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="h" valueReference="0" causality="output" variability="continuous" initial="calculated" description="height"><Real declaredType="Height"/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="1" causality="local" variability="continuous" initial="calculated" description="velocity"><Real unit="m/s" derivative="1"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="2" causality="parameter" variability="fixed" description="gravity"><Real start="9.81" unit="m/s2"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="3" causality="parameter" variability="fixed" description="coefficient of restitution"><Real start="0.7"/></ScalarVariable>
    <ScalarVariable name="h0" valueReference="4" causality="parameter" variability="fixed" description="initial height"><Real declaredType="Height" start="1"/></ScalarVariable>
    <ScalarVariable name="bounces" valueReference="5" causality="output" variability="discrete" initial="calculated" description="bounces so far"><Real/></ScalarVariable>
    <ScalarVariable name="fault" valueReference="6" causality="parameter" variability="fixed" description="0 none, 1 crash, 2 hang after fault_time (isolation tests)"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="fault_time" valueReference="7" causality="parameter" variability="fixed" description="time after which the fault occurs"><Real start="0" unit="s"/></ScalarVariable>
    <ScalarVariable name="max_bounces" valueReference="8" causality="parameter" variability="fixed" description="terminate after so many bounces (0: never)"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(der(h))" valueReference="9" causality="local" variability="continuous" initial="calculated" description="acceleration"><Real unit="m/s2" derivative="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1"/><Unknown index="6"/></Outputs>
    <Derivatives><Unknown index="2"/><Unknown index="10"/></Derivatives>
    <InitialUnknowns><Unknown index="1"/><Unknown index="2"/><Unknown index="6"/><Unknown index="10"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
