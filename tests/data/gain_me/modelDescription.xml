<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Gain" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00006}"
  description="y = k u + b (feed-through) and z = x, x' = u (no feed-through), FMI 2.0 Model Exchange"
  generationTool="cosim tests (hand-written C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="gain" canNotUseMemoryManagementFunctions="true" completedIntegratorStepNotNeeded="true"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="z" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed"><Real start="0.5"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="4" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="5" causality="local" variability="continuous" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="6" causality="local" variability="continuous" initial="calculated"><Real derivative="6"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1" dependenciesKind="dependent"/><Unknown index="3" dependencies="6" dependenciesKind="dependent"/></Outputs>
    <Derivatives><Unknown index="7" dependencies="1" dependenciesKind="dependent"/></Derivatives>
    <InitialUnknowns><Unknown index="2"/><Unknown index="3"/><Unknown index="7"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
