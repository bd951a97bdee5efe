# Small helpers shared by the library, tests, examples and benchmarks.
include(GNUInstallDirs)

# Warnings for our own targets only; no machine-specific -m flags for consumers. A missing
# return is undefined behaviour, always an error; LPVIMO_WERROR (on in scripts/test.sh's release
# build) makes every warning one.
function(lpvimo_target_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter
                                             -Werror=return-type)
    if(LPVIMO_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()

# ASan + UBSan when LPVIMO_SANITIZE is on (the second half of scripts/test.sh).
function(lpvimo_target_sanitize target)
  if(LPVIMO_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
    # Eigen switches to its own aligned allocator under ASan, while the uninstrumented
    # libceres allocates Eigen objects with plain malloc: memory crossing the boundary would be
    # freed by the other allocator. glibc's malloc on x86_64 is 16-byte aligned, so tell Eigen.
    target_compile_definitions(${target} PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endfunction()

# lpvimo_add_test(<name> SOURCES a.cpp b.cpp [LIBS x y] [LABELS slow])
# One GoogleTest executable, registered test by test with gtest_discover_tests. Tests run with
# the project root as working directory so that ../shared/data/... resolves as documented.
function(lpvimo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE lpvimo::lpvimo lpvimo_test_support GTest::gmock_main ${ARG_LIBS})
  lpvimo_target_warnings(${name})
  lpvimo_target_sanitize(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()
