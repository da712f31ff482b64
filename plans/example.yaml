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
    # Derivations (tests/plan/test_anticipated.py recomputes each from the plan's values):
    # - power feedback: in steady state R dP = -df, so dP = 0.005 / 0.05 = 0.10 pu;
    # - the PID jump: (kp + kd/Td) x 0.005 = (2 + 0.3/0.2) x 0.005 = 0.0175 pu at once, which
    #   the frequency transducer (Tf = 0.02 s) smooths: the step response of
    #   C(s)/(1 + Tf s) x 0.005 peaks at 0.0154 pu within the 0.1 s window;
    # - the gate's speed and the water hammer: the linearised unit at this point
    #   (campaign.model.linear, servo Kv = 8/s, Tv = 0.05 s, Tw = 1.50 s) gives a largest gate
    #   speed of 0.061 pu/s over 0.2 s (below the 0.10 pu/s opening limit) and an electric
    #   power first falling by 0.0295 pu.
    anticipated:
      - text: Power will increase 10 % in steady state (0.005 pu over the 5 % droop).
        metric: steady_state_change
        signal: TU_pelec
        expected: 0.10
        tolerance: 0.005
      - text: PID output immediate jump of (kp + kd/Td) x 0.005 pu, smoothed by the frequency transducer (0.0154 pu).
        metric: immediate_jump
        signal: pid_out
        expected: 0.0154
        tolerance: 0.0015
      - text: Fast gate opening (0.061 pu/s, within the 0.10 pu/s opening rate limit).
        metric: rate_of_change
        signal: gate
        expected: 0.061
        tolerance: 0.009
      - text: The power first falls against the gate opening (water hammer, 0.0295 pu).
        metric: water_hammer_depth
        signal: TU_pelec
        expected: -0.0295
        tolerance: 0.006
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
    # Derivations (tests/plan/test_anticipated.py):
    # - the PID against the frequency error at 0.05 Hz, in open loop with gate feedback:
    #   H = C F / (1 + R C S), C = kp + ki/s + kd s/(1 + Td s) = 2.006 - 1.179j,
    #   F = 1/(1 + 0.02 s), S = Kv/(s (1 + Tv s) + Kv) (the servo, Kv = 8/s, Tv = 0.05 s),
    #   R = 0.05: |H| = 2.116 pu/pu at -27.5 deg; the gate, H S: 2.116 at -29.8 deg;
    # - the resonance: the generator's natural frequency on the grid,
    #   fn = sqrt(Ks w0 / 2H) / 2 pi with Ks = 1/(xq + X) = 1/0.9 on 100 MVA (1.170 pu/rad on
    #   95 MW), w0 = 377 rad/s, 2H = 6.32 s on 95 MW: 1.33 Hz (damping 10 pu moves it < 1 %).
    anticipated:
      - text: PID output follows the frequency error with the gain of the PID's frequency response (2.116 pu/pu at 0.05 Hz).
        metric: sweep_gain
        signal: pid_out
        frequency_hz: 0.05
        expected: 2.116
        tolerance: 0.1
      - text: ... and its phase (-27.5 deg at 0.05 Hz).
        metric: sweep_phase_deg
        signal: pid_out
        frequency_hz: 0.05
        expected: -27.5
        tolerance: 3
      - text: The gate follows the PID output closely at first (2.116 pu/pu at 0.05 Hz) ...
        metric: sweep_gain
        signal: gate
        frequency_hz: 0.05
        expected: 2.116
        tolerance: 0.1
      - text: ... with the servomotor's small phase lag (-29.8 deg at 0.05 Hz).
        metric: sweep_phase_deg
        signal: gate
        frequency_hz: 0.05
        expected: -29.8
        tolerance: 3
      - text: Electric power follows the gate and shows a resonance near its natural frequency of oscillation (1.33 Hz).
        metric: resonance_hz
        signal: TU_pelec
        expected: 1.33
        tolerance: 0.1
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
    # Derivations: as Test #2's at 0.05 Hz (tests/plan/test_anticipated.py); the electric
    # power's phase from the linearised unit at this point (campaign.model.linear): -68.6 deg.
    anticipated:
      - text: PID output follows the frequency error with the PID's gain at 0.05 Hz (2.116 pu/pu) ...
        metric: sinus_gain
        signal: pid_out
        expected: 2.116
        tolerance: 0.1
      - text: ... and phase delay (-27.5 deg).
        metric: sinus_phase_deg
        signal: pid_out
        expected: -27.5
        tolerance: 3
      - text: The gate follows the PID output (2.116 pu/pu) ...
        metric: sinus_gain
        signal: gate
        expected: 2.116
        tolerance: 0.1
      - text: ... with the servomotor's phase lag (-29.8 deg), ...
        metric: sinus_phase_deg
        signal: gate
        expected: -29.8
        tolerance: 3
      - text: ... and the power lags further, the water hammer against the gate (-68.6 deg).
        metric: sinus_phase_deg
        signal: TU_pelec
        expected: -68.6
        tolerance: 5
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
    # Derivations (tests/plan/test_anticipated.py): in steady state the turbine meets the
    # load less its damping, P(G0 + dG) - P0 = L + D df (D = 1 pu), and the droop with gate
    # feedback sets df = -R dG (R = 0.05). On the model's characteristics at 61 m gross
    # head (Equation 10 with the head loss) the power rises 0.786 pu per pu of stroke here, so
    # df = -R L / (k + R D) = -0.00299 pu and the power changes by L + D df = 0.0470 pu.
    anticipated:
      - text: Simulated island frequency will decrease, at least to its final deviation (-0.00299 pu).
        metric: peak_deviation
        signal: freq_dev
        max: -0.00299
      - text: Power will increase up to the value determined by the 5 % step, less the load's damping (0.0470 pu).
        metric: steady_state_change
        signal: TU_pelec
        expected: 0.0470
        tolerance: 0.003
      - text: The system should be stable.
        metric: stable
        signal: freq_dev
        min: 1
      - text: Because of gate feedback, the final frequency deviation is the droop times the final gate change ...
        metric: droop_pu
        expected: 0.05
        tolerance: 0.0025
      - text: ... -0.00299 pu.
        metric: final_value
        signal: freq_dev
        expected: -0.00299
        tolerance: 0.0003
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
    # Derivations (tests/plan/test_anticipated.py): in steady state the turbine meets the
    # load less its damping, P(G0 + dG) - P0 = L + D df (D = 1 pu), and the droop with gate
    # feedback sets df = -R dG (R = 0.05). On the model's characteristics at 66 m gross
    # head (Equation 10 with the head loss) the power rises 1.18 pu per pu of stroke here, so
    # df = -R L / (k + R D) = -0.00203 pu and the power changes by L + D df = 0.0480 pu.
    # The PSS sees the speed dip at least that deep, passes it through its washout (10 s)
    # and lead-lag (gain 1 to 2): its output falls by at least Kpss x 0.00203 = 0.0122 pu.
    anticipated:
      - text: The simulated frequency will decrease, at least to its final deviation (-0.00203 pu).
        metric: peak_deviation
        signal: freq_dev
        max: -0.00203
      - text: The electric power is modulated by the PSS; its output moves by at least Kpss x the final frequency deviation (6 x 0.00203 = 0.0122 pu).
        metric: min_value
        signal: pss_dv
        max: -0.0122
      - text: The gate will open; power increases up to the value determined by the 5 % step, less the load's damping (0.0480 pu).
        metric: steady_state_change
        signal: TU_pelec
        expected: 0.0480
        tolerance: 0.003
      - text: The system should stabilize.
        metric: stable
        signal: freq_dev
        min: 1
      - text: The final frequency deviation is the droop times the final gate change ...
        metric: droop_pu
        expected: 0.05
        tolerance: 0.0025
      - text: ... -0.00203 pu.
        metric: final_value
        signal: freq_dev
        expected: -0.00203
        tolerance: 0.0003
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
    # Derivations (tests/plan/test_anticipated.py): in steady state the turbine meets the
    # load less its damping, P(G0 + dG) - P0 = L + D df (D = 1 pu), and the droop with gate
    # feedback sets df = -R dG (R = 0.05). On the model's characteristics at 66 m gross
    # head (Equation 10 with the head loss) the power rises 1.18 pu per pu of stroke here, so
    # df = -R L / (k + R D) = -0.00203 pu and the power changes by L + D df = 0.0480 pu.
    anticipated:
      - text: As test 5, without the PSS's voltage modulation; stable.
        metric: stable
        signal: freq_dev
        min: 1
      - text: The frequency dips at least to its final deviation (-0.00203 pu).
        metric: peak_deviation
        signal: freq_dev
        max: -0.00203
      - text: Power increases by the 5 % step less the load's damping (0.0480 pu).
        metric: steady_state_change
        signal: TU_pelec
        expected: 0.0480
        tolerance: 0.003
      - text: The final frequency deviation is the droop times the final gate change ...
        metric: droop_pu
        expected: 0.05
        tolerance: 0.0025
      - text: ... -0.00203 pu.
        metric: final_value
        signal: freq_dev
        expected: -0.00203
        tolerance: 0.0003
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
    # power feedback: dP = -df / R = -0.005 / 0.05 = -0.10 pu (tests/plan/test_anticipated.py)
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
    # power feedback: dP = -df / R = -0.001 / 0.05 = -0.02 pu
    anticipated:
      - text: Power will decrease 2 % in steady state.
        metric: steady_state_change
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
    # power feedback: dP = -df / R = 0.001 / 0.05 = 0.02 pu
    anticipated:
      - text: Power will increase 2 % in steady state.
        metric: steady_state_change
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
    # gate feedback: dG = -df / R = -(0.0005 pu/s x 10 s) / 0.05 = -0.10 pu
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
    # gate feedback: dG = -df / R = (0.0005 pu/s x 10 s) / 0.05 = 0.10 pu
    anticipated:
      - text: The gate opens by the droop's share of the -0.005 pu ramp (0.1 pu).
        metric: steady_state_change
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
    # The linearised turbine at this point (campaign.model.linear.turbine_tf, Tw = 1.50 s),
    # the generator on the grid and the bench's power filter, driven by the 0.01 pu/s ramp:
    # the electric power first falls by 0.0072 pu (tests/plan/test_anticipated.py).
    anticipated:
      - text: The power first dips (0.0072 pu), then follows the gate with a delay (water hammer).
        metric: water_hammer_depth
        signal: TU_pelec
        expected: -0.0072
        tolerance: 0.0015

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
    # gate feedback (the governor's): df = -R L / (k + R D) on the model's characteristics,
    # as Test #4 (tests/plan/test_anticipated.py)
    anticipated:
      - text: The final frequency deviation is the droop times the final gate change ...
        metric: droop_pu
        expected: 0.05
        tolerance: 0.0025
      - text: ... -0.000552 pu.
        metric: final_value
        signal: freq_dev
        expected: -0.000552
        tolerance: 0.0001

  - number: 15
    title: Load step -1 %, gate feedback
    day: 3
    mode: closed_loop
    operating_point: {power_mw: 81, gross_head_m: 61}
    disturbance: {kind: load_step, amplitude_pu: -0.01}
    start_s: 5
    duration_s: 120
    # gate feedback (the governor's): df = -R L / (k + R D) on the model's characteristics,
    # as Test #4 (tests/plan/test_anticipated.py)
    anticipated:
      - text: The final frequency deviation is the droop times the final gate change ...
        metric: droop_pu
        expected: 0.05
        tolerance: 0.0025
      - text: ... 0.000533 pu.
        metric: final_value
        signal: freq_dev
        expected: 0.000533
        tolerance: 0.0001

  - number: 16
    title: Load step -5 %, gate feedback
    day: 3
    mode: closed_loop
    operating_point: {power_mw: 81, gross_head_m: 61}
    disturbance: {kind: load_step, amplitude_pu: -0.05}
    start_s: 5
    duration_s: 120
    # gate feedback (the governor's): df = -R L / (k + R D) on the model's characteristics,
    # as Test #4 (tests/plan/test_anticipated.py)
    anticipated:
      - text: The final frequency deviation is the droop times the final gate change ...
        metric: droop_pu
        expected: 0.05
        tolerance: 0.0025
      - text: ... 0.00251 pu.
        metric: final_value
        signal: freq_dev
        expected: 0.00251
        tolerance: 0.000251
