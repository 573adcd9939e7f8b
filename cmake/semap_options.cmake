# One place for per-target compiler options (warnings, standard), applied to every semap target.
function(semap_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # -Wextra includes -Wmissing-field-initializers: a push-constant struct initialised without
    # one of its fields fails to compile under SEMAP_WERROR and warns otherwise.
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
    if(SEMAP_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  elseif(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${SEMAP_WERROR}>:/WX>)
  endif()
endfunction()
