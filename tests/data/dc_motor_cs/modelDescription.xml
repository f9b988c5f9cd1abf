<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="DCShuntMotorCS" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00001}"
  description="DC shunt motor (Eqs. 3.19-3.22), FMI 2.0 Co-Simulation, optional armature inductance"
  generationTool="cosim tests (hand-written C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dc_motor_cs" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="1"/><Unit name="Wb"/><Unit name="Ohm"/><Unit name="H"/><Unit name="V"/><Unit name="A"/>
    <Unit name="rad/s"/><Unit name="N.m"/><Unit name="W"/><Unit name="s"/>
  </UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="z" valueReference="0" causality="parameter" variability="fixed" description="number of conductors"><Real start="100" unit="1"/></ScalarVariable>
    <ScalarVariable name="poles" valueReference="1" causality="parameter" variability="fixed" description="number of poles"><Real start="8" unit="1"/></ScalarVariable>
    <ScalarVariable name="a" valueReference="2" causality="parameter" variability="fixed" description="parallel paths"><Real start="2" unit="1"/></ScalarVariable>
    <ScalarVariable name="phi" valueReference="3" causality="parameter" variability="fixed" description="flux per pole"><Real start="0.025" unit="Wb"/></ScalarVariable>
    <ScalarVariable name="R_a" valueReference="4" causality="parameter" variability="fixed" description="armature resistance"><Real start="0.2" unit="Ohm"/></ScalarVariable>
    <ScalarVariable name="L_a" valueReference="5" causality="parameter" variability="fixed" description="armature inductance (0: algebraic)"><Real start="0" unit="H"/></ScalarVariable>
    <ScalarVariable name="E_s" valueReference="6" causality="parameter" variability="fixed" description="source voltage"><Real start="48" unit="V"/></ScalarVariable>
    <ScalarVariable name="w" valueReference="7" causality="input" variability="continuous" description="shaft speed"><Real start="0" unit="rad/s"/></ScalarVariable>
    <ScalarVariable name="tau" valueReference="8" causality="output" variability="continuous" initial="calculated" description="shaft torque"><Real unit="N.m"/></ScalarVariable>
    <ScalarVariable name="I_a" valueReference="9" causality="output" variability="continuous" initial="calculated" description="armature current"><Real unit="A"/></ScalarVariable>
    <ScalarVariable name="P_el" valueReference="10" causality="output" variability="continuous" initial="calculated" description="electrical power"><Real unit="W"/></ScalarVariable>
    <ScalarVariable name="h_internal" valueReference="11" causality="parameter" variability="fixed" description="RK4 sub-step of the armature current (L_a > 0)"><Real start="1e-05" unit="s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
