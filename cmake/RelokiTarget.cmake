# Project-wide settings applied per target (no global compile options).

# reloki_target_defaults(<target>): warnings and sanitizers for any target.
function(reloki_target_defaults target)
  if(RELOKI_STRICT)
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wshadow -Wsuggest-override -Wnon-virtual-dtor -Werror)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 at -O3 reports -Wrestrict inside std::string concatenation
    # (GCC bug 105329), a false positive in libstdc++ itself.
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(RELOKI_SANITIZE)
    target_compile_options(${target} PRIVATE
      -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(RELOKI_TSAN)
    # -O1: ThreadSanitizer's checks make -O0 code too slow for the window's tests.
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer -O1)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
  if(RELOKI_LLD AND RELOKI_LLD_PROGRAM)
    target_link_options(${target} PRIVATE -fuse-ld=lld)
  endif()
  if(RELOKI_DEBUG_LINE_TABLES)
    # After the build type's -g, so it wins.
    target_compile_options(${target} PRIVATE $<$<CONFIG:Debug>:-g1>)
  endif()
  if(RELOKI_FUZZ)
    # Coverage for libFuzzer in every library; only the fuzz targets
    # themselves link the fuzzer's main (-fsanitize=fuzzer).
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# reloki_qt_defaults(<target>): the Qt hygiene every Qt target follows.
function(reloki_qt_defaults target)
  reloki_target_defaults(${target})
  target_compile_definitions(${target} PRIVATE
    QT_NO_CAST_FROM_ASCII QT_NO_CAST_TO_ASCII QT_NO_FOREACH
    QT_DISABLE_DEPRECATED_BEFORE=0x060400)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
endfunction()
