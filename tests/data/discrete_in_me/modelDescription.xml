<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="DiscreteIn" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00013}"
  description="Discrete inputs set in Event Mode only, FMI 2.0 Model Exchange" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="discrete_in" canNotUseMemoryManagementFunctions="true" completedIntegratorStepNotNeeded="true"/>
  <ModelVariables>
    <ScalarVariable name="level" valueReference="0" causality="input" variability="discrete" description="discrete Real input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous" description="continuous input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="2" causality="local" variability="continuous" initial="exact" description="integral of the inputs"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated" description="its derivative"><Real derivative="3"/></ScalarVariable>
    <ScalarVariable name="rate" valueReference="4" causality="output" variability="continuous" initial="calculated" description="level + n + flag + u"><Real/></ScalarVariable>
    <ScalarVariable name="x_out" valueReference="5" causality="output" variability="continuous" initial="calculated" description="x"><Real/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="input" variability="discrete" description="Integer input"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="flag" valueReference="0" causality="input" variability="discrete" description="Boolean input"><Boolean start="false"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="5" dependencies="1 2 7 8"/><Unknown index="6" dependencies="3"/></Outputs>
    <Derivatives><Unknown index="4" dependencies="1 2 7 8"/></Derivatives>
    <InitialUnknowns><Unknown index="4"/><Unknown index="5"/><Unknown index="6"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
