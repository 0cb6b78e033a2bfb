# `cmake --install` for running handeyed as a service (README "Running as a service"):
#   bin/handeyed, bin/handeye                              (server/, tools/ install(TARGETS))
#   lib/systemd/system/handeyed.service                    the hardened unit
#   lib/systemd/system/handeye-backup.{service,timer}      a daily `handeye backup` (not enabled)
#   lib/sysusers.d/handeye.conf                            the `handeye` system user
#   <sysconfdir>/handeye/handeyed.example.json             every config key
#   <sysconfdir>/handeye/handeyed.json                     a loopback default, only if absent
#   share/doc/handeye/                                     README.md, LICENSE
# <sysconfdir> follows GNUInstallDirs' CMAKE_INSTALL_FULL_SYSCONFDIR rule, applied at install time
# so that `cmake --install --prefix P` relocates it: P/etc, but /etc for the prefixes / and /usr
# (and /etc/opt/... for /opt/...). The units are configured at install time too, from the .in
# templates, so their ExecStart paths are those of the tree actually installed.
include(GNUInstallDirs)

install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(CODE "
set(HANDEYE_DEPLOY_SOURCE_DIR [[${CMAKE_CURRENT_SOURCE_DIR}]])
set(HANDEYE_DEPLOY_BINARY_DIR [[${CMAKE_CURRENT_BINARY_DIR}]])
set(HANDEYE_INSTALL_SYSCONFDIR [[${CMAKE_INSTALL_SYSCONFDIR}]])
set(HANDEYE_INSTALL_DOCDIR [[${CMAKE_INSTALL_DOCDIR}]])
include([[${CMAKE_CURRENT_SOURCE_DIR}/install_service.cmake]])
")
