// The translation unit that builds the core test programs' precompiled header
// (tests/CMakeLists.txt, implab_core_test_pch); it has no code of its own.
