<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Timer" guid="{8e4d2c6a-1f3b-4a7e-b5d9-6c0e3f2a9b02}"
  description="x' = u, u switching from sign to -sign at t_switch, announced as a time event"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Timer" completedIntegratorStepNotNeeded="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.03"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="1" causality="local" variability="continuous">
      <Real derivative="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_switch" valueReference="2" causality="parameter" variability="fixed">
      <Real start="0.5" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="switched_at" valueReference="3" causality="output" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="4" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="sign" valueReference="0" causality="input" variability="discrete">
      <Integer start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="1"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="6"/>
    </Outputs>
    <Derivatives>
      <Unknown index="2" dependencies="6"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="6"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
