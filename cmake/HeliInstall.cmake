# `cmake --install build [--prefix DIR]` installs the libraries, their headers (one include
# root, include/heli/: flight/, runtime/, identification/, generated/), the shipped data
# (share/heli/: parameter sets, mapping files, report scripts), the `heli` executable, and
# an exported CMake package:
#
#   find_package(heli REQUIRED)
#   target_link_libraries(my_app PRIVATE heli::runtime)   # or heli::control, heli::campaign, ..., heli::identification
include(CMakePackageConfigHelpers)

set(HELI_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/heli)

get_property(HELI_EXPORTED_LIBRARIES GLOBAL PROPERTY HELI_EXPORTED_LIBRARIES)
install(TARGETS heli_generated ${HELI_EXPORTED_LIBRARIES} heli_identification EXPORT heliTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heli)
install(TARGETS heli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The headers a user of find_package(heli) needs; the private helpers stay in the build:
# YAML reading (yaml-cpp is a private dependency), text formatting, the parallel loop, the
# tuner's simplex, the identification's internal stages.  tests/downstream_test.sh checks
# that every installed header compiles on its own and that these are not installed.
set(HELI_PRIVATE_HEADERS
  runtime/common/text.h runtime/common/parallel_for.h
  runtime/io/yaml_input.h runtime/io/yaml_options.h runtime/io/yaml_overrides.h runtime/io/json_text.h
  runtime/io/input_file.h runtime/io/command_outputs.h runtime/io/atomic_file.h
  runtime/tuning/nelder_mead.h
  identification/time_domain/fit_data.h identification/time_domain/segment_costs.h
  identification/time_domain/structure_probe.h identification/time_domain/output_error_setup.h)
foreach(layer flight runtime identification)
  file(GLOB_RECURSE headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${layer}/*.h)
  foreach(header ${headers})
    if(header IN_LIST HELI_PRIVATE_HEADERS)
      continue()
    endif()
    get_filename_component(dir ${header} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heli/${dir})
  endforeach()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/generated/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heli/generated
  FILES_MATCHING PATTERN "*.h" PATTERN "manifest.json")

set(HELI_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/heli)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/params DESTINATION ${HELI_INSTALL_DATADIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/identification/mappings DESTINATION ${HELI_INSTALL_DATADIR}/identification)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/identification/report DESTINATION ${HELI_INSTALL_DATADIR}/identification)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios DESTINATION ${HELI_INSTALL_DATADIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/campaigns DESTINATION ${HELI_INSTALL_DATADIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_campaign.py DESTINATION ${HELI_INSTALL_DATADIR}/scripts)

install(EXPORT heliTargets NAMESPACE heli:: DESTINATION ${HELI_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/heliConfig.cmake.in
  ${PROJECT_BINARY_DIR}/heliConfig.cmake INSTALL_DESTINATION ${HELI_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/heliConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/heliConfig.cmake ${PROJECT_BINARY_DIR}/heliConfigVersion.cmake
  DESTINATION ${HELI_INSTALL_CMAKEDIR})
