# Deployment checks: the systemd unit, the CAN bring-up example, the Debian package.
# Shell scripts run by ctest against the real tools (systemd-analyze, systemd-networkd's key
# table, cpack, dpkg-deb, dpkg). A check whose prerequisite target does not exist yet exits 77
# (skipped) and says so.
set(_d ${CMAKE_CURRENT_SOURCE_DIR})
set(_unit ${PROJECT_SOURCE_DIR}/systemd/cfeard.service)
set(_examples ${PROJECT_SOURCE_DIR}/docs/examples)

function(cfear_deploy_test name label)
  add_test(NAME "deploy: ${name}" COMMAND ${ARGN})
  set_tests_properties("deploy: ${name}" PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77 TIMEOUT 300)
endfunction()

# systemd-analyze verify fails if ExecStart's binary is missing, and /usr/bin/cfeard does not
# exist on a build machine: check-unit.sh verifies a copy whose ExecStart names the built binary
# (only that line changes). The package check below verifies the scratch-installed copy too.
if(TARGET cfeard)
  set(_bin $<TARGET_FILE:cfeard>)
  cfear_deploy_test("unit verify" unit bash ${_d}/check-unit.sh verify ${_unit} ${_bin})
  cfear_deploy_test("unit guards trip" unit bash ${_d}/check-unit-guards.sh ${_d}/check-unit.sh ${_unit} ${_bin})
  cfear_deploy_test("realtime drop-in" unit bash ${_d}/check-realtime-dropin.sh ${_d}/check-unit.sh ${_unit}
                    ${_examples}/cfeard-realtime.conf ${_bin})
else()
  foreach(t "unit verify" "unit guards trip" "realtime drop-in")
    cfear_deploy_test("${t}" unit sh ${_d}/skip.sh "target cfeard is not defined in this tree yet")
  endforeach()
endif()
cfear_deploy_test("unit security exposure <= 2.0" unit bash ${_d}/check-unit.sh security ${_unit} 2.0)
cfear_deploy_test("unit policy" unit bash ${_d}/check-unit-policy.sh ${_unit})
cfear_deploy_test("can0 networkd example" unit bash ${_d}/check-networkd-example.sh ${_examples}/80-can0.network)
cfear_deploy_test("shellcheck" unit bash ${_d}/check-shellcheck.sh ${PROJECT_SOURCE_DIR})

# The Debian package, built with cpack from this tree (needs cfeard and cfear built).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_arch amd64)
else()
  set(_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()
if(CFEAR_SANITIZE)
  set(_san 1)
else()
  set(_san 0)
endif()
if(TARGET cfeard AND TARGET cfear)
  cfear_deploy_test("debian package" integration bash ${_d}/check-package.sh ${PROJECT_BINARY_DIR}
                    ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${_arch} "${CMAKE_LIBRARY_ARCHITECTURE}" ${_san}
                    ${CMAKE_CURRENT_BINARY_DIR}/package-check)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _emu)
    set_property(TEST "deploy: debian package" PROPERTY ENVIRONMENT "CFEAR_EMULATOR=${_emu}")
  endif()
else()
  cfear_deploy_test("debian package" integration sh ${_d}/skip.sh "targets cfeard and cfear are not both defined in this tree yet")
endif()

# The unit's SystemCallFilter= and RestrictAddressFamilies= against what cfeard really does
# (strace while it processes `cfear serve --sim` on loopback). Native builds only: strace of an
# emulated process would trace qemu.
if(TARGET cfeard AND TARGET cfear AND TARGET cfear::serve AND TARGET cfear::sim AND NOT CMAKE_CROSSCOMPILING)
  cfear_deploy_test("unit filters permit cfeard syscalls" integration bash ${_d}/check-syscall-filter.sh
                    ${_unit} $<TARGET_FILE:cfeard> $<TARGET_FILE:cfear> ${CMAKE_CURRENT_BINARY_DIR}/syscalls)
else()
  cfear_deploy_test("unit filters permit cfeard syscalls" integration sh ${_d}/skip.sh
                    "needs cfeard, cfear with serve + sim, and a native build")
endif()

# The aarch64 toolchain file, checked on every run where the cross toolchain is installed
# (skipped otherwise): a small probe project finds and links every library cfeard uses from the
# arm64 directories and runs under qemu-aarch64-static. The full cross build is scripts/cross-build.
if(NOT CMAKE_CROSSCOMPILING)
  cfear_deploy_test("aarch64 toolchain probe" integration bash ${_d}/check-cross-toolchain.sh
                    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cross-probe)
endif()
