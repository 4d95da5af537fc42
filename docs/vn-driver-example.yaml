# vn-driver configuration (vn-driver --config FILE).  Every key is optional;
# the values below are the defaults, except port, which has none.  Unknown
# keys are refused.  Flags (--port, --baud, --prefix) override the file.
port: /dev/ttyUSB0
baud: 921600              # link rate the driver switches the device to; the outputs below need 921600
prefix: VN200             # channels VN200_STATUS, VN200_REG_REQ, VN200_REG_REPLY, ...
device_port: 1            # the VN-200 serial port this host is wired to (AsyncMode of 75-77)
response_timeout_ms: 300  # per attempt
retries: 2                # further attempts after a timeout
stall_timeout_ms: 2000    # no intact message this long: start over (autobaud, configure)
max_backoff_ms: 5000      # reconnect back-off cap (doubles from 250 ms)
outputs:                  # Binary Output Registers 75, 76, 77 in this order; rate = 800 Hz / N
  - name: imu
    rate_hz: 400
    fields: [Time.TimeStartup, Time.TimeGps, Time.TimeStatus, Imu.ImuStatus, Imu.UncompMag, Imu.UncompAccel,
             Imu.UncompGyro, Imu.Temp, Imu.Pres, Imu.DeltaTheta, Imu.DeltaVel, Imu.Mag, Imu.Accel, Imu.AngularRate]
  - name: gnss
    rate_hz: 5
    fields: [Time.TimeStartup, Gnss.Utc, Gnss.Tow, Gnss.Week, Gnss.NumSats, Gnss.Fix, Gnss.PosLla, Gnss.PosEcef,
             Gnss.VelNed, Gnss.VelEcef, Gnss.PosU, Gnss.VelU, Gnss.TimeU, Gnss.Dop]
  - name: ins
    rate_hz: 50
    fields: [Time.TimeStartup, Time.TimeGps, Attitude.YawPitchRoll, Attitude.Quaternion, Attitude.YprU,
             Ins.InsStatus, Ins.PosLla, Ins.PosEcef, Ins.VelBody, Ins.VelNed, Ins.PosU, Ins.VelU]
