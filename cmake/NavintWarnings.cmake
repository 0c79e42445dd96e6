# Strict warnings and sanitizers for navint's own targets. Generated code (fastddsgen) does not use
# this, so vendor-style warnings there never break the build.
function(navint_strict target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                               -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>)
  if(NAVINT_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
endfunction()

if(NAVINT_SANITIZE)
  string(REPLACE "," ";" _navint_sanitizers "${NAVINT_SANITIZE}")
  foreach(_s IN LISTS _navint_sanitizers)
    add_compile_options(-fsanitize=${_s})
    add_link_options(-fsanitize=${_s})
  endforeach()
  add_compile_options(-fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()
