# LCM transport: message types (drivers/lcm/types/*.lcm, C++ made by lcm-gen at build
# time into the build tree), input decoding and checks, LCM as a driver of the engine.
find_program(LCM_GEN lcm-gen REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
file(GLOB UAVM_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/types/*.lcm)
set(UAVM_LCM_GEN_DIR ${CMAKE_BINARY_DIR}/generated)
set(UAVM_LCM_HEADERS "")
foreach(type ${UAVM_LCM_TYPES})
  get_filename_component(name ${type} NAME_WE)
  list(APPEND UAVM_LCM_HEADERS ${UAVM_LCM_GEN_DIR}/uavm_lcm/${name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${UAVM_LCM_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${UAVM_LCM_GEN_DIR}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${UAVM_LCM_GEN_DIR} ${UAVM_LCM_TYPES}
  DEPENDS ${UAVM_LCM_TYPES}
  COMMENT "lcm-gen: C++ message types"
  VERBATIM)
add_custom_target(uavm_lcm_gen DEPENDS ${UAVM_LCM_HEADERS})
add_library(uavm_lcm_types INTERFACE)
add_dependencies(uavm_lcm_types uavm_lcm_gen)
target_include_directories(uavm_lcm_types SYSTEM INTERFACE ${UAVM_LCM_GEN_DIR} ${LCM_INCLUDE_DIR})
target_link_libraries(uavm_lcm_types INTERFACE ${LCM_LIBRARY})
if(UAVM_SANITIZE)
  # lcm-cpp-impl.hpp's subscription callbacks cast the C library's user data back to the
  # subscription object; UBSan's vptr check flags that cast in Debian's LCM 1.3.4 headers
  # (not in our code). Everything else stays checked, and AddressSanitizer covers the
  # accesses themselves.
  target_compile_options(uavm_lcm_types INTERFACE -fno-sanitize=vptr)
endif()

add_library(uavm_drivers_lcm STATIC lcm_inputs.cc lcm_driver.cc)
add_dependencies(uavm_drivers_lcm uavm_lcm_gen)
target_link_libraries(uavm_drivers_lcm PUBLIC uavm_lcm_types uavm_engine)

# For lcm-spy and scripts: Java types in a jar (when a JDK and lcm.jar are there: Debian's
# liblcm-java and default-jdk-headless, scripts/setup) and Python types, from the same
# .lcm files. bin/uavm-lcm-spy starts lcm-spy with them on its class path (docs/lcm.md).
set(UAVM_LCM_PYTHON_DIR ${CMAKE_BINARY_DIR}/generated/python)
set(UAVM_LCM_PYTHON "")
foreach(type ${UAVM_LCM_TYPES})
  get_filename_component(name ${type} NAME_WE)
  list(APPEND UAVM_LCM_PYTHON ${UAVM_LCM_PYTHON_DIR}/uavm_lcm/${name}.py)
endforeach()
add_custom_command(
  OUTPUT ${UAVM_LCM_PYTHON}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${UAVM_LCM_PYTHON_DIR}
  COMMAND ${LCM_GEN} --python --ppath ${UAVM_LCM_PYTHON_DIR} ${UAVM_LCM_TYPES}
  DEPENDS ${UAVM_LCM_TYPES}
  COMMENT "lcm-gen: Python message types"
  VERBATIM)
add_custom_target(uavm_lcm_python ALL DEPENDS ${UAVM_LCM_PYTHON})

find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
find_file(JCHART2D_JAR jchart2d.jar PATHS /usr/share/java /usr/local/share/java)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(UAVM_LCM_JAVA_DIR ${CMAKE_BINARY_DIR}/generated/java)
  set(UAVM_LCM_JAR ${CMAKE_BINARY_DIR}/share/uavm/java/uavm_lcm.jar)
  add_custom_command(
    OUTPUT ${UAVM_LCM_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${UAVM_LCM_JAVA_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${UAVM_LCM_JAVA_DIR}/src ${UAVM_LCM_JAVA_DIR}/classes
            ${CMAKE_BINARY_DIR}/share/uavm/java
    COMMAND ${LCM_GEN} --java --jpath ${UAVM_LCM_JAVA_DIR}/src ${UAVM_LCM_TYPES}
    COMMAND sh -c "${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${LCM_JAR} -d ${UAVM_LCM_JAVA_DIR}/classes ${UAVM_LCM_JAVA_DIR}/src/uavm_lcm/*.java"
    COMMAND ${Java_JAR_EXECUTABLE} cf ${UAVM_LCM_JAR} -C ${UAVM_LCM_JAVA_DIR}/classes .
    DEPENDS ${UAVM_LCM_TYPES}
    COMMENT "lcm-gen + javac: Java message types (uavm_lcm.jar, for lcm-spy)"
    VERBATIM)
  add_custom_target(uavm_lcm_java ALL DEPENDS ${UAVM_LCM_JAR})
  set(UAVM_LCM_SPY_CLASSPATH "${LCM_JAR}")
  if(JCHART2D_JAR)
    string(APPEND UAVM_LCM_SPY_CLASSPATH ":${JCHART2D_JAR}")
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/scripts/uavm-lcm-spy.in ${CMAKE_BINARY_DIR}/bin/uavm-lcm-spy
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                                  WORLD_EXECUTE @ONLY)
  include(GNUInstallDirs)
  install(FILES ${UAVM_LCM_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/uavm/java COMPONENT runtime)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/uavm-lcm-spy DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  set(UAVM_HAVE_LCM_JAVA ON CACHE INTERNAL "Java types for lcm-spy are built")
else()
  message(STATUS "lcm-spy types: no JDK or lcm.jar (scripts/setup installs liblcm-java, default-jdk-headless)")
  set(UAVM_HAVE_LCM_JAVA OFF CACHE INTERNAL "Java types for lcm-spy are built")
endif()
