# Trollheim (Statkraft, Norway): the published model of a real 130 MW Francis unit validated
# against one hour of its operating records (1 s samples: a start, a loading ramp to full
# gate, 25 minutes at full load under the grid's frequency control, an unloading ramp, a
# stop and the water settling). No designed test: each test is a window of the hour, played
# back on the model (the recorded stroke drives the water and the turbine, or the recorded
# grid frequency drives the governor).
#
# The data are read from ../shared/real-plant/trollheim/ (see its README: where they come
# from, MPL-2.0); they are not copied into this repository.
#
# Every value not published is a guess, marked "(guess)". The published ones: 130 MW, 50 Hz,
# 375 rpm, nominal head 371 m and flow 37 m3/s, reservoir about 418.5 m and tail water about
# 24.9 m above sea level, the conduits and the surge tank (Vytvytskyi and Lie, Energies 2019,
# 12(12), 2303, and the OpenHPL Trollheim model).

campaign:
  title: Trollheim unit - the published model against an hour of operation
  plant: Trollheim hydropower plant (Statkraft)
  unit: The 130 MW Francis unit
  engineer: Model validation engineer
  start_date: 2027-01-11
  days: 1
  hours_per_day: 8

unit:
  rated_mva: 150                  # (guess) not published
  rated_turbine_power_mw: 130
  rated_net_head_m: 371           # published nominal head
  rated_flow_m3s: 37              # published nominal flow
  rated_efficiency_pu: 0.965      # 130 MW / (rho g 37 m3/s 371 m)
  rated_frequency_hz: 50
  gross_head_m: 393.6             # reservoir 418.5 m less tail water 24.9 m
  head_loss_at_rated_flow_m: 22.6 # gross less the nominal head at the nominal flow
  conduits:                       # Tw = 0.59 s by Equation 1 (penstock and tailrace)
    - {name: penstock (4.7 m), length_m: 363, area_m2: 17.35}
    - {name: penstock (3.3 m), length_m: 145, area_m2: 8.553}
    - {name: tailrace (6.3 m), length_m: 622, area_m2: 31.17}
  inertia_constant_s: 3.0         # (guess) on 150 MVA
  xq_pu: 0.7                      # (guess)
  ra_pu: 0.003                    # (guess)
  a12: 0.0
  ab22: 0.0
  stroke_closed_mm: 0             # the record gives the stroke in % of its largest reading
  stroke_open_mm: 100
  characteristics:
    polynomial:                   # (guess) the turbine's characteristic is not published:
      flow_vs_stroke: [1.0, 0.0]  # flow proportional to the opening
      power_vs_flow: [1.04, -0.04]  # a no-load flow of 4 %

governor:                         # (guess) the governor is not published
  kp: 2.0
  ki_per_s: 0.3
  kd_s: 0.0
  permanent_droop_pu: 0.06
  feedback: gate
  power_transducer_s: 0.1
  frequency_transducer_s: 0.1
  dead_band_pu: 0.0
  output_min_pu: 0.0
  output_max_pu: 1.0

servo:                            # (guess)
  valve_gain_per_s: 5.0
  valve_time_constant_s: 0.1
  opening_rate_pu_per_s: 0.1
  closing_rate_pu_per_s: 0.1
  position_min_pu: 0.0
  position_max_pu: 1.0

grid:
  reactance_pu: 0.3               # (guess)
  damping_pu: 10.0

extensions:
  surge_tank:                     # published: the headrace tunnel to a 3.4 m surge tank
    tunnel_length_m: 4496.5       # 81.5 m + 395 m + 4020 m of 6.3 m diameter
    tunnel_area_m2: 31.17
    tank_area_m2: 9.079
    tunnel_head_loss_m: 11.3      # (guess) half the loss in the tunnel (under surge_tank)

simulation:
  step_s: 0.01
  sample_rate_hz: 5

guesses:                          # every value marked "(guess)" above
  - unit.rated_mva
  - unit.inertia_constant_s
  - unit.xq_pu
  - unit.ra_pu
  - unit.characteristics
  - governor.kp
  - governor.ki_per_s
  - governor.permanent_droop_pu
  - governor.feedback
  - governor.frequency_transducer_s
  - servo.valve_gain_per_s
  - servo.valve_time_constant_s
  - servo.opening_rate_pu_per_s
  - servo.closing_rate_pu_per_s
  - grid.reactance_pu
  - extensions.surge_tank

validation:
  filter_hz: 0.2                  # below the records' 0.5 Hz Nyquist frequency
  signals:
    TU_pelec: {min_change: 6.5}   # records without a step: errors on 6.5 MW at least
    head: {min_change: 5.0}       #   on 5 m of head
    flow: {min_change: 1.85}      #   on 1.85 m3/s of flow

tests:
  - number: 1
    title: Loading ramp to full gate (the recorded stroke played back)
    mode: open_loop
    operating_point: {power_mw: 4}
    disturbance: {kind: playback, target: gate}
    start_s: 10
    duration_s: 300
    filter_cutoff_hz: 0.2
    anticipated:
      - text: The power follows the gate to full load, the unit's rated 130 MW or more.
        metric: max_value
        signal: TU_pelec
        min: 1.0
      - text: The net head falls with the flow as the conduits lose head (below 385 m).
        metric: min_value
        signal: head
        max: 1.038
    recording: &hour
      file: ../../../shared/real-plant/trollheim/trollheim_1h.csv
      time_channel: time_s
      window_start_s: 860
      averaging_s: 1.0
      channels:
        TU_pelec: {name: power_mw, unit: MW}
        gate: {name: gate_pct, unit: "%"}
        flow: {name: flow_m3s, unit: m3/s}
        head: {name: pressure_in_bar, minus: pressure_out_bar, unit: bar}
        freq_dev: {name: frequency_hz, unit: Hz}

  - number: 2
    title: Full load under the grid's frequency control (the recorded frequency played back)
    mode: open_loop
    operating_point: {power_mw: 130}
    disturbance: {kind: playback, target: frequency}
    start_s: 10
    duration_s: 1280
    filter_cutoff_hz: 0.2
    anticipated:
      - text: The unit stays near full load under the grid's frequency control (above 117 MW).
        metric: min_value
        signal: TU_pelec
        min: 0.9
    recording:
      <<: *hour
      window_start_s: 1150

  - number: 3
    title: Unloading ramp and stop, the water settling (the recorded stroke played back)
    mode: open_loop
    operating_point: {power_mw: 120}
    disturbance: {kind: playback, target: gate}
    start_s: 40
    duration_s: 1200
    filter_cutoff_hz: 0.2
    recording:
      <<: *hour
      window_start_s: 2400
