<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Counter" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00003}"
  description="Time-event counter that asks to terminate, FMI 2.0 Model Exchange" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="counter" canNotUseMemoryManagementFunctions="true"/>
  <DefaultExperiment startTime="0" stopTime="10"/>
  <ModelVariables>
    <ScalarVariable name="count" valueReference="0" causality="output" variability="discrete" initial="exact" description="whole seconds counted"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="stop_at" valueReference="1" causality="parameter" variability="fixed" description="count at which the FMU asks to terminate"><Integer start="3"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1"/></Outputs>
    
  </ModelStructure>
</fmiModelDescription>
