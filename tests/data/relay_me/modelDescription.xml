<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Relay" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00004}"
  description="Relay with hysteresis and every FMI 2 variable type, FMI 2.0 Model Exchange" generationTool="cosim tests (hand-written C)"
  variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="relay" canNotUseMemoryManagementFunctions="true" completedIntegratorStepNotNeeded="true"/>
  <UnitDefinitions>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Position"><Real quantity="Length" unit="mm"/></SimpleType>
    <SimpleType name="Mode"><Enumeration><Item name="normal" value="1"/><Item name="inverted" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous" description="switching input"><Real declaredType="Position" start="0"/></ScalarVariable>
    <ScalarVariable name="upper" valueReference="1" causality="parameter" variability="fixed" description="switches on above"><Real declaredType="Position" start="210"/></ScalarVariable>
    <ScalarVariable name="lower" valueReference="2" causality="parameter" variability="fixed" description="switches off below"><Real declaredType="Position" start="190"/></ScalarVariable>
    <ScalarVariable name="force" valueReference="3" causality="output" variability="discrete" initial="calculated" description="gain while active"><Real unit="N"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="0" causality="parameter" variability="fixed" description="force while active [N]"><Integer start="100"/></ScalarVariable>
    <ScalarVariable name="switches" valueReference="1" causality="output" variability="discrete" initial="calculated" description="switchings so far"><Integer/></ScalarVariable>
    <ScalarVariable name="label_length" valueReference="2" causality="output" variability="discrete" initial="calculated" description="length of label"><Integer/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="3" causality="parameter" variability="fixed" description="normal: active when on; inverted: active when off"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="output" variability="discrete" initial="calculated" description="relay state"><Boolean/></ScalarVariable>
    <ScalarVariable name="enabled" valueReference="1" causality="parameter" variability="fixed" description="relay enabled"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed" description="a name"><String start="relay"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4" dependencies="1" dependenciesKind="dependent"/><Unknown index="6" dependencies=""/><Unknown index="7" dependencies=""/><Unknown index="9" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="4"/><Unknown index="6"/><Unknown index="7"/><Unknown index="9"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
