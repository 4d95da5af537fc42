# vn-sim physical simulation: every key with its default (units in the comment).
# Headers in tools/vn/sim/ document each model; docs/vn-sim-physics.md explains them.
seed: 1                          # every random draw (route, waves, sensor errors) derives from it
scenario:
  name: drive                    # static | drive | flight | ship | calibration | replay
  latitude: 45.0                 # deg, WGS-84
  longitude: 7.5                 # deg
  height: 300.0                  # m above the ellipsoid
  decimal_year: 2026.0           # WMM2025 date, 2025.0-2030.0
  duration: 600                  # s
  start_temperature: 25          # degC; the sensor warms by warmup_rise with time constant warmup_time
  warmup_rise: 5                 # degC
  warmup_time: 600               # s
  substeps: 2                    # per 1.25 ms step, for the position and delta-v integrals
  static: {heading: 0, pitch: 0, roll: 0}                  # deg
  drive: {heading: 0, max_speed: 25, max_lateral_accel: 3.5, max_acceleration: 3.0,
          max_grade: 4, vibration_scale: 1}                # deg, m/s, m/s^2, m/s^2, deg, -
  flight: {heading: 0, cruise_speed: 60, climb_angle: 6, descent_angle: 3,
           max_bank: 30, cruise_height: 800}               # deg, m/s, deg, deg, deg, m
  ship: {significant_wave_height: 2.0, peak_period: 8.0, gamma: 3.3, speed: 3.0, heading: 0,
         roll_rms: 3.0, roll_period: 10.0, pitch_rms: 1.5, yaw_rms: 0.8}   # m, s, -, m/s, deg, deg, s, deg, deg
  calibration: {hold_time: 5, move_time: 3, tumble_time: 60, tumble_rate: 12}  # s, s, s, deg/s
  # replay: {imu: path/to/imu.txt, gnss: path/to/gnss.pos}   # i2Nav / KF-GINS text formats
imu:
  rate: 800                      # Hz
  reference_temperature: 25      # degC
  gyro:
    noise_density: 0.0035        # deg/s/sqrt(Hz): Allan deviation at 1 s
    bias_instability: 10         # deg/h: peak of the in-run bias's Allan deviation
    bias_correlation_time: 100   # s
    turn_on_bias_sigma: 0.02     # deg/s, drawn per seed
    scale_factor_sigma: 500      # ppm
    misalignment_sigma: 0.05     # deg
    temperature_sigma: 0.001     # deg/s/degC
    g_sensitivity_sigma: 0.005   # deg/s/g
    range: 2000                  # deg/s
    # turn_on_bias: [0, 0, 0]            # deg/s, instead of the draw
    # scale_misalignment: [1,0,0, 0,1,0, 0,0,1]   # I + S, row-major
    # g_sensitivity: [0,0,0, 0,0,0, 0,0,0]        # deg/s/g
  accel:
    noise_density: 0.14          # mg/sqrt(Hz)
    bias_instability: 0.04       # mg
    bias_correlation_time: 100   # s
    turn_on_bias_sigma: 1.0      # mg
    scale_factor_sigma: 500      # ppm
    misalignment_sigma: 0.05     # deg
    temperature_sigma: 0.01      # mg/degC
    range: 16                    # g
mag:
  noise: 0.0015                  # Gauss rms
  hard_iron: [0.02, -0.015, 0.01]                            # Gauss, B
  soft_iron: [1.03, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01]  # S; register 23 needs C = S^-1
baro:
  bias: 0.02                     # kPa
  noise: 0.003                   # kPa rms
  temperature_bias: 0            # degC
  temperature_noise: 0.05        # degC rms
gnss:
  rate: 5                        # Hz
  horizontal_sigma: 1.5          # m, Gauss-Markov N and E
  vertical_sigma: 2.5            # m
  position_correlation_time: 60  # s
  velocity_noise: 0.05           # m/s rms, white
  latency: 0.05                  # s
  fix_type: 3                    # 2 = 2D, 3 = 3D, 4 = SBAS
  num_sats: 12
  outages: []                    # e.g. ["120:30", "400:10"] = start:duration in s
  antenna_offset: [0, 0, 0]      # m, body frame (GNSS Antenna A Offset, register 57)
# The device INS outputs: "navigator" (vn::nav::Navigator on the device's own increments,
# magnetometer and GNSS fixes; the default) or "model" (truth plus modelled errors, onboard_nav.h).
onboard_filter: navigator
# Injected device faults (manual 3.7; `vn-sim --fault` adds to them): "hard:START" ($VNERR,01, restart
# 50 ms later), "watchdog:START" (silence, restart 50 ms later, then $VNERR,0A), "error-overflow:START"
# ($VNERR,FF), START in simulated seconds.  docs/manual-errata.md, "vn-sim device faults".
faults: []
