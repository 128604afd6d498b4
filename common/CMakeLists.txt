# What the solver and the harness share: the error module, the atomic file writer, the case schema.
add_library(sph_common STATIC sph_error.c sph_file.c sph_case.c)
target_include_directories(sph_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sph_common PUBLIC _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
target_link_libraries(sph_common PUBLIC PkgConfig::INIH PkgConfig::MATHEVAL m)
