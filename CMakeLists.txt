cmake_minimum_required(VERSION 3.24)
project(octocloud VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(OC_WITH_CUDA "Build the CUDA backend when nvcc is found" ON)
option(OC_WITH_VIEWER "Build the GLFW viewer when GLFW, ImGui and glad are found" ON)
option(OC_WITH_TESTS "Build the test suite" ON)
option(OC_WITH_BENCH "Build the benchmarks" ON)
option(OC_WITH_FUZZ "Build the libFuzzer targets (clang; tests/fuzz)" OFF)
# Sanitizer builds (scripts/sanitize.sh): "address,undefined" or "thread", on every target.
set(OC_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), empty for none")
if(OC_SANITIZE)
  add_compile_options(-fsanitize=${OC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  if(OC_SANITIZE MATCHES "undefined")  # what third-party headers do that is not ours to fix
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/tests/sanitizers/ubsan-ignorelist.txt)
  endif()
  add_link_options(-fsanitize=${OC_SANITIZE})
  if(OC_WITH_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()
# 64 registers a thread measured 27% faster than the compiler's 110 (occupancy; BENCHMARKS.md).
set(OC_CUDA_MAXRREG "64" CACHE STRING "Register cap per thread for the CUDA kernels (empty: the compiler's choice)")
# Off: device code rounds every multiply and add as the host does, so the CPU reference and the
# GPU agree to the bit; measured no slower (BENCHMARKS.md).
option(OC_CUDA_FMAD "Let nvcc contract multiply-adds into FMA in device code" OFF)

# ---- dependencies (Debian packages) ---------------------------------------------------------
find_package(PkgConfig REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Optional: OpenEXR for .exr output (Debian libopenexr-dev); without it .exr is refused clearly.
find_package(OpenEXR CONFIG QUIET)

# Host code must round like the device code (no contraction into FMA) so that the CPU reference
# and the CUDA backend compute bit-identical rays and traversals.
set(OC_HOST_FLAGS -ffp-contract=off -Wall -Wextra)
include(cmake/HostArch.cmake)

# ---- CUDA -----------------------------------------------------------------------------------
set(OC_HAVE_CUDA OFF)
if(OC_WITH_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      # sm_90 machine code for Hopper, plus compute_90 PTX that newer cards JIT-compile.
      set(CMAKE_CUDA_ARCHITECTURES "90-real;90-virtual")
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(OC_HAVE_CUDA ON)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    message(STATUS "octocloud: CUDA backend ON (${CMAKE_CUDA_COMPILER}, archs ${CMAKE_CUDA_ARCHITECTURES})")
  else()
    message(STATUS "octocloud: nvcc not found, CPU backend only")
  endif()
endif()

# ---- layers: one library per folder (cmake/Layers.cmake checks that includes only go down) ---
set(OC_LAYER_FOLDERS base mesh octree octree/cuda render render/cuda app app/viewer_core app/viewer app/main tests bench)
include(cmake/Layers.cmake)

# Host/device base: macros, vectors, rays, exact arithmetic, checks, random numbers (headers).
oc_layer(oc_base base)
# Mesh files (OBJ, PLY, PLY.gz) into triangles in file units.
oc_layer(oc_mesh mesh SOURCES mesh/input_limits.cpp mesh/mesh_load.cpp mesh/mesh_obj.cpp mesh/mesh_ply.cpp
         mesh/grid_common.cpp mesh/grid_openvdb.cpp mesh/grid_nanovdb.cpp
         DEPS oc_base LINK ZLIB::ZLIB)
# Volume models: NanoVDB (Debian's libnanovdb-dev, header only; required) and OpenVDB
# (libopenvdb-dev; without it .vdb files are refused with a message).
find_path(OC_NANOVDB_INCLUDE nanovdb/NanoVDB.h REQUIRED)
target_include_directories(oc_mesh SYSTEM PRIVATE ${OC_NANOVDB_INCLUDE})
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB QUIET)
set(OC_HAVE_OPENVDB OFF)
# oc_use_openvdb(TARGET): TARGET links OpenVDB and compiles its OC_HAVE_OPENVDB parts (no-op
# without OpenVDB).
function(oc_use_openvdb target)
  if(OC_HAVE_OPENVDB)
    target_link_libraries(${target} PRIVATE OpenVDB::openvdb)
    target_compile_definitions(${target} PRIVATE OC_HAVE_OPENVDB=1)
  endif()
endfunction()
if(OpenVDB_FOUND)
  set(OC_HAVE_OPENVDB ON)
  oc_use_openvdb(oc_mesh)
  message(STATUS "octocloud: OpenVDB ${OpenVDB_VERSION}: .vdb volumes read and written")
else()
  message(STATUS "octocloud: OpenVDB not found (apt-get install libopenvdb-dev): no .vdb volumes")
endif()
# The sparse octree: voxelisation, solid fill, flattening, the parametric traversal.
oc_layer(oc_octree octree SOURCES octree/bricks.cpp octree/tree64.cpp octree/build.cpp octree/build_grid.cpp octree/build_pipeline_cpu.cpp octree/coverage.cpp
         octree/host_exec.cpp
         octree/leaf_boundary.cpp octree/resolution_budget.cpp octree/solid_fill.cpp
         DEPS oc_mesh LINK TBB::tbb)
# Scene, camera, integrators, the renderer interface and the CPU backend.
oc_layer(oc_render render SOURCES render/camera.cpp render/cpu_renderer.cpp render/film.cpp
         render/light_cache_host.cpp render/renderer.cpp
         render/scene.cpp
         DEPS oc_octree LINK TBB::tbb)

# The CUDA backend (same kernels as the CPU, launched on the GPU).
if(OC_HAVE_CUDA)
  # The CUDA executor and the GPU octree build (octree/cuda: the pipeline of
  # octree/build_pipeline.h): no register cap, under which its per-triangle kernels spill
  # kilobytes; no FMA contraction, so it rounds as the CPU builder.
  oc_layer(oc_octree_cuda octree/cuda SOURCES octree/cuda/octree_build_cuda.cu
           DEPS oc_octree LINK CUDA::cudart_static)
  target_compile_options(oc_octree_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo --fmad=false -Xptxas=-warn-spills --resource-usage>
                                         $<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<CONFIG:Debug>>:-G>)
  target_compile_definitions(oc_octree_cuda PUBLIC $<$<CONFIG:Debug>:OC_CUDA_SYNC_CHECK=1>)
  oc_layer(oc_render_cuda render/cuda SOURCES render/cuda/cuda_renderer.cu render/cuda/trace_rays.cu
           DEPS oc_render oc_octree_cuda LINK CUDA::cudart_static)
  target_compile_options(oc_render_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo -Xptxas=-warn-spills --resource-usage>
                                         $<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<CONFIG:Debug>>:-G>)
  target_compile_definitions(oc_render_cuda PUBLIC OC_HAVE_CUDA=1 $<$<CONFIG:Debug>:OC_CUDA_SYNC_CHECK=1>)
  if(OC_CUDA_MAXRREG)
    target_compile_options(oc_render_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-maxrregcount=${OC_CUDA_MAXRREG}>)
  endif()
  if(NOT OC_CUDA_FMAD)
    target_compile_options(oc_render_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
  endif()
endif()
set(OC_RENDER_BACKENDS oc_render)
if(TARGET oc_render_cuda)
  set(OC_RENDER_BACKENDS oc_render_cuda)
endif()

# ---- application: CLI (render, export-leaves), image files, scene files, backend choice ----
file(GLOB OC_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
# render/cuda is named under #if defined(OC_HAVE_CUDA) (app/renderer_factory.cpp), so the layer
# may include it in a build without CUDA too.
oc_layer(oc_app app SOURCES ${OC_APP_SOURCES} DEPS ${OC_RENDER_BACKENDS} OPTIONAL_INCLUDES render/cuda octree/cuda
         LINK nlohmann_json::nlohmann_json CLI11::CLI11 PkgConfig::STB)
# export-leaves writes .nvdb with NanoVDB's builder and .vdb with OpenVDB (app/grid_export.cpp).
target_include_directories(oc_app SYSTEM PRIVATE ${OC_NANOVDB_INCLUDE})
oc_use_openvdb(oc_app)
# Tests and benchmarks find the checkout's assets through OC_SOURCE_DIR; the binary itself does
# not: it carries the default scene's values and looks for assets beside its own location.
target_compile_definitions(oc_app PUBLIC OC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/assets/scenes/bunny.json OC_DEFAULT_SCENE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/scenes/bunny.json)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/app/default_scene.h
     CONTENT "// Generated from assets/scenes/bunny.json by CMakeLists.txt.\n#pragma once\nnamespace oc {\ninline constexpr const char kDefaultSceneJson[] = R\"ocscene(@OC_DEFAULT_SCENE_JSON@)ocscene\";\n}\n"
     @ONLY)
target_include_directories(oc_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(TARGET OpenEXR::OpenEXR)
  target_link_libraries(oc_app PRIVATE OpenEXR::OpenEXR)
  target_compile_definitions(oc_app PRIVATE OC_HAVE_OPENEXR=1)
  message(STATUS "octocloud: OpenEXR ${OpenEXR_VERSION}: .exr output ON")
else()
  message(STATUS "octocloud: OpenEXR not found: .exr output OFF")
endif()

# The viewer's logic without GL, GLFW, ImGui or glad (camera moves, frame scheduling, change
# detection, settings, the model side, screenshot files): built without GLFW too, so its tests run
# everywhere. The GL viewer (cmake/Viewer.cmake) sits on top of it.
find_package(Threads REQUIRED)
file(GLOB OC_VIEWER_CORE_SOURCES CONFIGURE_DEPENDS app/viewer_core/*.cpp)
oc_layer(oc_viewer_core app/viewer_core SOURCES ${OC_VIEWER_CORE_SOURCES} DEPS oc_app
         LINK Threads::Threads)

include(cmake/Viewer.cmake)

# The executable: app/main is the top layer (the CLI, and the viewer where it is built).
set(OC_MAIN_DEPS oc_app)
if(TARGET oc_viewer)
  set(OC_MAIN_DEPS oc_viewer)
endif()
oc_layer(oc_main app/main DEPS ${OC_MAIN_DEPS} OPTIONAL_INCLUDES app/viewer)  # under OC_HAVE_VIEWER
add_executable(octocloud app/main/main.cpp)
target_compile_options(octocloud PRIVATE ${OC_HOST_FLAGS})
target_link_libraries(octocloud PRIVATE oc_main)
add_dependencies(octocloud oc_main_layer_check)
if(TARGET oc_viewer)
  target_compile_definitions(octocloud PRIVATE OC_HAVE_VIEWER=1)
endif()

# ---- install: the binary and its assets (found relative to the binary: ../share/octocloud) ---
include(GNUInstallDirs)
install(TARGETS octocloud RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/octocloud/assets
        PATTERN "dragon*.ply*" EXCLUDE PATTERN ".npm-cache" EXCLUDE)
file(RELATIVE_PATH OC_INSTALLED_ASSETS_REL /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/octocloud/assets)
target_compile_definitions(oc_app PRIVATE OC_INSTALLED_ASSETS_REL="${OC_INSTALLED_ASSETS_REL}")

# ---- tests and benchmarks -------------------------------------------------------------------
if(OC_WITH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OC_WITH_BENCH)
  add_subdirectory(bench)
endif()
if(OC_WITH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
