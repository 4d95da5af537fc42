# vn-estimator configuration (vn-estimator --config FILE).  Every key is
# optional; the values below are the defaults.  Unknown keys are refused.
navigator:                     # the INS filter's options, every one in estimator/vn/nav/navigator.h
  antenna_offset: [0, 0, 0]    #   m, body (register 57)
  gnss_loss_timeout: 45        #   s without fixes -> Loss of GNSS
  accel_misalignment_sigma: 0.03  # deg, 1 sigma: reported pitch/roll sigma only (the misalignment tilt no state can tell; 0: the filter's P alone)
  handover_blend_time: 2.0     #   s the attitude output blends in the new filter after an AHRS <-> INS hand-over (0: off)
  land_vehicle: false          #   a car: zero lateral/vertical body velocity as a pseudo-measurement (body axes = vehicle's)
  land_vehicle_lateral_sigma: 0.1   # m/s, side slip and the axle lever arm in turns
  land_vehicle_vertical_sigma: 0.03 # m/s, suspension at steady speed
  land_vehicle_pitch_per_accel: 1.0 # deg per m/s^2: the vertical sigma grows by speed x |forward accel| x this (squat, dive)
  land_vehicle_interval: 0.1        # s between constraint updates
  land_vehicle_without_gnss: true   # only while GNSS is out (false: always, also sharpens heading)
  land_vehicle_after_fix_gap: 0.5   # s without a fix before "GNSS is out"
  zero_velocity: false         #   detect rest from the IMU (its noise alone) and measure zero velocity
  zero_velocity_window: 0.5    #   s per detector window (two still windows in a row = at rest)
  zero_velocity_threshold: 1.3 #   x the detector statistic's at-rest value (raise it for an IMU an idling engine shakes)
  zero_velocity_sigma: 0.01    #   m/s
  zero_velocity_max_speed: 0.5 #   m/s: a faster INS is not at rest whatever the IMU reads
# heave:                       # register 116's parameters: see estimator/vn/nav/heave_filter.h
#   delay: 50                  #   s
heave_enabled: true            # run the heave filter, publish HEAVE
output_divisor: 1              # INS_STATE/HEAVE every Nth IMU sample (1-800; 1 = the IMU rate)
publish_invalid: true          # publish INS_STATE also while Not tracking (as the device does)
restart_backward_s: 0.5        # TimeStartup back by more = a restarted device: filters start over
navigator_reset_gap_s: 5.0     # an IMU gap longer than this restarts the navigator
heave_reset_gap_s: 0.5         # an IMU gap longer than this restarts the heave filter
gnss_max_latency_s: 2.0        # a GNSS latency above this is taken as unknown (not corrected)
gnss_time_window_s: 2.0        # a GNSS packet this far from the newest IMU time is from another time base
i2nav_gps_week: 0              # --imu/--gnss: the week written in the .nav file (KF-GINS writes 0)
i2nav_num_sats: 0              # --imu/--gnss: satellites reported with each .pos fix (0 = unknown)
