<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EarlyReturn3" instantiationToken="{5b0c3e7a-2f41-4d8e-9c3a-7e1f0b6d3a03}"
  description="An internal event every period; with earlyReturnAllowed, a step that crosses one returns early at it"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="EarlyReturn3" canHandleVariableCommunicationStepSize="true"
    mightReturnEarlyFromDoStep="true" hasEventMode="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logEvents" description="What the FMU does on its own: the early returns"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="period" valueReference="1" causality="parameter" variability="fixed" start="0.25"
      description="The time between two internal events; the first is one period after the start"/>
    <Int32 name="events" valueReference="2" causality="output" variability="discrete"
      description="The number of events passed"/>
    <Float64 name="last_event" valueReference="3" causality="output" variability="discrete"
      description="The time of the last event passed (0 before the first)"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
