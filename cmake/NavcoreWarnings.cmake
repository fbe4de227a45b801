# navcore_target_warnings(target): the project's warning set, -Werror when
# NAVCORE_WARNINGS_AS_ERRORS is on (CI), sanitizers when NAVCORE_SANITIZE is on.
# Applied to navcore's own targets only, never forced on consumers.
function(navcore_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Woverloaded-virtual -Wimplicit-fallthrough)
  if(NAVCORE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(NAVCORE_SANITIZE)
    # libstdc++'s own checks too (operator[] and front/back within size):
    # ASan cannot see a read past a vector's size that stays inside its
    # capacity. ABI-compatible, unlike _GLIBCXX_DEBUG.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
      -D_GLIBCXX_ASSERTIONS)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
