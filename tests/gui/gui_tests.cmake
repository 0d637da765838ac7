# Viewer tests. Included from tests/CMakeLists.txt; only where the viewer is built.
#  gui.logic.*   the viewer's GL-free logic (gtest against oc_viewer_core, no GLFW, ImGui or glad:
#                built and run also where the viewer is not)
#  gui.viewer.*  the real window under Xvfb (Mesa llvmpipe), driven by xdotool as a person would:
#                needs xvfb-run, xdotool and python3 (the PNG checks, tests/gui/png_tool.py)
add_executable(oc_viewer_tests ${CMAKE_CURRENT_LIST_DIR}/viewer_logic_test.cpp
                               ${CMAKE_CURRENT_LIST_DIR}/viewer_layout_test.cpp)
target_link_libraries(oc_viewer_tests PRIVATE oc_viewer_core GTest::gtest GTest::gtest_main)
# tests/unit/test_helpers.h (the shared test meshes) names the bundled assets' folder.
target_compile_definitions(oc_viewer_tests PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
if(OC_SANITIZE MATCHES "thread")
  target_sources(oc_viewer_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../sanitizers/tbb_serial_for_tsan.cpp)
endif()
gtest_discover_tests(oc_viewer_tests TEST_PREFIX "gui.logic." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(NOT TARGET oc_viewer)
  return()
endif()

find_program(OC_XVFB_RUN xvfb-run)
# The wireframe's split path against the former instanced lines, pixel by pixel (under Xvfb).
add_executable(oc_wireframe_paths_test ${CMAKE_CURRENT_LIST_DIR}/wireframe_paths_test.cpp)
target_link_libraries(oc_wireframe_paths_test PRIVATE oc_viewer)
target_compile_definitions(oc_wireframe_paths_test PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
if(OC_XVFB_RUN)
  add_test(NAME gui.viewer.wireframe_paths
           COMMAND ${OC_XVFB_RUN} -a -s "-screen 0 1280x800x24"
                   $<TARGET_FILE:oc_wireframe_paths_test>)
  set_tests_properties(gui.viewer.wireframe_paths PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
endif()
find_program(OC_XDOTOOL xdotool)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT OC_XVFB_RUN OR NOT OC_XDOTOOL OR NOT Python3_Interpreter_FOUND)
  # Required tools (scripts/packages.txt): their absence fails loudly instead of dropping tests.
  message(STATUS "octocloud: GUI window tests cannot run (xvfb-run: ${OC_XVFB_RUN}, xdotool: ${OC_XDOTOOL}, "
                 "python3: ${Python3_EXECUTABLE})")
  add_test(NAME gui.viewer.tools
           COMMAND ${CMAKE_COMMAND} -E echo "the viewer's window tests need xvfb-run, xdotool and python3"
                   " (xvfb-run: ${OC_XVFB_RUN}, xdotool: ${OC_XDOTOOL}, python3: ${Python3_EXECUTABLE});"
                   " scripts/setup.sh installs them")
  set_tests_properties(gui.viewer.tools PROPERTIES WILL_FAIL TRUE)
  return()
endif()
foreach(part frames interactive layout taps fixmodel confirm undo wait turntable escape interrupt change errors)
  add_test(NAME gui.viewer.${part}
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/viewer_test.sh ${part} $<TARGET_FILE:octocloud>
                   ${Python3_EXECUTABLE})
  # One Xvfb and a CPU path tracer each: never two at once on a small machine.
  set_tests_properties(gui.viewer.${part} PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
endforeach()
# The hand-off (tests/gui/handoff_test.sh): Save scene then `render --scene` gives the viewer's
# image, the EXR beside each screenshot, errors over the image and on stderr, folders made.
add_test(NAME gui.viewer.handoff
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/handoff_test.sh $<TARGET_FILE:octocloud>
                 $<TARGET_FILE:oc_image_diff> ${Python3_EXECUTABLE})
set_tests_properties(gui.viewer.handoff PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
