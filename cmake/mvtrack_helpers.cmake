# mvtrack_add_library(NAME <name> SRCS ... PUBLIC_LINK ... PRIVATE_LINK ...)
# One static library per module; include root is src/ so includes read "mvtrack/<module>/x.h".
function(mvtrack_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${ARG_NAME} PRIVATE ${MVTRACK_WARNINGS})
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_PUBLIC_LINK} PRIVATE ${ARG_PRIVATE_LINK})
endfunction()

# mvtrack_add_test(NAME <name> SRCS ... LINK ...)
# A GoogleTest executable registered with ctest; tests run from the build folder and get
# MVTRACK_SOURCE_DIR / MVTRACK_SHARED_DIR as compile definitions to find data.
function(mvtrack_add_test)
  if(NOT MVTRACK_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_compile_options(${ARG_NAME} PRIVATE ${MVTRACK_WARNINGS})
  target_compile_definitions(${ARG_NAME} PRIVATE
    MVTRACK_SOURCE_DIR="${MVTRACK_SOURCE_DIR}" MVTRACK_SHARED_DIR="${MVTRACK_SHARED_DIR}")
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK} GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
