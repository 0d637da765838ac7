find_package(benchmark REQUIRED)
file(GLOB OC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${OC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE oc_app benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
endforeach()

# The traversal against NanoVDB's HDDA (Debian's libnanovdb-dev, header-only): one source, built
# by nvcc for the CPU and the GPU where CUDA is found, by the host compiler for the CPU otherwise.
find_path(OC_NANOVDB_INCLUDE nanovdb/NanoVDB.h)
if(OC_NANOVDB_INCLUDE)
  add_executable(oc_trav_bench oc_trav_bench.cu)
  target_include_directories(oc_trav_bench PRIVATE ${OC_NANOVDB_INCLUDE})
  target_link_libraries(oc_trav_bench PRIVATE oc_app)
  target_compile_definitions(oc_trav_bench PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
  if(OC_HAVE_CUDA)
    target_link_libraries(oc_trav_bench PRIVATE CUDA::cudart_static)
    target_compile_options(oc_trav_bench PRIVATE --expt-relaxed-constexpr -lineinfo --fmad=false
                                                 -Xcompiler=-ffp-contract=off --resource-usage)
  else()
    set_source_files_properties(oc_trav_bench.cu PROPERTIES LANGUAGE CXX)
    target_compile_options(oc_trav_bench PRIVATE -x c++ -ffp-contract=off)
  endif()
else()
  message(STATUS "octocloud: nanovdb/NanoVDB.h not found (apt-get install libnanovdb-dev), no oc_trav_bench")
endif()

# The GPU octree build's time against the CPU builder (CUDA events, medians after a warm-up).
if(OC_HAVE_CUDA)
  add_executable(oc_gpu_build_bench gpu/oc_gpu_build_bench.cpp)
  target_link_libraries(oc_gpu_build_bench PRIVATE oc_app)
  target_compile_definitions(oc_gpu_build_bench PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()

# The wireframe overlay's frame time on the machine's GL (needs the viewer and a display: run
# under xvfb-run on a machine without one).
if(TARGET oc_viewer)
  add_executable(oc_wireframe_bench viewer/wireframe_bench.cpp)
  target_link_libraries(oc_wireframe_bench PRIVATE oc_viewer)
  target_compile_definitions(oc_wireframe_bench PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()

# The viewer's resolution-change latency through its builder thread and the renderer, no window
# (app/viewer_core is built wherever the viewer's logic is).
if(TARGET oc_viewer_core)
  add_executable(oc_res_change_bench viewer/res_change_bench.cpp)
  target_link_libraries(oc_res_change_bench PRIVATE oc_viewer_core oc_app)
  target_compile_definitions(oc_res_change_bench PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()
