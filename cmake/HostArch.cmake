# The x86-64 micro-architecture level of host code. The CPU backend's physical cloud renders 1.10x
# faster at x86-64-v2 than at the baseline x86-64 (popcnt for the 64-tree's masks, roundsd for
# floor) and 1.15x at x86-64-v3, with images equal to the bit (BENCHMARKS.md, session 16): host
# code is built with -ffp-contract=off, so FMA instructions appear only where the source calls
# fma() (exact either way).
#   OC_X86_LEVEL=auto (default): the build machine's own level, x86-64-v3 at most (a probe run at
#   configure time), so a binary runs where it was built; the GPU machine's staged binaries need
#   its CPU to have the level of the machine that built them (x86-64-v3: any x86 server CPU since
#   2013-2015).
#   OC_X86_LEVEL=x86-64, x86-64-v2 or x86-64-v3: that level (x86-64 for a binary that runs on
#   every x86-64 CPU).
set(OC_X86_LEVEL "auto" CACHE STRING "x86-64 level of host code: auto, x86-64, x86-64-v2, x86-64-v3")
set(OC_HOST_ARCH_FLAG "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(level "${OC_X86_LEVEL}")
  if(level STREQUAL "auto")
    try_run(oc_x86_run oc_x86_compiled ${CMAKE_BINARY_DIR}/x86-level-probe
            SOURCES ${CMAKE_CURRENT_LIST_DIR}/probes/x86_level.cpp
            RUN_OUTPUT_VARIABLE oc_x86_out)
    if(oc_x86_compiled AND oc_x86_run EQUAL 0 AND oc_x86_out MATCHES "^[23]$")
      if(oc_x86_out STREQUAL "3")
        set(level "x86-64-v3")
      else()
        set(level "x86-64-v2")
      endif()
    else()
      set(level "x86-64")
    endif()
  elseif(NOT level MATCHES "^x86-64(-v[23])?$")
    message(FATAL_ERROR "OC_X86_LEVEL must be auto, x86-64, x86-64-v2 or x86-64-v3 (got '${level}')")
  endif()
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${level}" oc_march_${level}_ok)
  if(oc_march_${level}_ok)
    set(OC_HOST_ARCH_FLAG "-march=${level}")
  endif()
  message(STATUS "host code: ${OC_HOST_ARCH_FLAG} (OC_X86_LEVEL=${OC_X86_LEVEL})")
endif()
# Every C and C++ file (tests and benchmarks too, so that code they inline from the headers rounds
# as the libraries do); nvcc's device code is not affected.
add_compile_options($<$<COMPILE_LANGUAGE:C,CXX>:-ffp-contract=off>)
if(OC_HOST_ARCH_FLAG)
  add_compile_options($<$<COMPILE_LANGUAGE:C,CXX>:${OC_HOST_ARCH_FLAG}>)
endif()
