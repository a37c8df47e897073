# tests/galil/conformance: galil_conformance.py, an independent client written from the protocol
# brief alone (shared/research/galil.md, Python standard library only, no code shared with
# galil/), runs the brief's §6 conformance cases 1-30, two watchdog cases (31: the streaming
# socket is reset, 32: the stream starves) and a request-framing case (33) against galil-emu,
# one fresh emulator per case (about 10 s in all). Debian's python3 first, as tests/clients.
# Release only: 33 emulators started under the sanitizers take 14 s, and the emulator's code
# runs under them in tests/galil's own emulator tests.
if(TARGET galil-emu AND NOT KURMET_SANITIZE)
  find_program(KURMET_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT KURMET_SYSTEM_PYTHON3)
    find_program(KURMET_SYSTEM_PYTHON3 NAMES python3 REQUIRED)
  endif()
  add_test(NAME galil.conformance
           COMMAND ${KURMET_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/galil_conformance.py
                   --emu $<TARGET_FILE:galil-emu>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(galil.conformance PROPERTIES LABELS fast TIMEOUT 180
                       RESOURCE_LOCK galil_realtime)
endif()
