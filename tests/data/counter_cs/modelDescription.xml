<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CounterCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00011}"
  description="Whole-second counter that asks to terminate, FMI 2.0 Co-Simulation" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="counter_cs" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions><Unit name="s"><BaseUnit s="1"/></Unit></UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.5"/>
  <ModelVariables>
    <ScalarVariable name="level" valueReference="0" causality="output" variability="discrete" initial="calculated" description="whole seconds as a discrete Real"><Real/></ScalarVariable>
    <ScalarVariable name="clock" valueReference="1" causality="output" variability="continuous" initial="calculated" description="time"><Real unit="s"/></ScalarVariable>
    <ScalarVariable name="count" valueReference="0" causality="output" variability="discrete" initial="calculated" description="whole seconds counted"><Integer/></ScalarVariable>
    <ScalarVariable name="stop_at" valueReference="1" causality="parameter" variability="fixed" description="count at which the FMU asks to terminate (0: never)"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="odd" valueReference="0" causality="output" variability="discrete" initial="calculated" description="count is odd"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/><Unknown index="2" dependencies=""/><Unknown index="3" dependencies=""/><Unknown index="5" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="1"/><Unknown index="2"/><Unknown index="3"/><Unknown index="5"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
