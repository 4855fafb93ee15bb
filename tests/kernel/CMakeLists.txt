# Kernel guest tests (label `kernel`, docs/kernel-can.md): a Debian kernel with
# SocketCAN, vcan and can-utils booted in qemu-system-x86_64 (software
# emulation, no KVM), one boot per scenario. The fixture test builds the
# initramfs from the binaries of this build; each scenario skips (exit 77)
# with the reason when qemu or the kernel cannot be had.
set(STIFFRT_GUEST_IMAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/guest-image)
add_test(NAME kernel_guest_image
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_image.sh ${PROJECT_SOURCE_DIR} ${STIFFRT_GUEST_IMAGE_DIR}
                 $<TARGET_FILE:stiffrt> $<TARGET_FILE:stiffrt-sim> $<TARGET_FILE:stiffrt-can>
                 $<TARGET_FILE:test_drivers> $<TARGET_FILE:test_canutils_interop> $<TARGET_FILE:test_two_process>)
set_tests_properties(kernel_guest_image PROPERTIES LABELS kernel FIXTURES_SETUP kernel_guest TIMEOUT 600
                     SKIP_RETURN_CODE 77)

# scenario name -> guest time limit in seconds (qemu is killed then; ctest's
# TIMEOUT is 60 s more). vCPUs: 1, the two-process scenario 2. RUN_SERIAL: an
# emulated guest wants the whole machine; beside other tests the 100 Hz
# two-process loop missed enough deadlines to fail its tick count.
# openarm_fd: OpenArm over an FD vcan, simulator and loop as two
# processes, a candump capture decoded and replayed, the probe healthy and
# on a broken set-up.
set(STIFFRT_GUEST_SCENARIOS live bus_faults canplayer two_process openarm_fd)
foreach(scenario ${STIFFRT_GUEST_SCENARIOS})
  set(smp 1)
  set(limit_s 240)
  if(scenario STREQUAL "two_process" OR scenario STREQUAL "openarm_fd")
    set(smp 2)
  endif()
  add_test(NAME kernel_${scenario}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_guest.sh ${STIFFRT_GUEST_IMAGE_DIR} ${scenario} ${limit_s} ${smp})
  math(EXPR ctest_limit_s "${limit_s} + 60")
  set_tests_properties(kernel_${scenario} PROPERTIES LABELS kernel FIXTURES_REQUIRED kernel_guest
                       TIMEOUT ${ctest_limit_s} SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()
