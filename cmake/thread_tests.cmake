# ARTICULATE_THREAD_TESTS (the tsan preset): ctest tests threads_<layer>_<file> that run, of
# each tests/<layer>/<file>.cpp mentioning thread_execution, only the doctest test cases that
# mention it (the whole file when a helper above its first TEST_CASE does). The thread
# sanitizer then checks the threaded code without running every slow test ten times slower.
# The tsan build preset names the binaries to build; a threaded test in another layer makes
# its threads_ test fail to find test_<layer> until that layer is added there.
file(GLOB thread_test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*/*.cpp)
list(SORT thread_test_sources)
foreach(source IN LISTS thread_test_sources)
  file(READ ${source} text)
  string(FIND "${text}" "thread_execution" mention)
  if(mention EQUAL -1)
    continue()
  endif()
  get_filename_component(layer_dir ${source} DIRECTORY)
  get_filename_component(layer ${layer_dir} NAME)
  get_filename_component(file_name ${source} NAME)
  get_filename_component(stem ${source} NAME_WE)
  if(NOT TARGET test_${layer})
    continue()
  endif()

  # Split at every TEST_CASE(: chunk 0 is the prelude, chunk i the i-th test case and what
  # follows it up to the next one.
  # (semicolons and brackets would otherwise split or join CMake list elements)
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REPLACE "[" "<open>" text "${text}")
  string(REPLACE "]" "<close>" text "${text}")
  string(REPLACE "TEST_CASE(" ";TEST_CASE(" chunks "${text}")
  list(POP_FRONT chunks prelude)
  set(cases)
  set(whole_file OFF)
  string(FIND "${prelude}" "thread_execution" in_prelude)
  if(NOT in_prelude EQUAL -1)
    set(whole_file ON)
  endif()
  foreach(chunk IN LISTS chunks)
    string(FIND "${chunk}" "thread_execution" in_case)
    if(in_case EQUAL -1)
      continue()
    endif()
    if(NOT chunk MATCHES "^TEST_CASE\\(\"([^\"]*)\"")
      set(whole_file ON)  # a name this scan cannot read: run the file
      break()
    endif()
    # doctest separates filters by commas, CMake arguments by semicolons: those (and the
    # placeholders above) become doctest's one-character wildcard '?'.
    set(name "${CMAKE_MATCH_1}")
    foreach(special "," "<semicolon>" "<open>" "<close>")
      string(REPLACE "${special}" "?" name "${name}")
    endforeach()
    list(APPEND cases "${name}")
  endforeach()

  set(arguments "--source-file=*${file_name}")
  if(NOT whole_file)
    if(NOT cases)
      continue()
    endif()
    list(JOIN cases "," case_filter)
    list(APPEND arguments "--test-case=${case_filter}")
  endif()
  add_test(NAME threads_${layer}_${stem} COMMAND test_${layer} ${arguments})
  # Fails, too, if the filters matched no test case (doctest would pass running nothing).
  set_tests_properties(threads_${layer}_${stem} PROPERTIES LABELS "${layer};threads" TIMEOUT 900
                       FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")
endforeach()
