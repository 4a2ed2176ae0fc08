# Install rules, the CMake package config, pkg-config file and the Debian package (issue 16 items
# 1-2; docs/install.md). Included at the end of the top CMakeLists, once every target exists.
#
#   <prefix>/bin/dqmotion, dqmotion-studio           the programs
#   <prefix>/lib/libdqm_<layer>.a                     the layers (static), exported as dqmotion::<layer>
#   <prefix>/include/dqm/...                          their headers
#   <prefix>/lib/cmake/dqmotion/                      dqmotionConfig.cmake, ...Version, ...Targets
#   <prefix>/lib/pkgconfig/dqmotion.pc
#   <prefix>/share/dqmotion/data/                     built-in data the CLI reads (apps/dqmotion/data_dir.hpp)
#   <prefix>/share/doc/dqmotion/                      README and docs/
include(CMakePackageConfigHelpers)

set(DQM_LAYERS geometry motion synthesis capture io video vision render)
set(DQM_INSTALLED_LAYERS "")
foreach(layer ${DQM_LAYERS})
  if(TARGET dqm_${layer})
    set_target_properties(dqm_${layer} PROPERTIES EXPORT_NAME ${layer})
    list(APPEND DQM_INSTALLED_LAYERS ${layer})
  endif()
endforeach()
list(TRANSFORM DQM_INSTALLED_LAYERS PREPEND dqm_ OUTPUT_VARIABLE _dqm_layer_targets)
install(TARGETS ${_dqm_layer_targets} EXPORT dqmotionTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/dqm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)

foreach(app dqmotion dqmotion-studio)
  if(TARGET ${app})
    install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT bin)
  endif()
endforeach()

# Man pages (help2man) and the bash completion, generated at build time (apps/*/CMakeLists.txt).
if(TARGET dqmotion_docs)
  install(FILES ${PROJECT_BINARY_DIR}/apps/dqmotion/dqmotion.bash-completion
    DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME dqmotion COMPONENT bin)
  if(DQM_HELP2MAN)
    install(FILES ${PROJECT_BINARY_DIR}/apps/dqmotion/dqmotion.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT bin)
  endif()
endif()
if(TARGET dqmotion_studio_completion)
  install(FILES ${PROJECT_BINARY_DIR}/apps/dqmotion-studio/dqmotion-studio.bash-completion
    DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME dqmotion-studio COMPONENT bin)
endif()
if(TARGET dqmotion_studio_docs)
  install(FILES ${PROJECT_BINARY_DIR}/apps/dqmotion-studio/dqmotion-studio.1
    DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT bin)
endif()

# What the binaries read at run time; the build-only files of data/ stay behind.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dqmotion/data
  COMPONENT bin PATTERN "*.cpp" EXCLUDE PATTERN "embed.cmake" EXCLUDE)
# The models stay in the user's cache (`dqmotion models` says where); the script that fetches them:
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/fetch-models DESTINATION ${CMAKE_INSTALL_DATADIR}/dqmotion
  COMPONENT bin)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT bin)

# A binary run from the build tree finds data/ through this file beside it (never installed).
if(TARGET dqmotion)
  file(GENERATE OUTPUT $<TARGET_FILE_DIR:dqmotion>/dqmotion-data-dirs.txt
    CONTENT "${DQM_SHARED_DIR}/data\n${PROJECT_SOURCE_DIR}/data\n")
endif()

# The package config: the layers are static libraries, so their link dependencies (the PRIVATE
# ones too, as $<LINK_ONLY:...>) must be found by the consumer: find_dependency for each.
set(DQM_CONFIG_DEPENDENCIES "find_dependency(Eigen3 3.4 NO_MODULE)\n")
set(_dqm_json FALSE)
if(TARGET dqm_io)
  get_target_property(_dqm_io_links dqm_io LINK_LIBRARIES)
  if("nlohmann_json::nlohmann_json" IN_LIST _dqm_io_links)
    set(_dqm_json TRUE)  # src/io links it when Debian's nlohmann-json3-dev is there
  endif()
  string(APPEND DQM_CONFIG_DEPENDENCIES "find_dependency(TinyGLTF)\n")
  if(_dqm_json)
    string(APPEND DQM_CONFIG_DEPENDENCIES "find_dependency(nlohmann_json 3)\n")
  endif()
