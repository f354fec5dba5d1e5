# pourplan_set_warnings(target): the project's warning set, errors with POURPLAN_WERROR.
function(pourplan_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wdouble-promotion -Wformat=2
                                           -Wimplicit-fallthrough)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 false positive on std::string + (GCC bug 105329); clang has no such option.
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(POURPLAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
