<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Stiff" guid="{c7a1e5f3-2b8d-4c9a-8e6f-0d4b7a3c5e03}"
  description="A stiff linear system, eigenvalues -1 and -k: x1' = -x1, x2' = k (x1 - x2)"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Stiff" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x1" valueReference="0" causality="output" variability="continuous" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="der(x1)" valueReference="1" causality="local" variability="continuous">
      <Real derivative="1"/>
    </ScalarVariable>
    <ScalarVariable name="x2" valueReference="2" causality="output" variability="continuous" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="der(x2)" valueReference="3" causality="local" variability="continuous">
      <Real derivative="3"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="4" causality="parameter" variability="fixed">
      <Real start="1e5"/>
    </ScalarVariable>
    <ScalarVariable name="reach" valueReference="5" causality="parameter" variability="fixed"
      description="with reach > 0, fmi2GetDerivatives discards times more than reach past the last completed step">
      <Real start="0" unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="1"/>
      <Unknown index="3" dependencies="3"/>
    </Outputs>
    <Derivatives>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="4" dependencies="1 3"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="4" dependencies="1 3 5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
