<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Reset3" instantiationToken="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00042}"
  description="Logs its calling sequence and clamps some parameters at fmi3EnterInitializationMode, FMI 3.0 Co-Simulation"
  generationTool="cosim tests (hand-written C)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="reset3" canGetAndSetFMUState="false" canHandleVariableCommunicationStepSize="true"
    hasEventMode="false"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.25"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="time"/>
    <Float64 name="p" valueReference="1" causality="parameter" variability="fixed" start="0" description="a parameter"/>
    <Float64 name="y" valueReference="2" causality="output" variability="continuous" initial="calculated" description="p"/>
    <Float32 name="f" valueReference="3" causality="parameter" variability="fixed" start="0.5" description="clamped to at most 1 at fmi3EnterInitializationMode"/>
    <Int64 name="big" valueReference="4" causality="parameter" variability="fixed" start="0" description="clamped to at most 2^62 at fmi3EnterInitializationMode"/>
    <Int32 name="big_mod" valueReference="5" causality="output" variability="discrete" initial="calculated" description="big mod 1000003"/>
    <Int32 name="calls" valueReference="6" causality="output" variability="discrete" initial="calculated" description="the call log: one digit per change of call (1 instantiate, 3 set, 4 enter initialisation mode, 5 exit it, 6 step), at most 9"/>
    <Float64 name="w" valueReference="7" causality="parameter" variability="tunable" start="0 0" description="each element clamped to at most 1 at fmi3EnterInitializationMode"><Dimension start="2"/></Float64>
    <Float32 name="f_out" valueReference="8" causality="output" variability="continuous" initial="calculated" description="f"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2"/>
    <Output valueReference="5"/>
    <Output valueReference="6"/>
    <Output valueReference="8"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
