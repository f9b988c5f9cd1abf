<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Decay3" instantiationToken="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00014}"
  description="Three decays in one array state, FMI 3.0 Model Exchange" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="structured">
  <ModelExchange modelIdentifier="decay3" canGetAndSetFMUState="false" needsCompletedIntegratorStep="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0.5" stopTime="1.5"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="time"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="the decays"><Dimension start="3"/></Float64>
    <Float64 name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated" derivative="1" unit="1/s" description="their derivatives"><Dimension start="3"/></Float64>
    <Float64 name="rates" valueReference="3" causality="parameter" variability="fixed" start="1 2 3" unit="1/s" min="0" max="100" description="decay rates"><Dimension start="3"/></Float64>
    <Float64 name="x0" valueReference="4" causality="parameter" variability="fixed" start="1 1 1" description="initial values"><Dimension start="3"/></Float64>
    <Float64 name="total" valueReference="5" causality="output" variability="continuous" initial="calculated" description="x[1] + x[2] + x[3]"/>
    <Int64 name="big" valueReference="6" causality="parameter" variability="fixed" start="0" description="a large integer"/>
    <UInt64 name="ubig" valueReference="7" causality="parameter" variability="fixed" start="0" description="a large unsigned integer"/>
    <Int32 name="big_mod" valueReference="8" causality="output" variability="discrete" initial="calculated" description="big mod 1000003"/>
    <Int32 name="ubig_mod" valueReference="9" causality="output" variability="discrete" initial="calculated" description="ubig mod 1000003"/>
    <Float64 name="clock" valueReference="10" causality="output" variability="continuous" initial="calculated" unit="s" description="the FMU's time"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="5"/>
    <Output valueReference="8"/>
    <Output valueReference="9"/>
    <Output valueReference="10"/>
    <ContinuousStateDerivative valueReference="2"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
  </ModelStructure>
</fmiModelDescription>
