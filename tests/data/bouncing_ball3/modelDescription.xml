<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BouncingBall3" instantiationToken="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00005}"
  description="Bouncing ball, FMI 3.0 Model Exchange and Co-Simulation, with Float32, Int32 and Boolean variables"
  generationTool="cosim tests (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="bouncing_ball3" canGetAndSetFMUState="false" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="bouncing_ball3" canGetAndSetFMUState="false" canHandleVariableCommunicationStepSize="true"
    fixedInternalStepSize="0.01" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Height" quantity="Length" unit="m"/>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="time"/>
    <Float64 name="h" valueReference="1" causality="output" variability="continuous" initial="calculated" declaredType="Height" description="height"/>
    <Float64 name="v" valueReference="2" causality="output" variability="continuous" initial="calculated" derivative="1" unit="m/s" description="velocity"/>
    <Float64 name="der(v)" valueReference="3" causality="local" variability="continuous" initial="calculated" derivative="2" unit="m/s2" description="acceleration"/>
    <Float64 name="g" valueReference="4" causality="parameter" variability="fixed" start="9.81" unit="m/s2" description="gravity"/>
    <Float64 name="h0" valueReference="5" causality="parameter" variability="fixed" start="1" declaredType="Height" description="initial height"/>
    <Float32 name="e" valueReference="6" causality="parameter" variability="fixed" start="0.7" description="coefficient of restitution"/>
    <Int32 name="bounces" valueReference="7" causality="output" variability="discrete" initial="calculated" description="bounces so far"/>
    <Int32 name="max_bounces" valueReference="8" causality="parameter" variability="fixed" start="0" description="terminate after so many bounces (0: never)"/>
    <Boolean name="rising" valueReference="9" causality="output" variability="discrete" initial="calculated" description="moving up"/>
    <Float64 name="state" valueReference="10" causality="output" variability="continuous" initial="calculated" description="(h, v)"><Dimension start="2"/></Float64>
    <Float64 name="weights" valueReference="11" causality="parameter" variability="fixed" start="0 0 0" unit="m" description="three weights"><Dimension start="3"/></Float64>
    <Float64 name="weighted" valueReference="12" causality="output" variability="discrete" initial="calculated" unit="m" description="the weights' sum"/>
    <UInt8 name="codes" valueReference="13" causality="parameter" variability="fixed" start="0 0" description="two codes"><Dimension start="2"/></UInt8>
    <Int32 name="code_sum" valueReference="14" causality="output" variability="discrete" initial="calculated" description="the codes' sum"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="2"/>
    <Output valueReference="7"/>
    <Output valueReference="9"/>
    <Output valueReference="10"/>
    <Output valueReference="12"/>
    <Output valueReference="14"/>
    <ContinuousStateDerivative valueReference="2"/>
    <ContinuousStateDerivative valueReference="3"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="14"/>
    <EventIndicator valueReference="1"/>
  </ModelStructure>
</fmiModelDescription>
