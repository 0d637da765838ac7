# One static library per folder, the folders forming the dependency graph (README, "Layout"):
#   base <- mesh <- octree <- octree/cuda, render <- render/cuda <- app <- app/viewer_core <- app/viewer <- app/main
# oc_layer(NAME DIR [SOURCES ...] [DEPS layer-libraries ...] [LINK other targets ...]
#          [OPTIONAL_INCLUDES folders ...])
# declares library NAME for folder DIR, public dependencies on DEPS and LINK. OPTIONAL_INCLUDES
# are layers DIR may name only under a build-time #if (a backend or the viewer that this build
# may lack): allowed to DIR itself, not passed on to the layers above. Before NAME
# compiles, cmake/check_layers.cmake checks every file of DIR (its headers too): an #include of
# a layer that DEPS does not reach, directly or through their own DEPS, fails the build.
set(OC_LAYER_DIRS "" CACHE INTERNAL "")

function(oc_layer name dir)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS;LINK;OPTIONAL_INCLUDES" ${ARGN})
  set(allowed ${dir})
  foreach(dep IN LISTS L_DEPS)
    get_property(dep_allowed GLOBAL PROPERTY OC_LAYER_ALLOWED_${dep})
    list(APPEND allowed ${dep_allowed})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set_property(GLOBAL PROPERTY OC_LAYER_ALLOWED_${name} "${allowed}")
  list(APPEND allowed ${L_OPTIONAL_INCLUDES})
  list(REMOVE_DUPLICATES allowed)

  if(L_SOURCES)
    add_library(${name} STATIC ${L_SOURCES})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${L_DEPS} ${L_LINK})
    target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${OC_HOST_FLAGS}>)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${L_DEPS} ${L_LINK})
  endif()

  # The files of this folder only (not of a layer folder below it, e.g. render/ not render/cuda/).
  file(GLOB files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.h ${PROJECT_SOURCE_DIR}/${dir}/*.cpp
       ${PROJECT_SOURCE_DIR}/${dir}/*.cu ${PROJECT_SOURCE_DIR}/${dir}/*.cuh)
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/layers/${name}.ok)
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DLAYER=${dir} "-DALLOWED=${allowed}" "-DLAYERS=${OC_LAYER_FOLDERS}"
            "-DFILES=${files}" -DSTAMP=${stamp} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
    DEPENDS ${files} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
    COMMENT "Checking the includes of layer ${dir}"
    VERBATIM)
  add_custom_target(${name}_layer_check DEPENDS ${stamp})
  add_dependencies(${name} ${name}_layer_check)
endfunction()
