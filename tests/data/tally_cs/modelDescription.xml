<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TallyCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00031}"
  description="Tally of typed inputs, FMI 2.0 Co-Simulation" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="tally_cs" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.25"/>
  <ModelVariables>
    <ScalarVariable name="r" valueReference="0" causality="input" variability="continuous" description="rate added while open"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="area" valueReference="1" causality="output" variability="continuous" initial="exact" description="sum of r h over the open steps"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="input" variability="discrete" description="added at every step"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="offset" valueReference="1" causality="parameter" variability="fixed" description="total's start"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="total" valueReference="2" causality="output" variability="discrete" initial="calculated" description="offset plus the sum of n over the steps"><Integer/></ScalarVariable>
    <ScalarVariable name="gate" valueReference="0" causality="input" variability="discrete" description="open while true (unless inverted)"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="invert" valueReference="1" causality="parameter" variability="fixed" description="open while the gate is false"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="open" valueReference="2" causality="output" variability="discrete" initial="calculated" description="gate xor invert"><Boolean/></ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="input" variability="discrete" description="a text"><String start=""/></ScalarVariable>
    <ScalarVariable name="echo" valueReference="1" causality="output" variability="discrete" initial="calculated" description="the label when the last step began"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="5" dependencies=""/><Unknown index="8" dependencies="6 7"/><Unknown index="10" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="5" dependencies="4"/><Unknown index="8" dependencies="6 7"/><Unknown index="10" dependencies="9"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
