# The methodology's example unit (Langevin, "Methodology for tests in hydroelectric power
# plant using RT-LAB BERTA test bench", 2014): 60 m, 170 m3/s, 95 %, 95 MW, 100 MVA and the
# characteristics of Equations 8-10, with Tests #1-#6 at the operating points the methodology
# gives, then the further open-loop steps, ramps and closed-loop load steps it asks for.
#
# Values the methodology's text lost are chosen to be plausible and marked "(chosen)":
# conduits, gross head and head loss, inertia, reactances, stroke calibration, PID gains,
# servomotor, PSS (Table 2) and some amplitudes.
#
# Per unit: powers, droop and load steps on the rated turbine power (95 MW); frequency on
# 60 Hz; head on 60 m; flow on 170 m3/s; stroke on the 0 %/100 % calibration.

campaign:
  title: Speed governor and turbine model validation tests
  plant: Example hydroelectric plant
  unit: Unit 1
  engineer: Commissioning engineer
  start_date: 2027-03-08
  days: 3
  hours_per_day: 8
  revision: A

unit:
  rated_mva: 100
  rated_turbine_power_mw: 95
  rated_net_head_m: 60
  rated_flow_m3s: 170
  rated_efficiency_pu: 0.95
  rated_frequency_hz: 60
  gross_head_m: 61.0              # (chosen)
  head_loss_at_rated_flow_m: 2.0  # (chosen)
  conduits:                       # (chosen) Tw = 1.50 s by Equation 1
    - {name: intake, length_m: 30, area_m2: 60}
    - {name: penstock, length_m: 180, area_m2: 38.5}
  inertia_constant_s: 3.0         # (chosen) on 100 MVA
  xq_pu: 0.65                     # (chosen) on 100 MVA
  ra_pu: 0.003                    # (chosen) on 100 MVA
  a12: 0.0                        # not known before the tests
  ab22: 0.0
  stroke_closed_mm: 12.0          # (chosen) calibration of the gate servomotor
  stroke_open_mm: 512.0
  characteristics:
    polynomial:                   # Equations 8-10, per unit, highest power first
      flow_vs_stroke: [0.0069, -0.5890, 1.8507, -0.2686]
      power_vs_flow: [-1.0311, 1.5282, 0.5692, -0.0662]
      power_vs_stroke: [-1.3534, 1.5013, 1.1345, -0.2927]

governor:                         # (chosen) a PID tuned for Tw = 1.5 s, 2H = 6.3 s
  kp: 2.0
  ki_per_s: 0.4
  kd_s: 0.3
  derivative_filter_s: 0.2
  permanent_droop_pu: 0.05
  feedback: gate
  power_transducer_s: 0.1
  frequency_transducer_s: 0.02
  dead_band_pu: 0.0
  output_min_pu: 0.0
  output_max_pu: 1.0

servo:                            # (chosen)
  valve_gain_per_s: 8.0
  valve_time_constant_s: 0.05
  opening_rate_pu_per_s: 0.10
  closing_rate_pu_per_s: 0.125
  position_min_pu: 0.0
  position_max_pu: 1.0

island:
  load_damping_pu: 1.0
  dpm_dw_pu: 0.0
  freq_dev_min_pu: -0.05
  freq_dev_max_pu: 0.05

grid:
  reactance_pu: 0.25
  damping_pu: 10.0

pss:                              # Table 2 (values chosen): low band of a multi-band PSS
  bands:
    - name: low
      washout_s: 10.0
      gain_pu: 6.0
      lead_lags:
        - {lead_s: 1.0, lag_s: 0.5}
  output_limit_pu: 0.1
  exciter_gain_pu: 200
  voltage_transducer_s: 0.02
  load_voltage_coefficient_np: 1.5

simulation:
  step_s: 0.001
  sample_rate_hz: 100

steady_state:
  strokes_pct: [20, 30, 40, 50, 60, 70, 80, 90, 100]

