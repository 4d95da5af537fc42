# sim-drive: the virtual VN-200 driving a car, the driver and the host estimator.
# One process per line, "name: command".  The command is split on spaces (no
# shell quoting); ${VN_BIN} ${VN_PORT} ${VN_LCM_URL} ${VN_PREFIX} ${VN_SPEED}
# ${VN_DATA_DIR} are replaced by scripts/launch (see scripts/launch --help).
vn-sim: ${VN_BIN}/tools/vn-sim --port ${VN_PORT} --scenario drive --speed ${VN_SPEED} --duration 86400 --lcm-url ${VN_LCM_URL}
vn-driver: ${VN_BIN}/driver/vn-driver --port ${VN_PORT} --prefix ${VN_PREFIX} --lcm-url ${VN_LCM_URL}
vn-estimator: ${VN_BIN}/estimator/vn-estimator --prefix ${VN_PREFIX} --lcm-url ${VN_LCM_URL} --data-dir ${VN_DATA_DIR}
