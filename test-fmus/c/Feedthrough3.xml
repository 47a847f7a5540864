<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Feedthrough3" instantiationToken="{5b0c3e7a-2f41-4d8e-9c3a-7e1f0b6d3a02}"
  description="Direct feedthrough of Float64 (times gain), Int32, Boolean and String"
  generationTool="hauv test-fmus (C)" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Feedthrough3" canHandleVariableCommunicationStepSize="true"
    mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logEvents" description="What the FMU does on its own (nothing, for this one)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="f_in" valueReference="1" causality="input" variability="continuous" start="0"/>
    <Float64 name="f_out" valueReference="2" causality="output" variability="continuous"
      description="gain * f_in"/>
    <Float64 name="gain" valueReference="3" causality="parameter" variability="fixed" start="1"/>
    <Int32 name="i_in" valueReference="4" causality="input" variability="discrete" start="0"/>
    <Int32 name="i_out" valueReference="5" causality="output" variability="discrete"/>
    <Boolean name="b_in" valueReference="6" causality="input" variability="discrete" start="false"/>
    <Boolean name="b_out" valueReference="7" causality="output" variability="discrete"/>
    <String name="s_in" valueReference="8" causality="input" variability="discrete">
      <Start value="a"/>
    </String>
    <String name="s_out" valueReference="9" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="5" dependencies="4"/>
    <Output valueReference="7" dependencies="6"/>
    <Output valueReference="9" dependencies="8"/>
    <InitialUnknown valueReference="2" dependencies="1 3"/>
    <InitialUnknown valueReference="5" dependencies="4"/>
    <InitialUnknown valueReference="7" dependencies="6"/>
    <InitialUnknown valueReference="9" dependencies="8"/>
  </ModelStructure>
</fmiModelDescription>
