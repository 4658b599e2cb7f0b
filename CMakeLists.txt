cmake_minimum_required(VERSION 3.25)
# C is needed too: Debian's VTK 9.1 config references its MPI C target.
project(ReLokiStation VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Ground station for ReLoki UWB relative-localisation boards")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RELOKI_STRICT "Warnings as errors (-Wall -Wextra -Wshadow -Wsuggest-override -Werror)" OFF)
option(RELOKI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RELOKI_BUILD_TESTS "Build the test suite" ON)
option(RELOKI_BUILD_BENCH "Build the Google Benchmark suite" ON)
# The fuzz build (preset `fuzz`, clang): the libFuzzer targets of tests/fuzz
# and the libraries they link; no GUI, VTK, tests or benchmarks.
option(RELOKI_FUZZ "Build only the libFuzzer targets (tests/fuzz) and what they link" OFF)
# The ThreadSanitizer build (preset `tsan`, clang): the threaded tests only
# (docs/testing.md). TSan cannot share a process with ASan.
option(RELOKI_TSAN "Build with ThreadSanitizer" OFF)
# Build speed (docs/testing.md): lld links the sanitizer builds' large
# debug-info executables some four times faster than ld.bfd; Debug builds keep
# line tables only (-g1: file:line in every sanitizer report and backtrace, no
# local variables for a debugger), which compiles some 12 % faster. Turn
# either off for a tree already built without it, or to debug with locals.
option(RELOKI_LLD "Link with lld (ld.lld)" ON)
option(RELOKI_DEBUG_LINE_TABLES "Debug builds: line tables only (-g1)" ON)
if(RELOKI_LLD)
  find_program(RELOKI_LLD_PROGRAM NAMES ld.lld ld.lld-14)
  if(NOT RELOKI_LLD_PROGRAM)
    message(STATUS "ld.lld not found: linking with the compiler's default linker")
  endif()
endif()
if(RELOKI_TSAN AND RELOKI_SANITIZE)
  message(FATAL_ERROR "RELOKI_TSAN and RELOKI_SANITIZE exclude each other: ThreadSanitizer cannot run beside ASan")
endif()

# The documentation goes where Debian keeps a package's (the package is
# named after the station: cmake/Packaging.cmake).
if(NOT CMAKE_INSTALL_DOCDIR)
  set(CMAKE_INSTALL_DOCDIR "share/doc/reloki-station")
endif()
include(GNUInstallDirs)
include(cmake/RelokiTarget.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
if(RELOKI_FUZZ)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core SerialPort Sql)
  add_subdirectory(model)
  add_subdirectory(device)
  add_subdirectory(firmware)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts SerialPort Sql Test WebSockets)
# No Qt module of VTK: Debian builds VTK's GUISupportQt for Qt 5 only, so
# scene3d/ hosts VTK in a Qt 6 QOpenGLWidget itself.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonMath FiltersCore FiltersSources
  InteractionStyle RenderingAnnotation RenderingCore RenderingFreeType
  RenderingOpenGL2 RenderingUI)

if(RELOKI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(model)
add_subdirectory(device)
add_subdirectory(firmware)
add_subdirectory(services)
add_subdirectory(bridge)
add_subdirectory(scene3d)
add_subdirectory(widgets)
add_subdirectory(scene3d/content)
add_subdirectory(bench/measure)
add_subdirectory(bench/window)
add_subdirectory(app)
add_subdirectory(resources)

if(RELOKI_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RELOKI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/Packaging.cmake)
