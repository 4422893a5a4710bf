<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="msd"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f002}" numberOfEventIndicators="0"
  description="mass-spring-damper driven by a force">
  <ModelExchange modelIdentifier="msd"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="local" variability="continuous" initial="exact">
      <Real start="0.1" unit="m" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="1" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="2" causality="local" variability="continuous" initial="exact">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="3" causality="local" variability="continuous" initial="calculated">
      <Real derivative="3"/>
    </ScalarVariable>
    <ScalarVariable name="F" valueReference="4" causality="input" variability="continuous">
      <Real start="0.5" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="5" causality="parameter" variability="fixed" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="6" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="7" causality="parameter" variability="fixed" initial="exact">
      <Real start="8"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Derivatives>
      <Unknown index="2"/>
      <Unknown index="4"/>
    </Derivatives>
  </ModelStructure>
</fmiModelDescription>
