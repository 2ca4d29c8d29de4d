# maxon EC 90 flat, 260 W, 48 V, part 500267 (OTHER-SOURCES.md §1.3, grade B+: per-value maxon URL in the source,
# three independent copies agree: Oryntai/The-simulation, MGDB and ekrimsk/maxon_data).
name: maxon_ec90flat_260w_48v
manufacturer: maxon motor
model: EC 90 flat Ø90 mm, brushless, 260 W, 48 V
part_number: "500267"
resistance_convention: phase_to_phase
sources:
  maxon_500267:
    title: >-
      maxon product page EC 90 flat 260 W part 500267, with the maxon EC flat catalogue 2022, as cited value by value in
      Oryntai/The-simulation crates/sim-em/src/motor.rs @ b6f01c32c76db12edd977e65d3375e8ddb819ee6
      (maxon_ec90flat_260w_hd_csg25_50); quoted in data/catalogues/OTHER-SOURCES.md section 1.3
    url: https://www.maxongroup.com/maxon/view/product/motor/ecmotor/ecflat/ecflat90/500267
  mgdb:
    title: >-
      Motor-Gearbox Database, data/catalogues/mgdb/Maxon/maxon_motors.csv, row MM_500267 (mass)
    url: https://github.com/ekrimsk/MGDB/tree/215caccec6e05a58fdcdce14956d658853bf5128
values:
  nominal_voltage_v: {value: 48.0, published: "48 V", source: maxon_500267}
  no_load_speed_rad_per_s: {value: 205.2507, published: "1960 rpm", source: maxon_500267}
  no_load_current_a: {value: 0.278, published: "0.278 A", source: maxon_500267}
  continuous_torque_nm: {value: 0.964, published: "0.964 N·m", source: maxon_500267, note: "nominal torque"}
  continuous_current_a: {value: 4.06, published: "4.06 A", source: maxon_500267, note: "nominal current"}
  stall_current_a: {value: 56.9, published: "56.9 A", source: maxon_500267}
  terminal_resistance_ohm: {value: 0.844, published: "0.844 Ω", source: maxon_500267, note: "at 25 °C, phase to phase"}
  inductance_h: {value: 0.00107, published: "1.07 mH", source: maxon_500267}
  torque_constant_nm_per_a: {value: 0.231, published: "0.231 N·m/A", source: maxon_500267}
  speed_constant_rad_per_s_per_v: {value: 4.32493, published: "41.3 rpm/V", source: maxon_500267}
  mechanical_time_constant_s: {value: 0.00799, published: "7.99 ms", source: maxon_500267}
  rotor_inertia_kg_m2: {value: 0.000506, published: "5060 gcm2", source: maxon_500267}
  thermal_resistance_winding_housing_k_per_w: {value: 1.82, published: "1.82 K/W", source: maxon_500267}
  thermal_resistance_housing_ambient_k_per_w: {value: 1.78, published: "1.78 K/W", source: maxon_500267}
  thermal_time_constant_winding_s: {value: 54.3, published: "54.3 s", source: maxon_500267}
  thermal_time_constant_motor_s: {value: 265.0, published: "265 s", source: maxon_500267}
  max_winding_temperature_c: {value: 125.0, published: "125 °C", source: maxon_500267}
  mass_kg: {value: 0.98, published: "0.98 kg", source: mgdb, note: "MGDB mass column (OTHER-SOURCES.md gives 985 g from the product page)"}
not_published:
  viscous_nm_s_per_rad: not published; derived from the no-load point
  peak_current_a: maxon rates no peak current (the stall current is calculated)
  max_speed_rad_per_s: not in the quoted values
  thermal_capacitance_winding_j_per_k: not published; derived from the winding time constant and R_wh
  thermal_capacitance_housing_j_per_k: not published; derived from the motor time constant and R_ha
