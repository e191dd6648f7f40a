# texbench: benchmarking and conformance suite for texturing techniques.
cmake_minimum_required(VERSION 3.20)
project(texbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
option(TB_WERROR "Treat warnings as errors (CI)" OFF)
set(TB_WARN -Wall -Wextra)
if(TB_WERROR)
  list(APPEND TB_WARN -Werror)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
# OpenImageIO through pkg-config: Debian's CMake package names a missing
# /usr/include/opencv4 (../shared/TOOLCHAIN.md).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(Vulkan REQUIRED)
find_package(Threads REQUIRED)           # must precede glslang (TOOLCHAIN.md)
find_package(glslang CONFIG REQUIRED)
find_program(GLAD_EXE glad REQUIRED)

# GL loader generated at build time by glad2 (python3-glad); --reproducible
# keeps it from fetching specifications.
set(GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
set(GLAD_EXTS GL_ARB_texture_filter_anisotropic,GL_EXT_texture_filter_anisotropic,GL_ARB_seamless_cube_map,GL_ARB_timer_query,GL_ARB_shading_language_420pack,GL_ARB_separate_shader_objects,GL_ARB_explicit_attrib_location,GL_ARB_uniform_buffer_object,GL_KHR_debug,GL_ARB_texture_non_power_of_two)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXE} --api gl:compatibility=4.5 --extensions ${GLAD_EXTS}
          --out-path ${GLAD_DIR} --reproducible --quiet c
  COMMENT "Generating the GL loader with glad2")
add_library(tb_glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(tb_glad PUBLIC ${GLAD_DIR}/include)
set_target_properties(tb_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

execute_process(COMMAND git rev-parse --short HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE TB_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TB_GIT_COMMIT)
  set(TB_GIT_COMMIT unknown)
endif()

# The library: harness, render interface, backends, reference, verifier,
# reports and techniques. The binary and the tests link it.
# Test and default assets (images in BMP, TGA and PNG, a manual mip chain),
# written at build time by texbench's own generator: nothing binary in git.
set(TB_ASSET_DIR ${CMAKE_BINARY_DIR}/assets)

add_library(tb_core STATIC
  bench/render/render.c
  bench/render/spirv.c
  bench/render/backend_null.c
  bench/render/backend_gl.c
  bench/render/gl_context.c
  bench/render/backend_vk.c
  bench/ref/sample.c
  bench/ref/envmap.c
  bench/ref/ideal.c
  bench/ref/raster.c
  bench/ref/mathx.c
  bench/ref/parallel.c
  bench/ref/kept.c
  bench/ref/mesh.c
  bench/scene/mesh_gpu.c
  bench/judge/verify.c
  bench/judge/lookup_range.c
  bench/run/stats.c
  bench/io/image.c
  bench/run/options.c
  bench/run/cases.c
  bench/run/case.c
  bench/run/timing.c
  bench/run/busy.c
  bench/run/runner.c
  bench/run/retry.c
  bench/run/run.c
  bench/run/golden.c
  bench/run/crashlog.c
  bench/run/caps.c
  bench/run/usage.c
  bench/run/caps_compare.c
  bench/run/explain.c
  bench/run/figures.c
  bench/run/environment.c
  bench/run/expect.c
  bench/run/shard.c
  reports/json.c
  reports/summary.c
  reports/load.c
  reports/junit.c
  reports/csv.c
  reports/markdown.c
  reports/html.c
  reports/html_detail.c
  reports/svg.c
  reports/images.c
  reports/command.c
  reports/recommend.c
  reports/compare.c
  reports/compare_load.c
  reports/compare_write.c
  reports/ab.c
  bench/run/significance.c
  reports/merge.c
  bench/ref/mipgen.c
  bench/judge/mipcheck.c
  bench/judge/quality.c
  bench/io/inputs.c
  bench/scene/floor.c
  bench/scene/envscene.c
  bench/scene/reflector.c
  bench/scene/dynscene.c
  techniques/registry.c
  techniques/filters.c
  techniques/texenv.c
  techniques/mipmap_auto.c
  techniques/mipmap_manual.c
  techniques/sem.c
  techniques/cem_static.c
  techniques/cem_dynamic.c
  techniques/selftest.c
  techniques/lit_torus.c
  techniques/bump.c
  techniques/bump_twin.c
  bench/scene/relief.c
  bench/scene/relief_ideal.c
)

target_include_directories(tb_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tb_core PRIVATE ${TB_WARN})
target_compile_definitions(tb_core PUBLIC
  TB_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders"
  TB_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/golden"
  TB_ASSET_DIR="${TB_ASSET_DIR}"
  TB_VERSION="${PROJECT_VERSION}"
  TB_GIT_COMMIT="${TB_GIT_COMMIT}"
  _POSIX_C_SOURCE=200809L)
# OpenImageIO in a module of its own, loaded on first use (bench/io/image.c).
add_library(tb_oiio MODULE bench/io/image.cpp)
set_target_properties(tb_oiio PROPERTIES PREFIX "lib" OUTPUT_NAME tb_oiio)
target_include_directories(tb_oiio PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_options(tb_oiio PRIVATE ${TB_WARN})
target_link_libraries(tb_oiio PRIVATE PkgConfig::OIIO)
target_compile_definitions(tb_core PRIVATE TB_OIIO_MODULE="$<TARGET_FILE:tb_oiio>")
add_dependencies(tb_core tb_oiio)
target_link_libraries(tb_core PUBLIC
  tb_glad PkgConfig::OSMESA PkgConfig::EGL PkgConfig::CJSON
  Vulkan::Vulkan glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  Threads::Threads m ${CMAKE_DL_LIBS})

add_executable(texbench bench/run/main.c)
target_compile_options(texbench PRIVATE ${TB_WARN})
target_link_libraries(texbench PRIVATE tb_core)
# Its functions named in a crashed case's backtrace (bench/run/crashlog.c).
set_target_properties(texbench PROPERTIES ENABLE_EXPORTS ON)

# The assets (TB_ASSET_DIR): written by bench/io/mkassets.c, a standalone
# program, on every build where it changed; a stamp file marks them done.
add_executable(mkassets bench/io/mkassets.c bench/scene/relief.c bench/ref/kept.c)
target_compile_options(mkassets PRIVATE ${TB_WARN})
target_include_directories(mkassets PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(mkassets PRIVATE m)
add_custom_command(
  OUTPUT ${TB_ASSET_DIR}/.stamp
  COMMAND mkassets ${TB_ASSET_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${TB_ASSET_DIR}/.stamp
  DEPENDS mkassets
  COMMENT "Writing the test and default assets into ${TB_ASSET_DIR}")
add_custom_target(tb_assets ALL DEPENDS ${TB_ASSET_DIR}/.stamp)
add_dependencies(texbench tb_assets)

enable_testing()
add_subdirectory(tests)
add_subdirectory(fuzz)  # fuzz targets: libFuzzer binaries with TB_FUZZ=ON (make fuzz), else replay tests
