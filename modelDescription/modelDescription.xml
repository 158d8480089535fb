<?xml version="1.0" encoding="UTF-8"?>
<!-- The one source of the FMU's variables, in FMI 2.0's form without a ModelStructure. build.rs
     generates from it the Rust side, the FMI 2.0 and FMI 3.0 modelDescription.xml and their
     ModelStructure (numbered from the variables, so no index is written by hand), and fills in
     the guid (a name-based UUID of this content). Source-only attributes, written to neither
     description: fmi3Description (an element's FMI 3 wording) and label (a loss's short name).
     An FMI 3-only array is a ScalarVariable with a <Dimension>. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="StirlingCryocooler"
  guid="{00000000-0000-0000-0000-000000000000}"
  description="Isothermal (second-order) Stirling cryocooler model with losses of Li and Grosu, Int. J. Refrigeration 2017, validated on the OMEGA (Mars Express) cooler and the Philips PPG-102"
  author="stirling-fmu contributors"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="stirling-fmu"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="StirlingCryocooler"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="µm" factor="1000000.0"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1000000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="mm3" factor="1000000000.0"/>
      <DisplayUnit name="cm3" factor="1000000.0"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-05"/>
      <DisplayUnit name="MPa" factor="1e-06"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1" offset="-273.15"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="mW" factor="1000"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="mJ" factor="1000"/>
      <DisplayUnit name="kJ" factor="0.001"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="mg" factor="1000000.0"/>
      <DisplayUnit name="g" factor="1000.0"/>
    </Unit>
    <Unit name="kg/s">
      <BaseUnit kg="1" s="-1"/>
      <DisplayUnit name="mg/s" factor="1000000.0"/>
      <DisplayUnit name="g/s" factor="1000.0"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="mN.m" factor="1000"/>
    </Unit>
    <Unit name="W/(m.K)">
      <BaseUnit kg="1" m="1" s="-3" K="-1"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
      <DisplayUnit name="1/cm" factor="0.01"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="W/A">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="rad/s/K">
      <BaseUnit s="-1" K="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2/K">
      <BaseUnit s="-2" K="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="K/W">
      <BaseUnit kg="-1" m="-2" s="3" K="1"/>
    </Unit>
    <Unit name="W/K">
      <BaseUnit kg="1" m="2" s="-3" K="-1"/>
    </Unit>
    <Unit name="J/K">
      <BaseUnit kg="1" m="2" s="-2" K="-1"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <!-- The loss registry: every losses.* switch has one of these two types, which say what its
         loss is charged to. build.rs generates the Rust Loss enum from the switches. -->
    <SimpleType name="WorkLossSwitch" description="Includes a work loss, charged to the input power (eq. 10)">
      <Boolean/>
    </SimpleType>
    <SimpleType name="HeatLossSwitch" description="Includes a heat loss, charged to the cooling (eq. 11)">
      <Boolean/>
    </SimpleType>
    <SimpleType name="Species">
      <Enumeration>
        <Item name="helium" value="1" description="Helium-4"/>
        <Item name="hydrogen" value="2" description="Normal hydrogen"/>
        <Item name="nitrogen" value="3" description="Nitrogen"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Kinematics">
      <Enumeration>
        <Item name="gamma_sin" value="1" description="Gamma machine, sinusoidal motion (OMEGA)"/>
        <Item name="alpha_sin" value="2" description="Alpha machine, sinusoidal motion"/>
        <Item name="beta_sin" value="3" description="Beta machine (one bore), sinusoidal motion"/>
        <Item name="beta_crank" value="4" description="Beta machine, crank and connecting rod (PPG-102)"/>
        <Item name="alpha_crank" value="5" description="Alpha machine, crank and connecting rod"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ChargeMode">
      <Enumeration>
        <Item name="mean_pressure" value="1" description="Gas mass set so that the cycle-mean pressure equals mean_pressure"/>
        <Item name="fixed_mass" value="2" description="Gas charged at charge.fill_pressure and charge.fill_temperature, then kept"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="MeanPressureDefinition">
      <Enumeration>
        <Item name="arithmetic" value="1" description="Cycle average of p"/>
        <Item name="geometric" value="2" description="sqrt(p_max p_min)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="RegeneratorFlowMode">
      <Enumeration>
        <Item name="max" value="1" description="Half of the maximum pressure drop times the maximum velocity (model reference §8.1 default)"/>
        <Item name="instant" value="2" description="Time-resolved pressure drop times velocity"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FiniteSpeedMode">
      <Enumeration>
        <Item name="instant" value="1" description="Time-resolved p a w_p^2 A_p / c"/>
        <Item name="mean" value="2" description="2 dp_fs V_c0 with mean values"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="HysteresisFunction">
      <Enumeration>
        <Item name="lee" value="1" description="Lee conduction-limited slab solution"/>
        <Item name="kornhauser" value="2" description="Kornhauser and Smith Nu = 0.56 Pe^0.69"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="HysteresisVolume">
      <Enumeration>
        <Item name="compression" value="1" description="Mean compression-space volume"/>
        <Item name="working" value="2" description="Mean volume of the whole working gas"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="HysteresisHydraulicDiameter">
      <Enumeration>
        <Item name="compression" value="1" description="4V/(2A_p + 4V/D_p), a cylinder of the piston bore"/>
        <Item name="piston_faces" value="2" description="4V/(2A_p), the piston faces only"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FrictionMode">
      <Enumeration>
        <Item name="correlation" value="1" description="CAFS mean-pressure-loss correlation, eqs. 24-25"/>
        <Item name="efficiency" value="2" description="(1/eta_m - 1) times the other input terms, eq. 25'"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FrictionVolume">
      <Enumeration>
        <Item name="piston" value="1" description="Piston swept volume"/>
        <Item name="piston_and_displacer" value="2" description="Piston plus displacer swept volume"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ExergyReference">
      <Enumeration>
        <Item name="hot_end" value="1" description="T0 = T_hot"/>
        <Item name="fixed" value="2" description="T0 = exergy.reference_temperature"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="NoticeStatus">
      <Enumeration>
        <Item name="ok" value="1" description="Notices are logged with fmi2OK; the call returns fmi2OK"/>
        <Item name="warning" value="2" description="A call that logs a notice returns fmi2Warning"/>
        <Item name="discard" value="3" description="A call that logs a notice returns fmi2Discard (its work is done and kept)"/>
        <Item name="error" value="4" description="A call that logs a notice returns fmi2Error (its work is done and kept)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CrankAngleSource">
      <Enumeration>
        <Item name="input" value="1" description="The crank_angle input at the start of each step"/>
        <Item name="integrated" value="2" description="Integrated from speed, from the start value of crank_angle; later crank_angle values are ignored (with one warning)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="TimeResolution">
      <Enumeration>
        <Item name="crank_angle" value="1" description="March the crank angle on the substep grid; whole revolutions at constant inputs come from one cached revolution"/>
        <Item name="cycle_average" value="2" description="Quasi-steady: never march; cycle.* is the steady cycle at the inputs, energy.* integrates its powers (trapezoidal in the inputs), the instantaneous outputs are those of the steady cycle at the step end's crank angle"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="DriveModel">
      <Enumeration>
        <Item name="none" value="1" description="No drive: the model stops at the shaft; every drive output is 0"/>
        <Item name="bldc" value="2" description="Brushless DC motor and its drive electronics (model reference §15)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Regeneration">
      <Enumeration>
        <Item name="returned" value="1" description="Power the motor generates is returned to the bus"/>
        <Item name="dissipated" value="2" description="Power the motor generates is burned in the electronics (counted in drive.loss.electronics)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ControlMode">
      <Enumeration>
        <Item name="speed" value="1" description="The speed input sets the speed (default)"/>
        <Item name="cold_temperature" value="2" description="A PI controller sets the speed so that T_cold follows T_setpoint (the speed input is ignored)"/>
        <Item name="bus_power" value="3" description="The speed is solved so that cycle.bus_power equals bus_power_demand (needs drive.model = bldc; the speed input is ignored)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ColdHeadModel">
      <Enumeration>
        <Item name="input_temperature" value="1" description="T_cold is an input: the cold mass lives in the master (default)"/>
        <Item name="lumped" value="2" description="The FMU integrates the cold head's temperature itself from the heat_load input (the T_cold input is ignored)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Material">
      <Enumeration>
        <Item name="copper_ofhc" value="1" description="Oxygen-free high-conductivity copper (NIST cryogenic fit, 4 to 300 K)"/>
        <Item name="aluminium_6061_t6" value="2" description="Aluminium alloy 6061-T6 (NIST cryogenic fit, 4 to 300 K)"/>
        <Item name="stainless_steel_304" value="3" description="Stainless steel 304 (NIST cryogenic fit, 4 to 300 K)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ControlLimit">
      <Enumeration>
        <Item name="none" value="1" description="Nothing limits the speed command"/>
        <Item name="speed_min" value="2" description="control.speed_min"/>
        <Item name="speed_max" value="3" description="control.speed_max"/>
        <Item name="slew" value="4" description="control.slew_rate"/>
        <Item name="voltage" value="5" description="The bus voltage drive.bus_voltage, with the winding's and the converter's drops"/>
        <Item name="current" value="6" description="The converter's current limit drive.current_limit"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: fmi2EnterInitializationMode without fmi2SetupExperiment, and notices when notice_status = warning" fmi3Description="Warnings: notices when notice_status = warning"/>
    <Category name="logStatusDiscard" description="Discards: a value outside its declared min/max or enumeration, refused"/>
    <Category name="logStatusError" description="Errors: refused calls and invalid values"/>
    <Category name="logStatusFatal" description="Fatal errors: a caught panic"/>
    <Category name="logFmiCalls" description="Every FMI function call"/>
    <Category name="logNoticeRange" description="Notices: the operating point left the range a correlation or the gas property fits were made for (the model still evaluates; once per range)"/>
    <Category name="logNoticeIgnoredInput" description="Notices: an input is ignored (once each): crank_angle with crank_angle_source = integrated, speed in a regulating control.mode, T_cold with cold_head.model = lumped"/>
    <Category name="logNoticeCrankAngleJump" description="Notices: the crank_angle input does not continue the shaft path (once)"/>
    <Category name="logNoticeRegime" description="Notices: T_cold reached or passed T_hot, so the cold end is heated (once)"/>
    <Category name="logNoticeLimit" description="Notices: a limit binds the speed command (speed_min, speed_max, the slew rate, the bus voltage or the current limit; once per limit)"/>
    <Category name="logNoticeReversedRotation" description="Notices: a negative speed turns the machine backwards (once)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <!-- Declared ranges (min, max: inclusive; the set call refuses a value outside, and
         Parameters::validate enforces the same, generated from here). crank_angle: about 1.6e8
         revolutions; at its ends the spacing of doubles is 1.2e-7 rad, a fiftieth of the finest
         substep, and the grid index stays exact in a double. speed: about 9549 rpm either way,
         above any cryocooler's drive. Temperatures: from a few kelvin to well above ambient (the
         fits and correlations hold on narrower ranges; leaving those is a notice). Lengths stop at
         10 m and volumes at 1 m3 so that no derived quantity overflows; strictly positive
         quantities start at a small positive value because FMI bounds are inclusive. -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="crank_angle" valueReference="1" description="Unwrapped shaft angle theta, 0 with the displacer at top dead centre; over a step the shaft turns as theta(t) + speed (tau - t). As a double it rounds theta to within 1.1e-16 abs(theta) (6e-8 rad at its maximum of 1e9 rad); the FMU keeps the shaft position itself exactly (whole substeps and a fraction of one), so its results do not depend on how far the shaft has turned" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1e9" max="1e9" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="speed" valueReference="2" description="Shaft speed omega (0: at rest; negative: the machine turns backwards)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" min="-1000" max="1000" start="188.49555921538757"/>
    </ScalarVariable>
    <ScalarVariable name="T_cold" valueReference="3" description="Expansion-space (cold-end) temperature T_c" causality="input" variability="continuous">
      <Real unit="K" min="1" max="1000" start="77.0"/>
    </ScalarVariable>
    <ScalarVariable name="T_hot" valueReference="4" description="Compression-space (hot-end) temperature T_h" causality="input" variability="continuous">
      <Real unit="K" min="1" max="1000" start="290.0"/>
    </ScalarVariable>
    <ScalarVariable name="gas" valueReference="0" description="Working gas" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Species" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="kinematics" valueReference="1" description="Volume laws of the piston and displacer (model reference §2)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Kinematics" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="phase_shift" valueReference="5" description="Phase by which the displacer (expansion volume) leads the piston" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="mean_pressure" valueReference="6" description="Cycle-mean working-gas pressure (charge_mode = mean_pressure)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="1000" max="1e8" start="600000.0"/>
    </ScalarVariable>
    <ScalarVariable name="charge_mode" valueReference="2" description="How the gas mass is set" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ChargeMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="charge.fill_pressure" valueReference="7" description="Fill pressure of the whole machine at charge.fill_temperature (charge_mode = fixed_mass)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" min="1000" max="1e8" start="960000.0"/>
    </ScalarVariable>
    <ScalarVariable name="charge.fill_temperature" valueReference="8" description="Uniform machine temperature at filling (charge_mode = fixed_mass)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" min="1" max="1000" start="290.0"/>
    </ScalarVariable>
    <ScalarVariable name="piston.diameter" valueReference="9" description="Piston bore D_p" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.014"/>
    </ScalarVariable>
    <ScalarVariable name="piston.stroke" valueReference="10" description="Full piston stroke Z_p (twice the crank radius for crank kinematics)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="displacer.diameter" valueReference="11" description="Displacer diameter D_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="displacer.stroke" valueReference="12" description="Full displacer stroke Z_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="displacer.length" valueReference="13" description="Displacer length L_d (the gap length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.0476"/>
    </ScalarVariable>
    <ScalarVariable name="displacer.gap" valueReference="14" description="Radial displacer-cylinder gap (clearance) g_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="µm" min="1e-7" max="0.1" start="0.00016"/>
    </ScalarVariable>
    <ScalarVariable name="displacer.rod_diameter" valueReference="15" description="Displacer rod diameter (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="crank.rod_length" valueReference="16" description="Connecting-rod length (crank kinematics only)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="100" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="dead_volume.compression" valueReference="17" description="Compression-space dead volume V_dc" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="mm3" min="0" max="1" start="6.41e-08"/>
    </ScalarVariable>
    <ScalarVariable name="dead_volume.expansion" valueReference="18" description="Expansion-space dead volume V_de" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="mm3" min="0" max="1" start="1.13e-08"/>
    </ScalarVariable>
    <ScalarVariable name="dead_volume.cooler" valueReference="19" description="Cooler void volume V_k, at T_hot (0: no cooler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="mm3" min="0" max="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dead_volume.freezer" valueReference="20" description="Freezer void volume V_f, at T_cold (0: no freezer)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="mm3" min="0" max="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="regenerator.outer_diameter" valueReference="21" description="Outer diameter of the regenerator matrix" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.0031"/>
    </ScalarVariable>
    <ScalarVariable name="regenerator.inner_diameter" valueReference="22" description="Inner diameter of the regenerator matrix annulus (0: full cylinder)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="regenerator.length" valueReference="23" description="Regenerator length L_r" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.0418"/>
    </ScalarVariable>
    <ScalarVariable name="regenerator.porosity" valueReference="24" description="Matrix porosity epsilon; the regenerator void volume is epsilon x frontal area x length" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="0.99" start="0.668034111"/>
    </ScalarVariable>
    <ScalarVariable name="regenerator.wire_diameter" valueReference="25" description="Screen wire diameter d_w" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="µm" min="1e-7" max="0.01" start="3.586e-05"/>
    </ScalarVariable>
    <ScalarVariable name="regenerator.specific_area" valueReference="26" description="Wetted area per matrix volume a_v (0: screens, 4(1 - epsilon)/d_w)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0" max="1e7" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cooler.count" valueReference="3" description="Cooler (at T_hot): number of parallel tubes (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="cooler.diameter" valueReference="27" description="Cooler (at T_hot): tube inner diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cooler.length" valueReference="28" description="Cooler (at T_hot): tube length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="freezer.count" valueReference="4" description="Freezer (at T_cold): number of parallel tubes (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="freezer.diameter" valueReference="29" description="Freezer (at T_cold): tube inner diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="freezer.length" valueReference="30" description="Freezer (at T_cold): tube length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="passage.count" valueReference="5" description="Compression-space-to-regenerator passage (at T_hot): number of parallel tubes (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1000000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="passage.diameter" valueReference="31" description="Compression-space-to-regenerator passage (at T_hot): tube inner diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="1" start="0.0012"/>
    </ScalarVariable>
    <ScalarVariable name="passage.length" valueReference="32" description="Compression-space-to-regenerator passage (at T_hot): tube length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="conduction.conductivity" valueReference="33" description="Mean thermal conductivity of the conducting wall between T_cold and T_hot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W/(m.K)" min="0" max="1e4" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="conduction.outer_diameter" valueReference="34" description="Outer diameter of the conducting cylinder wall" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.0064"/>
    </ScalarVariable>
    <ScalarVariable name="conduction.inner_diameter" valueReference="35" description="Inner diameter of the conducting cylinder wall" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="conduction.length" valueReference="36" description="Length of the conduction path" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.0476"/>
    </ScalarVariable>
    <ScalarVariable name="friction.mode" valueReference="6" description="Mechanical friction model" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FrictionMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="friction.multiplier" valueReference="37" description="Multiplier C_fric of the CAFS friction correlation" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" start="1.829"/>
    </ScalarVariable>
    <ScalarVariable name="friction.volume" valueReference="7" description="Swept volume the friction pressure acts on" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FrictionVolume" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="friction.mechanical_efficiency" valueReference="38" description="Mechanical efficiency eta_m (friction.mode = efficiency)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="1" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="pump.gap_nusselt" valueReference="39" description="Nusselt number of the displacer-gap flow (8.23: laminar, parallel plates)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-3" max="1e3" start="8.23"/>
    </ScalarVariable>
    <ScalarVariable name="pump.mass_flow_factor" valueReference="40" description="Gap mass flow = factor x n V_gap p_a / (r T_m)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="exergy.reference" valueReference="8" description="Exergy reference (dead-state) temperature" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ExergyReference" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="exergy.reference_temperature" valueReference="41" description="Fixed exergy reference temperature T0 (exergy.reference = fixed)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" min="1" max="1000" start="290.0"/>
    </ScalarVariable>
    <ScalarVariable name="options.mean_pressure_definition" valueReference="9" description="Definition of the mean pressure that sets the gas mass" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="MeanPressureDefinition" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="options.regenerator_flow_mode" valueReference="10" description="Regenerator flow-loss evaluation" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="RegeneratorFlowMode" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="options.regenerator_loss_half" valueReference="0" description="Regenerator imperfection loss with the factor 1/2 (false: as the paper)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="options.finite_speed_mode" valueReference="11" description="Piston finite-speed loss evaluation" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FiniteSpeedMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="options.hysteresis_function" valueReference="12" description="Gas-spring hysteresis function F(Pe)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="HysteresisFunction" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="options.hysteresis_volume" valueReference="13" description="Gas-spring volume of the hysteresis loss" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="HysteresisVolume" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="options.hysteresis_hydraulic_diameter" valueReference="14" description="Hydraulic diameter of the hysteresis loss" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="HysteresisHydraulicDiameter" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="options.include_gap_volume" valueReference="1" description="Count the displacer gap volume (at the regenerator temperature) in the pressure" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="losses.regenerator_flow" label="regenerator flow friction" valueReference="2" description="Include the regenerator flow friction loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.cooler_flow" label="cooler flow friction" valueReference="3" description="Include the cooler flow friction loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.freezer_flow" label="freezer flow friction" valueReference="4" description="Include the freezer flow friction loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.passage_flow" label="passage flow friction" valueReference="5" description="Include the passage flow friction loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.finite_speed" label="piston finite speed" valueReference="6" description="Include the piston finite speed loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.hysteresis" label="gas-spring hysteresis" valueReference="7" description="Include the gas-spring hysteresis loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.mechanical_friction" label="mechanical friction" valueReference="8" description="Include the mechanical friction loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="WorkLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.regenerator_thermal" label="regenerator imperfection" valueReference="9" description="Include the regenerator imperfection loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="HeatLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.shuttle" label="displacer shuttle heat" valueReference="10" description="Include the displacer shuttle heat loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="HeatLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.pump" label="clearance (appendix-gap) pump heat" valueReference="11" description="Include the clearance (appendix-gap) pump heat loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="HeatLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="losses.conduction" label="solid conduction" valueReference="12" description="Include the solid conduction loss" causality="parameter" variability="fixed" initial="exact">
      <Boolean declaredType="HeatLossSwitch" start="true"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="15" description="Substeps per revolution of the internal crank-angle integration" causality="parameter" variability="fixed" initial="exact">
      <Integer min="4" max="1000000" start="360"/>
    </ScalarVariable>
    <ScalarVariable name="crank_angle_source" valueReference="16" description="Where the crank angle comes from: integrated from speed (default, for importers that drive only the speed) or the crank_angle input at each step start" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CrankAngleSource" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="pressure" valueReference="42" description="Uniform working-gas pressure p (eq. 4)" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_compression" valueReference="43" description="Compression-space pressure: p plus the flow pressure drops up to mid-regenerator" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_expansion" valueReference="44" description="Expansion-space pressure: p minus the flow pressure drops from mid-regenerator" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="volume_compression" valueReference="45" description="Compression-space volume V_c" causality="output" variability="continuous">
      <Real unit="m3" displayUnit="mm3"/>
    </ScalarVariable>
    <ScalarVariable name="volume_expansion" valueReference="46" description="Expansion-space volume V_e" causality="output" variability="continuous">
      <Real unit="m3" displayUnit="mm3"/>
    </ScalarVariable>
    <ScalarVariable name="mass_flow_regenerator" valueReference="47" description="Regenerator mass flow, positive towards the cold end" causality="output" variability="continuous">
      <Real unit="kg/s" displayUnit="mg/s"/>
    </ScalarVariable>
    <ScalarVariable name="heat_flow_expansion" valueReference="48" description="Heat absorbed by the expansion space, p dV_e/dt" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="heat_flow_compression" valueReference="49" description="Heat absorbed by the compression space, p dV_c/dt (negative: rejected)" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="shaft_torque" valueReference="50" description="Torque the drive applies to the shaft: gas torque against the buffer at the cycle-mean pressure plus the losses" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="mN.m"/>
    </ScalarVariable>
    <ScalarVariable name="loss.regenerator_flow" valueReference="51" description="Instantaneous regenerator flow friction loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.cooler_flow" valueReference="52" description="Instantaneous cooler flow friction loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.freezer_flow" valueReference="53" description="Instantaneous freezer flow friction loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.passage_flow" valueReference="54" description="Instantaneous passage flow friction loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.finite_speed" valueReference="55" description="Instantaneous piston finite speed loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.hysteresis" valueReference="56" description="Instantaneous gas-spring hysteresis loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.mechanical_friction" valueReference="57" description="Instantaneous mechanical friction loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.regenerator_thermal" valueReference="58" description="Instantaneous regenerator imperfection loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.shuttle" valueReference="59" description="Instantaneous displacer shuttle heat loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.pump" valueReference="60" description="Instantaneous clearance (appendix-gap) pump heat loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="loss.conduction" valueReference="61" description="Instantaneous solid conduction loss rate" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.input_power" valueReference="62" description="Shaft input power P_in over the last completed revolution (eq. 10)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.net_cooling_power" valueReference="63" description="Net cooling power Q_net over the last completed revolution (eq. 11)" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.indicated_power" valueReference="64" description="Indicated power over the last completed revolution (eq. 9)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.indicated_cooling_power" valueReference="65" description="Indicated cooling power over the last completed revolution (eq. 7)" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.heat_rejected" valueReference="66" description="Heat rejected at the hot end, P_in + Q_net, over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.mean_pressure" valueReference="67" description="Mean working-gas pressure over the last completed revolution" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.COP" valueReference="68" description="Coefficient of performance Q_net / P_in (0 unless P_in &gt; 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="cycle.carnot_fraction" valueReference="69" description="COP (T_h - T_c)/T_c: COP / Carnot COP where defined, 0 at T_c = T_h, negative for T_c &gt; T_h" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_efficiency" valueReference="70" description="Cooling exergy / input exergy (0 unless P_in &gt; 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.regenerator_flow" valueReference="71" description="Mean regenerator flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.cooler_flow" valueReference="72" description="Mean cooler flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.freezer_flow" valueReference="73" description="Mean freezer flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.passage_flow" valueReference="74" description="Mean passage flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.finite_speed" valueReference="75" description="Mean piston finite speed loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.hysteresis" valueReference="76" description="Mean gas-spring hysteresis loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.mechanical_friction" valueReference="77" description="Mean mechanical friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.regenerator_thermal" valueReference="78" description="Mean regenerator imperfection loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.shuttle" valueReference="79" description="Mean displacer shuttle heat loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.pump" valueReference="80" description="Mean clearance (appendix-gap) pump heat loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.loss.conduction" valueReference="81" description="Mean solid conduction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.regenerator_flow" valueReference="82" description="Exergy destroyed by the regenerator flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.cooler_flow" valueReference="83" description="Exergy destroyed by the cooler flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.freezer_flow" valueReference="84" description="Exergy destroyed by the freezer flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.passage_flow" valueReference="85" description="Exergy destroyed by the passage flow friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.finite_speed" valueReference="86" description="Exergy destroyed by the piston finite speed loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.hysteresis" valueReference="87" description="Exergy destroyed by the gas-spring hysteresis loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.mechanical_friction" valueReference="88" description="Exergy destroyed by the mechanical friction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.regenerator_thermal" valueReference="89" description="Exergy destroyed by the regenerator imperfection loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.shuttle" valueReference="90" description="Exergy destroyed by the displacer shuttle heat loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.pump" valueReference="91" description="Exergy destroyed by the clearance (appendix-gap) pump heat loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_loss.conduction" valueReference="92" description="Exergy destroyed by the solid conduction loss over the last completed revolution" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="energy.input" valueReference="93" description="Shaft work put in since the start: the integral of shaft_torque times the speed, at every step" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.net_cooling" valueReference="94" description="Net heat taken from the cold end since the start" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="revolutions" valueReference="95" description="Shaft revolutions since the start (negative turning backwards)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="gas_mass" valueReference="96" description="Working-gas mass m_t" causality="output" variability="continuous">
      <Real unit="kg" displayUnit="mg"/>
    </ScalarVariable>
    <ScalarVariable name="notice_status" valueReference="17" description="Status a call returns when it logs a notice (a range left, an ignored or jumping crank_angle, T_cold at or above T_hot, reversed rotation): ok (default) informs only; warning, discard or error escalate for strict users. Notices are logged once each, under their logNotice* category" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="NoticeStatus" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="time_resolution" valueReference="200" description="Crank-angle march (default) or the cycle-averaged (quasi-steady) model for long thermal simulations" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="TimeResolution" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="drive.model" valueReference="300" description="Electrical drive: none (default; the model stops at the shaft) or bldc, a brushless DC motor with its electronics" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="DriveModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="drive.torque_constant" valueReference="300" description="Motor torque constant k_t, equal to the back-EMF constant k_e in V s/rad" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="1e-6" max="100" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="drive.resistance" valueReference="301" description="Winding resistance R_20 at 293.15 K, as the DC side sees it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0" max="1000" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="drive.resistance_temperature_coefficient" valueReference="302" description="Temperature coefficient alpha of the winding resistance, R(T) = R_20 (1 + alpha (T - 293.15 K)); copper 0.00393" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/K" min="0" max="0.01" start="0.00393"/>
    </ScalarVariable>
    <ScalarVariable name="drive.winding_temperature" valueReference="303" description="Winding temperature; 0 (default): at T_hot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" min="0" max="1000" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="drive.core.hysteresis" valueReference="304" description="Core hysteresis coefficient k_h: loss power k_h |omega|, a constant torque opposing the motion" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="1000" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="drive.core.eddy" valueReference="305" description="Core eddy-current and windage coefficient k_ed: loss power k_ed omega^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s" min="0" max="1000" start="5e-7"/>
    </ScalarVariable>
    <ScalarVariable name="drive.electronics.standby" valueReference="306" description="Drive electronics standby loss a of a + b |i| + c i^2 (i: motor current)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W" min="0" max="1e6" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="drive.electronics.proportional" valueReference="307" description="Drive electronics loss per ampere b of a + b |i| + c i^2 (switching, diode drops)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W/A" min="0" max="1e4" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="drive.electronics.resistive" valueReference="308" description="Drive electronics resistive loss coefficient c of a + b |i| + c i^2 (on-resistance, shunts)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0" max="1000" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="drive.flywheel" valueReference="300" description="Large-flywheel limit: the motor current follows the revolution's mean torque instead of the shaft torque T(theta)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="drive.regeneration" valueReference="301" description="What the converter does with power the motor generates: returned to the bus (default) or dissipated in the electronics" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Regeneration" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="drive.bus_voltage" valueReference="309" description="Supply voltage of the bus the drive electronics draw from: the regulating modes clip the speed command to what it drives (back-EMF plus the winding's and the converter's drops at the revolution's peak current, control.limit = voltage); in speed mode a notice says when the speed input needs more" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.1" max="10000" start="28.0"/>
    </ScalarVariable>
    <ScalarVariable name="drive.current_limit" valueReference="310" description="The converter's current limit: the regulating modes clip the speed command so that the revolution's peak motor current stays within it where the speed can (control.limit = current); in speed mode a notice says when the speed input needs more" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" min="1e-3" max="10000" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="drive.winding.thermal_resistance" valueReference="311" description="Thermal resistance from the winding to T_hot; 0 (default): no winding node, the winding at drive.winding_temperature (or T_hot). Above 0 the winding is a node of heat capacity drive.winding.heat_capacity heated by the motor's losses, and its resistance follows its temperature" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K/W" min="0" max="1e4" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="drive.winding.heat_capacity" valueReference="312" description="Heat capacity of the winding node (the winding and the stator iron it heats); used when drive.winding.thermal_resistance is above 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="J/K" min="1e-3" max="1e7" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="drive.winding.temperature" valueReference="313" description="Temperature of the winding, which its resistance follows: drive.winding_temperature (or T_hot) without a winding node" causality="output" variability="continuous">
      <Real unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="drive.current" valueReference="320" description="Motor current i = (shaft_torque + core-loss torque) / k_t" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="drive.voltage" valueReference="321" description="Motor terminal voltage v = k_t omega + R i" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="drive.bus_power" valueReference="322" description="Power drawn from the bus: v i + drive.loss.electronics (negative: regenerated power returned)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="drive.loss.copper" valueReference="323" description="Instantaneous winding copper loss R i^2" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="drive.loss.core" valueReference="324" description="Instantaneous motor core and windage loss k_h |omega| + k_ed omega^2" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="drive.loss.electronics" valueReference="325" description="Instantaneous drive electronics loss a + b |i| + c i^2, plus regenerated power dissipated" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.bus_power" valueReference="326" description="Mean power drawn from the bus: input power + copper + core + electronics losses (0 with drive.model = none)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.COP_bus" valueReference="327" description="Net cooling / bus power (0 unless the bus power is &gt; 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="cycle.exergy_efficiency_bus" valueReference="328" description="Cooling exergy / bus power (0 unless the bus power is &gt; 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="cycle.heat_rejected_total" valueReference="329" description="Everything the warm side rejects: heat_rejected + motor heat + electronics heat = bus power + net cooling" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.motor_heat" valueReference="330" description="Heat dissipated in the motor: copper and core loss" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.electronics_heat" valueReference="331" description="Heat dissipated in the drive electronics" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.current_mean" valueReference="332" description="Mean motor current" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.current_rms" valueReference="333" description="RMS motor current sqrt(mean(i^2)); above the mean when the current follows the torque ripple" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.drive_loss.copper" valueReference="334" description="Mean winding copper loss R mean(i^2)" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.drive_loss.core" valueReference="335" description="Mean motor core and windage loss" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="cycle.drive_loss.electronics" valueReference="336" description="Mean drive electronics loss, with regenerated power dissipated" causality="output" variability="continuous">
      <Real unit="W" displayUnit="mW"/>
    </ScalarVariable>
    <ScalarVariable name="energy.bus" valueReference="337" description="Energy drawn from the bus since the start, the integral of drive.bus_power at every step (0 with drive.model = none)" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.motor_heat" valueReference="338" description="Heat the motor dissipated since the start, copper and core (0 with drive.model = none): for the motor's own heat sink" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.electronics_heat" valueReference="339" description="Heat the drive electronics dissipated since the start (0 with drive.model = none): for the electronics' own heat sink" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.heat_rejected" valueReference="353" description="Heat the cold head rejected at its warm end since the start, energy.input + energy.net_cooling (within a revolution it carries the gas spring's energy, which returns over the revolution): with energy.motor_heat and energy.electronics_heat every heat the cooler gives its sinks, energy.bus + energy.net_cooling in all" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="control.mode" valueReference="302" description="What sets the speed: speed (default, the speed input), cold_temperature (PI control of T_cold to T_setpoint) or bus_power (cycle.bus_power = bus_power_demand)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ControlMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="control.proportional_gain" valueReference="340" description="PI controller proportional gain K_p: speed per kelvin of T_cold above T_setpoint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s/K" min="0" max="1e6" start="150.0"/>
    </ScalarVariable>
    <ScalarVariable name="control.integral_gain" valueReference="341" description="PI controller integral gain K_i" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2/K" min="0" max="1e6" start="8.0"/>
    </ScalarVariable>
    <ScalarVariable name="control.speed_min" valueReference="342" description="Lowest speed the regulating modes command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="0" max="1000" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="control.speed_max" valueReference="343" description="Highest speed the regulating modes command (control.limit = speed_max when it binds)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="0" max="1000" start="450.0"/>
    </ScalarVariable>
    <ScalarVariable name="control.slew_rate" valueReference="344" description="Largest rate of change of the speed command in both regulating modes" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="1e-3" max="1e9" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="control.period" valueReference="345" description="Internal control period, the sample period of the thermal loop: the command (and the lumped cold head) is updated at startTime + k period, whatever the communication step; keep it below half of h_max = 2 C / (dQ/dT + K_p dQ/domega), about 9 s per J/K of cold mass for OMEGA at 80 K (shorten it for masses under 0.2 J/K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-4" max="100" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="control.sensor_time_constant" valueReference="346" description="Time constant of the cold-tip sensor's first-order filter, through which cold_temperature mode reads T_cold (continuous in time, before the control instants sample it: it removes the cycle's ripple without aliasing); 0: unfiltered" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1e4" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.model" valueReference="304" description="The cold head: input_temperature (default; T_cold is an input and the master holds the cold mass) or lumped (the FMU integrates the cold head's temperature from its enthalpy, with the heat_load input and the parasitic heat in and the cycle's net cooling out, on its own time grid of control.period; the T_cold input is then ignored)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ColdHeadModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.material" valueReference="305" description="Material of the lumped cold head, whose specific heat c(T) is the NIST cryogenic fit (4 to 300 K, extended continuously beyond)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Material" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.mass" valueReference="360" description="Mass of the lumped cold head's material" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="1000" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.extra_heat_capacity" valueReference="361" description="A constant heat capacity beside the material: the detector and its mount" causality="parameter" variability="fixed" initial="exact">
      <Real unit="J/K" min="0" max="1e7" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.conductance" valueReference="362" description="Parasitic conductance from the cold head to T_hot (supports, harness)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W/K" min="0" max="100" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.radiating_area" valueReference="363" description="Effective area radiating to T_hot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="100" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.emissivity" valueReference="364" description="Effective emissivity of the radiating area (a few multilayer-insulation layers: about 0.01 to 0.03)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.start_temperature" valueReference="365" description="Temperature of the lumped cold head at the start" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" min="1" max="1000" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="heat_load" valueReference="366" description="Heat the instrument puts into the lumped cold head (the detector's dissipation, a heater; negative: taken out); used with cold_head.model = lumped" causality="input" variability="continuous">
      <Real unit="W" min="-1e6" max="1e6" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="cold_head.temperature" valueReference="367" description="Temperature of the cold head: the lumped node's, from its energy; the T_cold input with input_temperature" causality="output" variability="continuous">
      <Real unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="energy.heat_load" valueReference="368" description="Heat the heat_load input put into the lumped cold head since the start (0 with input_temperature)" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.parasitic" valueReference="369" description="Parasitic heat (conduction and radiation from T_hot) into the lumped cold head since the start (0 with input_temperature): its energy changed by energy.heat_load + energy.parasitic - energy.net_cooling" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="T_setpoint" valueReference="350" description="Cold-tip set point of control.mode = cold_temperature" causality="input" variability="continuous">
      <Real unit="K" min="1" max="1000" start="80.0"/>
    </ScalarVariable>
    <ScalarVariable name="bus_power_demand" valueReference="351" description="Commanded bus power of control.mode = bus_power" causality="input" variability="continuous">
      <Real unit="W" min="0" max="1e6" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="speed_command" valueReference="352" description="Speed the shaft turns at: the speed input, or the speed the regulating mode commands" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="control.saturated" valueReference="301" description="True when a limit binds the speed command (control.limit names it): the load exceeds what the cooler lifts at full speed, the demand is out of reach, the command is ramping at the slew rate, or the supply cannot drive more" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="control.limit" valueReference="303" description="The limit that binds the speed command: none, speed_min, speed_max, slew, voltage or current (in speed mode: voltage or current when the speed input needs more than the supply gives)" causality="output" variability="discrete">
      <Enumeration declaredType="ControlLimit"/>
    </ScalarVariable>
    <ScalarVariable name="control.sensor_temperature" valueReference="354" description="The cold-tip temperature the controller reads: T_cold through the filter of control.sensor_time_constant (T_cold in speed and bus_power modes)" causality="output" variability="continuous">
      <Real unit="K"/>
    </ScalarVariable>
      <!-- FMI 3 only: a <Dimension> makes an array variable, which the FMI 2.0 description leaves
         out (FMI 2 has no arrays). The value references are FMI 3's, above every space the
         FMI 3 description moves the FMI 2 ones to. -->
    <ScalarVariable name="pv.crank_angle" valueReference="300000" description="Crank angles of the pV-loop arrays: theta_k = k 2 pi/360, k = 0..359, one revolution (independent of substeps)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
      <Dimension start="360"/>
    </ScalarVariable>
    <ScalarVariable name="pv.pressure" valueReference="300001" description="Uniform working-gas pressure p(theta_k) of the last completed revolution at the crank angles pv.crank_angle, each at the inputs in force as the shaft passed it (the revolution the cycle.* averages come from; before the first one completes, the steady revolution at the start inputs; in cycle_average mode, the steady revolution at the inputs in force); restored with the FMU state" causality="output" variability="continuous">
      <Real unit="Pa" displayUnit="bar"/>
      <Dimension start="360"/>
    </ScalarVariable>
    <ScalarVariable name="pv.compression_volume" valueReference="300002" description="Compression-space volume V_c(theta_k) of the last completed revolution at the crank angles pv.crank_angle, each at the inputs in force as the shaft passed it (the revolution the cycle.* averages come from; before the first one completes, the steady revolution at the start inputs; in cycle_average mode, the steady revolution at the inputs in force); restored with the FMU state" causality="output" variability="continuous">
      <Real unit="m3" displayUnit="mm3"/>
      <Dimension start="360"/>
    </ScalarVariable>
    <ScalarVariable name="pv.expansion_volume" valueReference="300003" description="Expansion-space volume V_e(theta_k) of the last completed revolution at the crank angles pv.crank_angle, each at the inputs in force as the shaft passed it (the revolution the cycle.* averages come from; before the first one completes, the steady revolution at the start inputs; in cycle_average mode, the steady revolution at the inputs in force); restored with the FMU state" causality="output" variability="continuous">
      <Real unit="m3" displayUnit="mm3"/>
      <Dimension start="360"/>
    </ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
