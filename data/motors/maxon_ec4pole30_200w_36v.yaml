# maxon EC-4pole 30, 200 W, 36 V winding, part 305014 (OTHER-SOURCES.md §1.1, grade A-: maxon catalogue lines as
# transcribed, with their line numbers, from a distributor copy of the March 2021 catalogue page).
name: maxon_ec4pole30_200w_36v
manufacturer: maxon motor
model: EC-4pole 30 Ø30 mm, brushless, 200 W, 36 V winding
part_number: "305014"
resistance_convention: phase_to_phase
sources:
  mzlumi:
    title: >-
      maxon catalogue, March 2021 edition, EC-4pole 30 200 W page, as transcribed with its line numbers in
      mzlumi/ankle-prosthesis-sea-design data/motors/maxon_ec4pole30_305014.yaml @ 1c186e02015156e46714a8b8a75503d01235b1e6
      (read from the distributor copy https://avi-solutions.com/upload/specs/maxon/EC-4pole_30_200W.pdf); quoted in
      data/catalogues/OTHER-SOURCES.md section 1.1
    url: https://www.maxongroup.com/medias/sys_master/root/9402694631454/Cataloge-Page-EN-295.pdf
values:
  nominal_voltage_v: {value: 36.0, published: "36 V", source: mzlumi, note: "line 1"}
  no_load_speed_rad_per_s: {value: 1748.8199, published: "16700 rpm", source: mzlumi, note: "line 2"}
  no_load_current_a: {value: 0.482, published: "482 mA", source: mzlumi, note: "line 3"}
  continuous_torque_nm: {value: 0.0952, published: "95.2 mNm", source: mzlumi, note: "line 5, max. continuous torque"}
  continuous_current_a: {value: 5.06, published: "5.06 A", source: mzlumi, note: "line 6, max. continuous current"}
  stall_current_a: {value: 171.0, published: "171 A", source: mzlumi, note: "line 8 (calculated, not a rating)"}
  terminal_resistance_ohm: {value: 0.21, published: "0.21 Ω", source: mzlumi, note: "line 10, phase to phase"}
  inductance_h: {value: 3.7e-05, published: "0.037 mH", source: mzlumi, note: "line 11, phase to phase"}
  torque_constant_nm_per_a: {value: 0.0206, published: "20.6 mNm/A", source: mzlumi, note: "line 12"}
  speed_constant_rad_per_s_per_v: {value: 48.69469, published: "465 rpm/V", source: mzlumi, note: "line 13"}
  rotor_inertia_kg_m2: {value: 3.33e-06, published: "33.3 gcm2", source: mzlumi, note: "line 16"}
  thermal_resistance_housing_ambient_k_per_w: {value: 7.4, published: "7.4 K/W", source: mzlumi, note: "line 17"}
  thermal_resistance_winding_housing_k_per_w: {value: 0.21, published: "0.21 K/W", source: mzlumi, note: "line 18, as printed (unusually low; the sibling windings have 0.209)"}
  thermal_time_constant_winding_s: {value: 2.11, published: "2.11 s", source: mzlumi, note: "line 19"}
  thermal_time_constant_motor_s: {value: 1180.0, published: "1180 s", source: mzlumi, note: "line 20"}
  max_winding_temperature_c: {value: 155.0, published: "155 °C", source: mzlumi, note: "line 22"}
  max_speed_rad_per_s: {value: 2617.9939, published: "25000 rpm", source: mzlumi, note: "line 23"}
  mass_kg: {value: 0.3, published: "300 g", source: mzlumi, note: "line 31"}
not_published:
  viscous_nm_s_per_rad: not published; derived from the no-load point
  peak_current_a: maxon rates no peak current (line 8 is the calculated stall current)
  mechanical_time_constant_s: line 15 not quoted in the source
  thermal_capacitance_winding_j_per_k: not published; derived from line 19 and line 18
  thermal_capacitance_housing_j_per_k: not published; derived from line 20 and line 17
