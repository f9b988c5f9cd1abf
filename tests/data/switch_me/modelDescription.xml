<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Switch" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00010}"
  description="Hysteresis switch with a first-order lag, FMI 2.0 Model Exchange" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="switch" canNotUseMemoryManagementFunctions="true" completedIntegratorStepNotNeeded="true"/>
  <UnitDefinitions>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous" description="switching input"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="upper" valueReference="1" causality="parameter" variability="fixed" description="opens above"><Real unit="m/s" start="0.3"/></ScalarVariable>
    <ScalarVariable name="lower" valueReference="2" causality="parameter" variability="fixed" description="closes below"><Real unit="m/s" start="0.25"/></ScalarVariable>
    <ScalarVariable name="tau" valueReference="3" causality="parameter" variability="fixed" description="lag time constant"><Real unit="s" start="0.01"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="local" variability="continuous" initial="exact" description="lagged switch state"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(y)" valueReference="5" causality="local" variability="continuous" initial="calculated" description="its derivative"><Real unit="1/s" derivative="5"/></ScalarVariable>
    <ScalarVariable name="first_open" valueReference="6" causality="output" variability="discrete" initial="calculated" description="time of the first opening, -1 before"><Real unit="s"/></ScalarVariable>
    <ScalarVariable name="openings" valueReference="0" causality="output" variability="discrete" initial="calculated" description="openings so far"><Integer/></ScalarVariable>
    <ScalarVariable name="open" valueReference="0" causality="output" variability="discrete" initial="calculated" description="switch state"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="7" dependencies=""/><Unknown index="8" dependencies=""/><Unknown index="9" dependencies=""/></Outputs>
    <Derivatives><Unknown index="6" dependencies="5"/></Derivatives>
    <InitialUnknowns><Unknown index="6"/><Unknown index="7"/><Unknown index="8"/><Unknown index="9"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
