# One Catch2 binary per module. The default ctest run excludes tests tagged [slow];
# `ctest -L slow` runs those.
function(granrheo_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 granrheo::contact)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} "~[slow]")
  add_test(NAME ${name}_slow COMMAND ${name} "[slow]")
  set_tests_properties(${name}_slow PROPERTIES LABELS slow)
endfunction()

granrheo_test_binary(test_core main.cpp core/test_box_and_lists.cpp core/test_engine.cpp)
granrheo_test_binary(test_contact main.cpp contact/test_laws.cpp contact/test_collisions.cpp)

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.sh $<TARGET_FILE:granrheo>)
