# maxon EC-4pole 22, 90 W, 24 V winding, part 323218 (OTHER-SOURCES.md §1.2, grade A: the maxon catalogue page
# itself, March 2021 edition p. 257, reproduced in sadegroo/seasize).
name: maxon_ec4pole22_90w_24v
manufacturer: maxon motor
model: EC-4pole 22 Ø22 mm, brushless, 90 W, 24 V winding
part_number: "323218"
resistance_convention: phase_to_phase
sources:
  maxon_257:
    title: >-
      maxon catalogue page 257, EC-4pole 22 Ø22 mm 90 W, March 2021 edition, as reproduced in sadegroo/seasize
      datasheets/EN-21-257.pdf @ db493744135eac44c4264e747babee043ecaa245 (text extracted with pdfminer;
      column 323218); quoted in data/catalogues/OTHER-SOURCES.md section 1.2
    url: https://github.com/sadegroo/seasize/blob/db493744135eac44c4264e747babee043ecaa245/datasheets/EN-21-257.pdf
values:
  nominal_voltage_v: {value: 24.0, published: "24 V", source: maxon_257, note: "line 1"}
  no_load_speed_rad_per_s: {value: 1706.932, published: "16300 rpm", source: maxon_257, note: "line 2"}
  continuous_torque_nm: {value: 0.0451, published: "45.1 mNm", source: maxon_257, note: "line 5, nominal torque"}
  continuous_current_a: {value: 3.34, published: "3.34 A", source: maxon_257, note: "line 6, nominal current"}
  stall_current_a: {value: 45.5, published: "45.5 A", source: maxon_257, note: "line 8"}
  terminal_resistance_ohm: {value: 0.527, published: "0.527 Ω", source: maxon_257, note: "line 10, phase to phase"}
  inductance_h: {value: 5.0299999999999996e-05, published: "0.0503 mH", source: maxon_257, note: "line 11, phase to phase"}
  torque_constant_nm_per_a: {value: 0.014, published: "14 mNm/A", source: maxon_257, note: "line 12"}
  speed_constant_rad_per_s_per_v: {value: 71.20943, published: "680 rpm/V", source: maxon_257, note: "line 13"}
  rotor_inertia_kg_m2: {value: 5.54e-07, published: "5.54 gcm2", source: maxon_257, note: "line 16"}
  thermal_resistance_housing_ambient_k_per_w: {value: 12.2, published: "12.2 K/W", source: maxon_257, note: "line 17"}
  thermal_resistance_winding_housing_k_per_w: {value: 1.19, published: "1.19 K/W", source: maxon_257, note: "line 18"}
  thermal_time_constant_winding_s: {value: 5.12, published: "5.12 s", source: maxon_257, note: "line 19"}
  thermal_time_constant_motor_s: {value: 482.0, published: "482 s", source: maxon_257, note: "line 20"}
  max_winding_temperature_c: {value: 155.0, published: "155 °C", source: maxon_257, note: "line 22"}
  max_speed_rad_per_s: {value: 2617.9939, published: "25000 rpm", source: maxon_257, note: "line 23"}
  mass_kg: {value: 0.125, published: "125 g", source: maxon_257, note: "line 31"}
not_published:
  no_load_current_a: line 3 not in the extracted columns of OTHER-SOURCES.md
  viscous_nm_s_per_rad: not published; the no-load current (line 3) is not in the extracted columns
  peak_current_a: maxon rates no peak current (line 8 is the stall current)
  mechanical_time_constant_s: line 15 not in the extracted columns of OTHER-SOURCES.md
  thermal_capacitance_winding_j_per_k: not published; derived from lines 19 and 18
  thermal_capacitance_housing_j_per_k: not published; derived from lines 20 and 17
