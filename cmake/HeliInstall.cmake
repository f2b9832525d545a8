# `cmake --install build [--prefix DIR]` installs the libraries, their headers (one include
# root, include/heli/: flight/, runtime/, identification/, generated/), the shipped data
# (share/heli/: parameter sets, mapping files, report scripts), the `heli` executable, and
# an exported CMake package:
#
#   find_package(heli REQUIRED)
#   target_link_libraries(my_app PRIVATE heli::runtime)   # or heli::identification
include(CMakePackageConfigHelpers)

set(HELI_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/heli)

get_property(HELI_EXPORTED_LIBRARIES GLOBAL PROPERTY HELI_EXPORTED_LIBRARIES)
install(TARGETS heli_generated ${HELI_EXPORTED_LIBRARIES} heli_identification EXPORT heliTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heli)
install(TARGETS heli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# yaml_input.h is the runtime's own YAML reading (yaml-cpp is a private dependency).
foreach(layer flight runtime identification)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heli/${layer}
    FILES_MATCHING PATTERN "*.h" PATTERN "yaml_input.h" EXCLUDE PATTERN "mappings" EXCLUDE PATTERN "report" EXCLUDE)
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
