# GPU tests: built wherever CUDA is, run only on a machine with a GPU (scripts/device/gpu-check.sh).
# Not registered with ctest, so that CI (no GPU) runs the CPU suite alone.
if(NOT OC_HAVE_CUDA)
  return()
endif()
set(oc_variants production fmad_on no_regcap ptxas_o0 device_debug shadow_noinline)
set(oc_variant_sources)
foreach(v ${oc_variants})
  list(APPEND oc_variant_sources ${CMAKE_CURRENT_LIST_DIR}/sample_values_${v}.cu)
endforeach()
add_executable(oc_gpu_tests ${CMAKE_CURRENT_LIST_DIR}/test_gpu.cpp ${CMAKE_CURRENT_LIST_DIR}/test_gpu_build.cpp ${CMAKE_CURRENT_LIST_DIR}/sample_values_table.cpp
                            ${oc_variant_sources} ${CMAKE_CURRENT_LIST_DIR}/../common/backend_image_tests.cpp)
target_link_libraries(oc_gpu_tests PRIVATE oc_app GTest::gtest GTest::gtest_main)
target_compile_definitions(oc_gpu_tests PRIVATE OC_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
                                               OC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
# The per-sample kernels (GpuRender.LoopedSamplesEqualFreshThreads): the renderer's own
# code-generation settings (register cap, no FMA contraction), and one setting changed in each
# of the others, to tell which one a difference between looped and fresh-thread samples follows.
set(oc_cap)
if(OC_CUDA_MAXRREG)
  set(oc_cap -maxrregcount=${OC_CUDA_MAXRREG})
endif()
set(oc_flags_production --expt-relaxed-constexpr ${oc_cap} --fmad=false)
set(oc_flags_fmad_on --expt-relaxed-constexpr ${oc_cap} --fmad=true)
set(oc_flags_no_regcap --expt-relaxed-constexpr --fmad=false)
set(oc_flags_ptxas_o0 --expt-relaxed-constexpr ${oc_cap} --fmad=false -Xptxas=-O0)
set(oc_flags_device_debug --expt-relaxed-constexpr --fmad=false -G)
set(oc_flags_shadow_noinline --expt-relaxed-constexpr ${oc_cap} --fmad=false -DOC_SHADOW_TRAVERSAL_NOINLINE=1)
foreach(v ${oc_variants})
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/sample_values_${v}.cu PROPERTIES
    COMPILE_OPTIONS "${oc_flags_${v}}")
endforeach()
find_library(OC_GMPXX gmpxx REQUIRED)
find_library(OC_GMP gmp REQUIRED)
target_link_libraries(oc_gpu_tests PRIVATE ${OC_GMPXX} ${OC_GMP})
