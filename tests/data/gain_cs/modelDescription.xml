<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="GainCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00022}"
  description="y = k u, FMI 2.0 Co-Simulation, direct feed-through" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="gain_cs" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="tunable" description="gain"><Real start="-1" unit="1/s"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous" description="input"><Real start="0" unit="m"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous" initial="calculated" description="k u"><Real unit="m/s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="3" dependencies="1 2"/></Outputs>
    <InitialUnknowns><Unknown index="3" dependencies="1 2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
