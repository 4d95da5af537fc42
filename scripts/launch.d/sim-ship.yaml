# sim-ship: the virtual VN-200 on a ship in waves (heave), the driver and the host estimator.
# Format and variables: see sim-drive.yaml.
vn-sim: ${VN_BIN}/tools/vn-sim --port ${VN_PORT} --scenario ship --speed ${VN_SPEED} --duration 86400 --lcm-url ${VN_LCM_URL}
vn-driver: ${VN_BIN}/driver/vn-driver --port ${VN_PORT} --prefix ${VN_PREFIX} --lcm-url ${VN_LCM_URL}
vn-estimator: ${VN_BIN}/estimator/vn-estimator --prefix ${VN_PREFIX} --lcm-url ${VN_LCM_URL} --data-dir ${VN_DATA_DIR}
