find_package(GTest REQUIRED)
include(GoogleTest)

# CPU unit tests: one binary, one ctest entry per gtest case.
file(GLOB OC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(oc_unit_tests ${OC_UNIT_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/common/backend_image_tests.cpp)
target_link_libraries(oc_unit_tests PRIVATE oc_viewer_core GTest::gtest GTest::gtest_main)
# The exact traversal oracle's rationals (Debian's libgmp-dev).
find_library(OC_GMPXX gmpxx REQUIRED)
find_library(OC_GMP gmp REQUIRED)
target_link_libraries(oc_unit_tests PRIVATE ${OC_GMPXX} ${OC_GMP})
target_compile_definitions(oc_unit_tests PRIVATE OC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                 OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
                                                 OC_BINARY_PATH="$<TARGET_FILE:octocloud>"
                                                 OC_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
target_include_directories(oc_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(oc_unit_tests SYSTEM PRIVATE ${OC_NANOVDB_INCLUDE})
oc_use_openvdb(oc_unit_tests)  # the volume tests write their bad files with OpenVDB's writer
add_dependencies(oc_unit_tests octocloud)
if(OC_SANITIZE MATCHES "thread")
  target_sources(oc_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/tbb_serial_for_tsan.cpp)
endif()
gtest_discover_tests(oc_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Linear images compared from the shell tests (relMSE of two .pfm / .exr files).
add_executable(oc_image_diff ${CMAKE_CURRENT_SOURCE_DIR}/tools/image_diff.cpp)
target_link_libraries(oc_image_diff PRIVATE oc_app)
target_include_directories(oc_image_diff PRIVATE ${PROJECT_SOURCE_DIR})

# Command-line behaviour (exit codes, messages) driven through the real binary.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh)
  add_test(NAME cli.bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh
           $<TARGET_FILE:octocloud> ${CMAKE_CURRENT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/assets)
endif()
# --turntable: frames written and equal to stills where they must be, bad input refused.
add_test(NAME cli.turntable COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/turntable_test.sh
         $<TARGET_FILE:octocloud> $<TARGET_FILE:oc_image_diff> ${PROJECT_SOURCE_DIR}/assets)
# The input and output layers (merge's part descriptions, long names, links, modes, signals).
add_test(NAME cli.reliability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reliability_test.sh
         $<TARGET_FILE:octocloud> ${PROJECT_SOURCE_DIR}/assets)
# The real ffmpeg's encode: skipped (exit 77, shown by ctest as skipped) where ffmpeg is not
# installed, since it is optional (scripts/commands.txt).
add_test(NAME cli.turntable_mp4 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/turntable_test.sh
         $<TARGET_FILE:octocloud> $<TARGET_FILE:oc_image_diff> ${PROJECT_SOURCE_DIR}/assets mp4)
set_tests_properties(cli.turntable_mp4 PROPERTIES SKIP_RETURN_CODE 77)
# Every external command the tests and scripts call is installed by scripts/setup.sh
# (scripts/packages.txt) or is optional and probed (scripts/commands.txt); and the checker
# itself finds what a tree with an unlisted, an unprobed optional and an uninstalled required
# command gets wrong (tests/data/external_commands/).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME setup.external_commands
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/external_commands.py ${PROJECT_SOURCE_DIR})
add_test(NAME setup.external_commands_finds_problems
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/external_commands.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/external_commands)
set_tests_properties(setup.external_commands_finds_problems PROPERTIES WILL_FAIL TRUE)
add_test(NAME setup.external_commands_names_problems
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/external_commands.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/external_commands)
set_tests_properties(setup.external_commands_names_problems PROPERTIES PASS_REGULAR_EXPRESSION
  "tests/probe.sh:4 calls 'frobnicate', which scripts/commands.txt does not list.*tests/probe.sh calls optional 'ffmpeg' without .command -v ffmpeg. first.*'wibble' is required but its package wibble-tools is not in scripts/packages.txt.*3 problems")
# A render split into tiles and sample ranges, run as independent jobs by GNU parallel and
# merged: the whole image again (bit for bit for tiles).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/split_merge_test.sh)
  add_test(NAME cli.split_merge COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/split_merge_test.sh
           $<TARGET_FILE:octocloud> ${PROJECT_SOURCE_DIR}/assets)
endif()

# The field tables' guard (base/field_table.h): a struct with a field its table lacks does not
# compile, and says which struct; the same probe without the extra field compiles.
add_test(NAME fields.guard_compiles
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/fields/field_guard_probe.cpp)
add_test(NAME fields.guard_stops_a_field_without_row
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -DOC_PROBE_NEW_FIELD
                 -I${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/fields/field_guard_probe.cpp)
set_tests_properties(fields.guard_stops_a_field_without_row PROPERTIES
  PASS_REGULAR_EXPRESSION "ProbeSettings: a field has no row")

# The README's render-flags and scene-keys tables are what the binary says (its --help and
# scene-keys, made from the field tables).
add_test(NAME docs.readme_tables
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/readme-tables.py
                 $<TARGET_FILE:octocloud> ${PROJECT_SOURCE_DIR}/README.md --check)

# The layer check (cmake/check_layers.cmake) on probe files, with the real layers' rules: an
# upward include is refused with a message naming it, includes that go down pass.
get_property(OC_OCTREE_ALLOWED GLOBAL PROPERTY OC_LAYER_ALLOWED_oc_octree)
get_property(OC_RENDER_ALLOWED GLOBAL PROPERTY OC_LAYER_ALLOWED_oc_render)
add_test(NAME layers.upward_include_fails
         COMMAND ${CMAKE_COMMAND} -DLAYER=octree "-DALLOWED=${OC_OCTREE_ALLOWED}"
                 "-DLAYERS=${OC_LAYER_FOLDERS}" -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/layers/upward_probe.h
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers.upward_include_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME layers.upward_include_named
         COMMAND ${CMAKE_COMMAND} -DLAYER=octree "-DALLOWED=${OC_OCTREE_ALLOWED}"
                 "-DLAYERS=${OC_LAYER_FOLDERS}" -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/layers/upward_probe.h
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers.upward_include_named PROPERTIES
  PASS_REGULAR_EXPRESSION "may include only octree, mesh, base; upward includes:.*upward_probe.h: #include .render/renderer.h. .layer render.")
add_test(NAME layers.downward_includes_pass
         COMMAND ${CMAKE_COMMAND} -DLAYER=render "-DALLOWED=${OC_RENDER_ALLOWED}"
                 "-DLAYERS=${OC_LAYER_FOLDERS}" -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/layers/downward_probe.h
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

include(${CMAKE_CURRENT_SOURCE_DIR}/gpu/gpu_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/gui/gui_tests.cmake OPTIONAL)