tests:
  - number: 1
    title: Negative frequency step, power feedback
    day: 1
    mode: open_loop
    feedback: power
    operating_point: {power_mw: 75, stroke_pct: 73}
    disturbance: {kind: frequency_step, amplitude_pu: -0.005}
    start_s: 10
    duration_s: 300
    anticipated:
      - text: Power will increase 10 % in steady state.
        metric: steady_state_change
        signal: TU_pelec
        expected: 0.10
        tolerance: 0.005
      - text: PID output immediate jump of about (kp + kd/Td) x 0.005 pu, smoothed by the frequency transducer (0.016 pu).
        metric: immediate_jump
        signal: pid_out
        expected: 0.016
        tolerance: 0.002
      - text: Fast gate opening.
      - text: The power first falls against the gate opening (water hammer).
        metric: water_hammer_depth
        signal: TU_pelec
        max: 0.0
    recording:
      file: bench/test1.csv
      time_channel: Time
      channels: &open_loop_channels
        freq_dev: {name: Delta_F_inj, unit: Hz}
        pid_out: {name: PID_out, unit: "%"}
        gate: {name: Gate_stroke, unit: mm}
        TU_pelec: {name: TU_pelec, unit: MW}
        TU_pmec: {name: TU_pmec, unit: MW}

  - number: 2
    title: Frequency sweep 0.01-5 Hz, gate feedback
    day: 2
    mode: open_loop
    feedback: gate
    operating_point: {power_mw: 85, stroke_pct: 83}
    disturbance: {kind: frequency_sweep, start_hz: 0.01, end_hz: 5.0, crest_pu: 0.005, sweep_duration_s: 600}
    start_s: 10
    duration_s: 620
    anticipated:
      - text: PID output follows the frequency error with the gain and phase of the PID's frequency response.
      - text: The gate follows the PID output closely at first, then with reduced gain, phase lag and possible distortion.
      - text: Electric power follows the gate and shows a resonance near its natural frequency of oscillation.
        metric: resonance_hz
        signal: TU_pelec
        min: 0.5
        max: 2.5
    recording:
      file: bench/test2.csv
      time_channel: Time
      channels: *open_loop_channels

  - number: 3
    title: 0.05 Hz frequency sinus, gate feedback
    day: 2
    mode: open_loop
    feedback: gate
    operating_point: {power_mw: 85, stroke_pct: 83}
    disturbance: {kind: sinus, frequency_hz: 0.05, crest_pu: 0.005}
    start_s: 10
    duration_s: 210
    anticipated:
      - text: PID output follows the frequency error with the PID's gain and phase delay at 0.05 Hz.
        metric: sinus_gain
        signal: pid_out
        min: 0.0
      - text: Gate and power follow with a phase lag; the power shows the water hammer.
    recording:
      file: bench/test3.csv
      time_channel: Time
      channels: *open_loop_channels

  - number: 4
    title: Load step +5 %, gate feedback
    day: 3
    mode: closed_loop
    feedback: gate
    operating_point: {power_mw: 81, stroke_pct: 79, gross_head_m: 61}
    disturbance: {kind: load_step, amplitude_pu: 0.05}
    start_s: 5
    duration_s: 120
    anticipated:
      - text: Simulated island frequency will decrease.
        metric: min_value
        signal: freq_dev
        max: 0.0
      - text: Power will increase up to the value determined by the 5 % step.
        metric: steady_state_change
        signal: TU_pelec
        expected: 0.05
        tolerance: 0.005
      - text: The system should be stable.
        metric: stable
        signal: freq_dev
        min: 1
      - text: Because of gate feedback, the final frequency deviation is the droop times the final gate change.
    recording:
      file: bench/test4.cfg
      channels: &closed_loop_channels
        freq_dev: {name: Sim_freq_dev, unit: Hz}
        pid_out: {name: PID_out, unit: "%"}
        gate: {name: Gate_stroke, unit: mm}
        TU_pelec: {name: TU_pelec, unit: MW}
        TU_pmec: {name: TU_pmec, unit: MW}
        Sim_pmec: {name: Sim_pmec, unit: MW}
        Sim_pelec: {name: Sim_pelec, unit: MW}

  - number: 5
    title: Load step +5 % with PSS emulation (low band)
    day: 3
    mode: closed_loop
    feedback: gate
    pss: true
    operating_point: {power_mw: 81, stroke_pct: 76, gross_head_m: 66}
    disturbance: {kind: load_step, amplitude_pu: 0.05}
    start_s: 5
    duration_s: 120
    anticipated:
      - text: The simulated frequency will decrease; the electric power is modulated by the PSS.
      - text: The gate will open; power increases up to the value determined by the 5 % step.
      - text: The system should stabilize.
        metric: stable
        signal: freq_dev
        min: 1
    recording:
      file: bench/test5.csv
      time_channel: Time
      channels:
        <<: *closed_loop_channels
        pss_dv: {name: PSS_dV, unit: pu}

  - number: 6
    title: Load step +5 % without PSS emulation
    day: 3
    mode: closed_loop
    feedback: gate
    operating_point: {power_mw: 81, stroke_pct: 76, gross_head_m: 66}
    disturbance: {kind: load_step, amplitude_pu: 0.05}
    start_s: 5
    duration_s: 120
    anticipated:
      - text: As test 5, without the PSS's voltage modulation.
        metric: stable
        signal: freq_dev
        min: 1
    recording:
      file: bench/test6.csv
      time_channel: Time
      channels: *closed_loop_channels

  - number: 7
    title: Positive frequency step +0.005 pu, power feedback
    day: 1
    mode: open_loop
    feedback: power
    operating_point: {power_mw: 75, stroke_pct: 73}
    disturbance: {kind: frequency_step, amplitude_pu: 0.005}
    duration_s: 300
    anticipated:
      - text: Power will decrease 10 % in steady state.
        metric: steady_state_change
        signal: TU_pelec
        expected: -0.10
        tolerance: 0.005

  - number: 8
    title: Positive frequency step +0.001 pu, power feedback
    day: 1
    mode: open_loop
    feedback: power
    operating_point: {power_mw: 75, stroke_pct: 73}
    disturbance: {kind: frequency_step, amplitude_pu: 0.001}
    duration_s: 300
    anticipated:
      - metric: steady_state_change
        signal: TU_pelec
        expected: -0.02
        tolerance: 0.002

  - number: 9
    title: Negative frequency step -0.001 pu, power feedback
    day: 1
    mode: open_loop
    feedback: power
    operating_point: {power_mw: 75, stroke_pct: 73}
    disturbance: {kind: frequency_step, amplitude_pu: -0.001}
    duration_s: 300
    anticipated:
      - metric: steady_state_change
        signal: TU_pelec
        expected: 0.02
        tolerance: 0.002

  - number: 10
    title: Positive frequency ramp, gate feedback
    day: 1
    mode: open_loop
    feedback: gate
    operating_point: {power_mw: 75}
    disturbance: {kind: frequency_ramp, rate_pu_per_s: 0.0005, ramp_duration_s: 10}
    duration_s: 300
    anticipated:
      - text: The gate closes by the droop's share of the 0.005 pu ramp (0.1 pu).
        metric: steady_state_change
        signal: gate
        expected: -0.10
        tolerance: 0.005

  - number: 11
    title: Negative frequency ramp, gate feedback
    day: 1
    mode: open_loop
    feedback: gate
    operating_point: {power_mw: 75}
    disturbance: {kind: frequency_ramp, rate_pu_per_s: -0.0005, ramp_duration_s: 10}
    duration_s: 300
    anticipated:
      - metric: steady_state_change
        signal: gate
        expected: 0.10
        tolerance: 0.005

  - number: 12
    title: Opening gate-control ramp (delay between gate and power)
    day: 1
    mode: open_loop
    operating_point: {power_mw: 75}
    disturbance: {kind: gate_ramp, rate_pu_per_s: 0.01, ramp_duration_s: 5}
    duration_s: 60
    anticipated:
      - text: The power first dips, then follows the gate with a delay (water hammer).
        metric: water_hammer_depth
        signal: TU_pelec
        max: 0.0

  - number: 13
    title: Closing gate-control ramp
    day: 1
    mode: open_loop
    operating_point: {power_mw: 75}
    disturbance: {kind: gate_ramp, rate_pu_per_s: -0.01, ramp_duration_s: 5}
    duration_s: 60

  - number: 14
    title: Load step +1 %, gate feedback
    day: 3
    mode: closed_loop
    operating_point: {power_mw: 81, gross_head_m: 61}
    disturbance: {kind: load_step, amplitude_pu: 0.01}
    start_s: 5
    duration_s: 120

  - number: 15
    title: Load step -1 %, gate feedback
    day: 3
    mode: closed_loop
    operating_point: {power_mw: 81, gross_head_m: 61}
    disturbance: {kind: load_step, amplitude_pu: -0.01}
    start_s: 5
    duration_s: 120

  - number: 16
    title: Load step -5 %, gate feedback
    day: 3
    mode: closed_loop
    operating_point: {power_mw: 81, gross_head_m: 61}
    disturbance: {kind: load_step, amplitude_pu: -0.05}
    start_s: 5
    duration_s: 120
