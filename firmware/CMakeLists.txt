# firmware: the board-side C library (C99, no heap, no stdio; README.md
# here) and, outside the fuzz build, the generator of its parameter table.
add_library(reloki_firmware STATIC
  include/reloki_wire.h include/reloki_encode.h include/reloki_parser.h include/reloki_params.h
  src/reloki_wire.c src/reloki_encode.c src/reloki_parser.c src/reloki_params.c
  src/reloki_bits.h src/reloki_param_table.c)
add_library(reloki::firmware ALIAS reloki_firmware)
target_include_directories(reloki_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(reloki_firmware PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
# The board's flags (scripts/firmware-build) on the host too; not
# reloki_target_defaults, whose C++ warnings do not apply to C.
target_compile_options(reloki_firmware PRIVATE -Wall -Wextra -Wshadow -Werror -pedantic)
# The main loop of README.md, compiled (never linked: it calls the board's
# drivers) so that it stays one that builds.
add_library(reloki_firmware_example OBJECT example/board_loop.c)
target_link_libraries(reloki_firmware_example PRIVATE reloki::firmware)
set_target_properties(reloki_firmware_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(reloki_firmware_example PRIVATE -Wall -Wextra -Wshadow -Werror -pedantic)

if(RELOKI_SANITIZE)
  target_compile_options(reloki_firmware PRIVATE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()
if(RELOKI_FUZZ)
  target_compile_options(reloki_firmware PRIVATE -fsanitize=fuzzer-no-link)
else()
  add_subdirectory(gen)
endif()
