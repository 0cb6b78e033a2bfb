// The translation unit that builds the tests' precompiled headers (tests/CMakeLists.txt,
// handeye_test_pch); it defines nothing.
