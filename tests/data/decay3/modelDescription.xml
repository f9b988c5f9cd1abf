<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Decay3" instantiationToken="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00014}"
  description="Three decays in one array state, FMI 3.0 Model Exchange" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="structured">
  <ModelExchange modelIdentifier="decay3" canGetAndSetFMUState="false" needsCompletedIntegratorStep="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="time"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="the decays"><Dimension start="3"/></Float64>
    <Float64 name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated" derivative="1" unit="1/s" description="their derivatives"><Dimension start="3"/></Float64>
    <Float64 name="rates" valueReference="3" causality="parameter" variability="fixed" start="1 2 3" unit="1/s" description="decay rates"><Dimension start="3"/></Float64>
    <Float64 name="x0" valueReference="4" causality="parameter" variability="fixed" start="1 1 1" description="initial values"><Dimension start="3"/></Float64>
    <Float64 name="total" valueReference="5" causality="output" variability="continuous" initial="calculated" description="x[1] + x[2] + x[3]"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="5"/>
    <ContinuousStateDerivative valueReference="2"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
