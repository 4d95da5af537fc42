# The VN-200 protocol library: every source in vn/protocol is part of it.
file(GLOB VN_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/protocol/*.cc)
add_library(vn_protocol STATIC ${VN_PROTOCOL_SOURCES})
target_include_directories(vn_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Binary outputs are Eigen fixed-size vectors (binary_output.h).
target_link_libraries(vn_protocol PUBLIC Eigen3::Eigen)

# vn-driver's library: message building, clock offset, rate meters, serial session.
file(GLOB VN_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vn/driver/*.cc)
add_library(vn_driver STATIC ${VN_DRIVER_SOURCES})
target_link_libraries(vn_driver PUBLIC vn_protocol vn_lcmtypes)
