# propsense_set_warnings(<target>): the project's warning set, errors with PROPSENSE_WERROR.
function(propsense_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wimplicit-fallthrough)
  if(PROPSENSE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
