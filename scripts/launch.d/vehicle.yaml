# vehicle: a real VN-200 on ${VN_PORT} (--port or $VN_PORT, e.g. /dev/ttyUSB0),
# the driver and the host estimator.  Format and variables: see sim-drive.yaml.
vn-driver: ${VN_BIN}/driver/vn-driver --port ${VN_PORT} --prefix ${VN_PREFIX} --lcm-url ${VN_LCM_URL}
vn-estimator: ${VN_BIN}/estimator/vn-estimator --prefix ${VN_PREFIX} --lcm-url ${VN_LCM_URL} --data-dir ${VN_DATA_DIR}
