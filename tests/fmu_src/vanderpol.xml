<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="vanderpol"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f001}" numberOfEventIndicators="0"
  description="forced Van der Pol oscillator, mu = 1">
  <ModelExchange modelIdentifier="vanderpol"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="15" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="local" variability="continuous" initial="exact">
      <Real start="2" min="-5" max="5" nominal="2"/>
    </ScalarVariable>
    <ScalarVariable name="der(y)" valueReference="1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="1"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="2" causality="local" variability="continuous" initial="exact">
      <Real start="0" unit="1/s" min="-50" max="50" nominal="3"/>
    </ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="3" causality="local" variability="continuous" initial="calculated">
      <Real derivative="3"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="4" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="5" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Derivatives>
      <Unknown index="2"/>
      <Unknown index="4"/>
    </Derivatives>
  </ModelStructure>
</fmiModelDescription>
