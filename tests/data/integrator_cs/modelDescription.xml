<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="IntegratorCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00021}"
  description="x' = u, exact over a held step, FMI 2.0 Co-Simulation" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="integrator_cs" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x0" valueReference="0" causality="parameter" variability="fixed" description="start value"><Real start="1" unit="m"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous" description="rate"><Real start="0" unit="m/s"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="2" causality="output" variability="continuous" initial="calculated" description="the integral"><Real unit="mm"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="3" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="3" dependencies="1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
