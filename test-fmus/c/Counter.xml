<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Counter" guid="{7d1c3a52-3c1e-4c8e-9a51-0c0a3e6b1a01}"
  description="Counts steps and ends its own simulation at end_time (fmi2Discard with fmi2Terminated)"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Counter" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="clock" valueReference="0" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="end_time" valueReference="1" causality="parameter" variability="fixed">
      <Real start="0.35"/>
    </ScalarVariable>
    <ScalarVariable name="count" valueReference="0" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="terminate" valueReference="0" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
