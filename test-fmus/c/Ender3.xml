<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Ender3" instantiationToken="{5b0c3e7a-2f41-4d8e-9c3a-7e1f0b6d3a01}"
  description="Counts steps and ends its own simulation at end_time (fmi3OK with terminateSimulation and lastSuccessfulTime = end_time)"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Ender3" canHandleVariableCommunicationStepSize="true"
    mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logEvents" description="What the FMU does on its own: the end of the simulation"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="end_time" valueReference="1" causality="parameter" variability="fixed" start="0.35"
      description="The time at which the FMU ends the simulation"/>
    <Int32 name="count" valueReference="2" causality="output" variability="discrete"
      description="The number of steps, the one that ends the simulation included"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
