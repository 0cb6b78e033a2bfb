# Runs inside `cmake --install` (deploy/CMakeLists.txt): CMAKE_INSTALL_PREFIX is the prefix of this
# install (--prefix wins over the configured one) and file(INSTALL) adds $ENV{DESTDIR} itself.

# bin/ as in server/ and tools/ `install(TARGETS ... DESTINATION bin)`.
set(bindir "${CMAKE_INSTALL_PREFIX}/bin")
if(IS_ABSOLUTE "${HANDEYE_INSTALL_SYSCONFDIR}")
  set(sysconfdir "${HANDEYE_INSTALL_SYSCONFDIR}")
elseif(CMAKE_INSTALL_PREFIX MATCHES "^/(usr/?)?$" AND HANDEYE_INSTALL_SYSCONFDIR STREQUAL "etc")
  set(sysconfdir "/etc")
elseif(CMAKE_INSTALL_PREFIX MATCHES "^/opt/" AND HANDEYE_INSTALL_SYSCONFDIR STREQUAL "etc")
  set(sysconfdir "/etc${CMAKE_INSTALL_PREFIX}")
else()
  set(sysconfdir "${CMAKE_INSTALL_PREFIX}/${HANDEYE_INSTALL_SYSCONFDIR}")
endif()
string(REGEX REPLACE "/+$" "" bindir "${bindir}")
string(REGEX REPLACE "//+" "/" bindir "${bindir}")
string(REGEX REPLACE "//+" "/" sysconfdir "${sysconfdir}")

# @HANDEYE_BINDIR@, @HANDEYE_CONFDIR@ and @HANDEYE_DOCDIR@ in the templates.
set(HANDEYE_BINDIR "${bindir}")
set(HANDEYE_CONFDIR "${sysconfdir}/handeye")
if(IS_ABSOLUTE "${HANDEYE_INSTALL_DOCDIR}")
  set(HANDEYE_DOCDIR "${HANDEYE_INSTALL_DOCDIR}")
else()
  set(HANDEYE_DOCDIR "${CMAKE_INSTALL_PREFIX}/${HANDEYE_INSTALL_DOCDIR}")
endif()
string(REGEX REPLACE "//+" "/" HANDEYE_DOCDIR "${HANDEYE_DOCDIR}")
set(units "${HANDEYE_DEPLOY_BINARY_DIR}/units")
foreach(unit handeyed.service handeye-backup.service)
  configure_file("${HANDEYE_DEPLOY_SOURCE_DIR}/${unit}.in" "${units}/${unit}" @ONLY)
endforeach()
configure_file("${HANDEYE_DEPLOY_SOURCE_DIR}/handeye-backup.timer" "${units}/handeye-backup.timer"
               COPYONLY)

file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/systemd/system" TYPE FILE
     FILES "${units}/handeyed.service" "${units}/handeye-backup.service"
           "${units}/handeye-backup.timer")
file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/sysusers.d" TYPE FILE
     RENAME handeye.conf FILES "${HANDEYE_DEPLOY_SOURCE_DIR}/handeye.sysusers")
file(INSTALL DESTINATION "${HANDEYE_CONFDIR}" TYPE FILE
     FILES "${HANDEYE_DEPLOY_SOURCE_DIR}/handeyed.example.json")
# The live config is the operator's: installed once, never overwritten by an upgrade.
if(EXISTS "$ENV{DESTDIR}${HANDEYE_CONFDIR}/handeyed.json")
  message(STATUS "Keeping: $ENV{DESTDIR}${HANDEYE_CONFDIR}/handeyed.json")
else()
  file(INSTALL DESTINATION "${HANDEYE_CONFDIR}" TYPE FILE
       FILES "${HANDEYE_DEPLOY_SOURCE_DIR}/handeyed.json")
endif()
