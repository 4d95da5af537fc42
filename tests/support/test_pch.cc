// The precompiled header every test program reuses (tests/CMakeLists.txt):
// GoogleTest, GoogleMock and Eigen are most of each test's compile time.