endif()
set(_dqm_cv "")
if(TARGET dqm_video)
  list(APPEND _dqm_cv core imgproc videoio)
endif()
if(TARGET dqm_render)
  list(APPEND _dqm_cv core imgproc imgcodecs videoio)
  string(APPEND DQM_CONFIG_DEPENDENCIES "find_dependency(OpenGL COMPONENTS OpenGL EGL)\n")
endif()
if(TARGET dqm_vision)
  list(APPEND _dqm_cv core imgproc imgcodecs videoio calib3d)
  string(APPEND DQM_CONFIG_DEPENDENCIES "find_dependency(Threads)\n")
endif()
if(_dqm_cv)
  list(REMOVE_DUPLICATES _dqm_cv)
  list(JOIN _dqm_cv " " _dqm_cv)
  string(APPEND DQM_CONFIG_DEPENDENCIES "find_dependency(OpenCV COMPONENTS ${_dqm_cv})\n")
endif()
list(JOIN DQM_INSTALLED_LAYERS " " DQM_CONFIG_COMPONENTS)

set(DQM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dqmotion)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dqmotionConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dqmotionConfig.cmake INSTALL_DESTINATION ${DQM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dqmotionConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(EXPORT dqmotionTargets NAMESPACE dqmotion:: DESTINATION ${DQM_CMAKE_DIR} COMPONENT dev)
install(FILES ${PROJECT_BINARY_DIR}/dqmotionConfig.cmake ${PROJECT_BINARY_DIR}/dqmotionConfigVersion.cmake
  DESTINATION ${DQM_CMAKE_DIR} COMPONENT dev)

# pkg-config: every installed layer, dependents first (static link order), then the libraries
# they need; Requires names the pkg-config packages of the headers' dependencies.
set(_dqm_order vision render video synthesis io capture motion geometry)
set(DQM_PC_LIBS "")
foreach(layer ${_dqm_order})
  if(TARGET dqm_${layer})
    string(APPEND DQM_PC_LIBS " -ldqm_${layer}")
  endif()
endforeach()
set(DQM_PC_REQUIRES "eigen3")
set(DQM_PC_DEPLIBS "")
if(TARGET dqm_io)
  string(APPEND DQM_PC_REQUIRES " tinygltf")
  if(_dqm_json)
    string(APPEND DQM_PC_REQUIRES " nlohmann_json")
  endif()
endif()
if(_dqm_cv)
  string(APPEND DQM_PC_REQUIRES " opencv4")
endif()
if(TARGET dqm_render)
  string(APPEND DQM_PC_REQUIRES " egl gl")
endif()
if(TARGET dqm_vision)
  string(APPEND DQM_PC_DEPLIBS " -lXNNPACK -lpthreadpool -pthread")
endif()
# relocatable: the prefix is found from the .pc file's own folder (pkg-config's ${pcfiledir})
file(RELATIVE_PATH DQM_PC_UP /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
string(REGEX REPLACE "/$" "" DQM_PC_UP "${DQM_PC_UP}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/dqmotion.pc.in ${PROJECT_BINARY_DIR}/dqmotion.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/dqmotion.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)

# The Debian package (scripts/package): everything above under /usr; the run-time dependencies
# from dpkg-shlibdeps on the installed binaries, the headers' development packages suggested.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dqmotion)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "webcam motion capture and rational motion design with dual quaternions")
set(CPACK_PACKAGE_CONTACT "dqmotion developers <dqmotion@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
  "libeigen3-dev, libopencv-dev, libtinygltf-dev, nlohmann-json3-dev, libxnnpack-dev, libpthreadpool-dev, libegl-dev, libgl-dev")
set(CPACK_STRIP_FILES TRUE)
include(CPack)

# Everything the install rules above install (scripts/package builds this, not the tests).
add_custom_target(dqm_installed)
foreach(t ${_dqm_layer_targets} dqmotion dqmotion-studio dqmotion_docs dqmotion_studio_docs
    dqmotion_studio_completion)
  if(TARGET ${t})
    add_dependencies(dqm_installed ${t})
  endif()
endforeach()
