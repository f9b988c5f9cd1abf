<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FaultyCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00021}"
  description="A clock that crashes or hangs in fmi2DoStep on request, FMI 2.0 Co-Simulation" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="faulty_cs" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions><Unit name="s"><BaseUnit s="1"/></Unit></UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" initial="calculated" description="the FMU's time"><Real unit="s"/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="1" causality="output" variability="discrete" initial="calculated" description="steps taken"><Real/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="2" causality="parameter" variability="fixed" description="0 normal, 1 segmentation fault, 2 endless loop, 3 fmi2Error in fmi2DoStep from fault_time on"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="fault_time" valueReference="3" causality="parameter" variability="fixed" description="the first step time of the fault"><Real start="0" unit="s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/><Unknown index="2" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="1"/><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
