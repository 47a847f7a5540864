<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Feedthrough" guid="{7d1c3a52-3c1e-4c8e-9a51-0c0a3e6b1a03}"
  description="Direct feedthrough of every type; checks neither its gain's limits nor its enumeration's items"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Feedthrough" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="plain" value="1"/>
        <Item name="negate" value="2"/>
        <Item name="spare" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="r_in" valueReference="0" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="r_out" valueReference="1" causality="output" variability="continuous" description="gain * r_in, negated in mode 2">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="gain" valueReference="2" causality="parameter" variability="fixed">
      <Real start="1" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="i_in" valueReference="0" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="i_out" valueReference="1" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="2" causality="parameter" variability="fixed">
      <Enumeration declaredType="Mode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="b_in" valueReference="0" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="b_out" valueReference="1" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="s_in" valueReference="0" causality="input" variability="discrete">
      <String start="a"/>
    </ScalarVariable>
    <ScalarVariable name="s_out" valueReference="1" causality="output" variability="discrete">
      <String/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="8" dependencies="7"/>
      <Unknown index="10" dependencies="9"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 3 6"/>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="8" dependencies="7"/>
      <Unknown index="10" dependencies="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
