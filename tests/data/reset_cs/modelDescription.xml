<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ResetCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00041}"
  description="Resets its parameters in fmi2SetupExperiment (as 20-sim FMUs do) and clamps some at fmi2EnterInitializationMode, FMI 2.0 Co-Simulation"
  generationTool="cosim tests (hand-written C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="reset_cs" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.25"/>
  <ModelVariables>
    <ScalarVariable name="mt0_init" valueReference="0" causality="parameter" variability="fixed" description="reset to 0 by fmi2SetupExperiment"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="1" causality="parameter" variability="fixed" description="reset to 1 by fmi2SetupExperiment, clamped to at most 10 at fmi2EnterInitializationMode"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input" variability="continuous" description="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="limit" valueReference="3" causality="output" variability="continuous" initial="calculated" description="mt0_init"><Real/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="calculated" description="gain u (feed-through)"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="5" causality="output" variability="continuous" initial="exact" description="x' = gain, reset to 0 by fmi2SetupExperiment"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="parameter" variability="fixed" description="reset to 1 by fmi2SetupExperiment, clamped to at most 5 at fmi2EnterInitializationMode"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="calls" valueReference="1" causality="output" variability="discrete" initial="calculated" description="the call log: one digit per change of call (1 instantiate, 2 setup experiment, 3 set, 4 enter initialisation mode, 5 exit it, 6 step), at most 9"><Integer/></ScalarVariable>
    <ScalarVariable name="n_out" valueReference="2" causality="output" variability="discrete" initial="calculated" description="n"><Integer/></ScalarVariable>
    <ScalarVariable name="tag" valueReference="0" causality="parameter" variability="fixed" description="reset to empty by fmi2SetupExperiment, cut to 3 characters at fmi2EnterInitializationMode"><String start=""/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4" dependencies=""/><Unknown index="5" dependencies="3"/><Unknown index="6" dependencies=""/><Unknown index="8" dependencies=""/><Unknown index="9" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="4" dependencies="1"/><Unknown index="5" dependencies="2 3"/><Unknown index="8" dependencies=""/><Unknown index="9" dependencies="7"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
