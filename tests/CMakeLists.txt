# Tests: unit tests of the reference, statistics and image I/O; the
# backends against exact expectations; the verifier and its negative
# controls; the harness on the null backend; goldens; a short conformance
# run on gl and vk.
set(TB_TEST_FLAGS ${TB_WARN})

function(tb_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${TB_TEST_FLAGS})
  target_link_libraries(${name} PRIVATE tb_core)
endfunction()

tb_test(test_ref)
tb_test(test_stats)
tb_test(test_image)
tb_test(test_backend)
tb_test(test_verify)
tb_test(test_negative)
tb_test(test_mipmap)
tb_test(test_techniques)
tb_test(test_reason)
target_compile_definitions(test_techniques PRIVATE TB_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/techniques")
target_compile_definitions(test_negative PRIVATE
  TB_TEST_DEFECTS="${CMAKE_CURRENT_SOURCE_DIR}/defects" TB_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/negative")

add_test(NAME ref COMMAND test_ref)
add_test(NAME reason COMMAND test_reason)
add_test(NAME stats COMMAND test_stats)
add_test(NAME image COMMAND test_image)
add_test(NAME verify COMMAND test_verify)
add_test(NAME mipmap COMMAND test_mipmap)
add_test(NAME technique_limits COMMAND test_techniques)
foreach(be null gl gl:egl gl:compat vk)
  string(REPLACE ":" "_" tname ${be})
  add_test(NAME backend_${tname} COMMAND test_backend ${be})
  set_tests_properties(backend_${tname} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

set(TB_BIN $<TARGET_FILE:texbench>)
add_test(NAME harness_null COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/harness_null.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/harness_null)
add_test(NAME cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh ${TB_BIN})
# Every subcommand's --help, --version, usage errors and "did you mean" (issue 21).
add_test(NAME help COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/help.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/help)
set_tests_properties(help PROPERTIES TIMEOUT 120)
# Every command in README.md and docs/*.md works as the page says (issue 22 section 4): the quick
# mode (runs dry, one-case runs that a page reads for real); make test-docs runs every one for real.
add_test(NAME docs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/docs)
set_tests_properties(docs PROPERTIES TIMEOUT 300)
add_test(NAME explain COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/explain.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/explain
  ${CMAKE_CURRENT_SOURCE_DIR}/defects)
add_test(NAME golden COMMAND ${TB_BIN} golden)
# gl and vk here; gl:compat (the same GLSL on llvmpipe, another profile) and vk:swiftshader in make conformance
add_test(NAME negative_controls COMMAND test_negative gl vk)
set_tests_properties(negative_controls PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME conformance COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/conformance.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/conformance)
set_tests_properties(conformance negative_controls PROPERTIES TIMEOUT 600)
add_test(NAME gl_versions COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/gl_versions.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/gl_versions)
add_test(NAME texenv_match COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/texenv_match.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/texenv_match)
set_tests_properties(texenv_match PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME inputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/inputs.sh ${TB_BIN} ${TB_ASSET_DIR} ${CMAKE_CURRENT_BINARY_DIR}/inputs)
set_tests_properties(inputs PROPERTIES TIMEOUT 300)
# Bad user files and option combinations refused before the first case (issue 21 section 3).
add_test(NAME bad_inputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.sh ${TB_BIN} ${TB_ASSET_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
set_tests_properties(bad_inputs PROPERTIES TIMEOUT 120)
add_test(NAME mipmaps COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mipmaps.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/mipmaps ${TB_ASSET_DIR})
set_tests_properties(mipmaps PROPERTIES TIMEOUT 300)

# The reference's sampling against a plain second implementation on random
# inputs (tests/ref_plain.c; scripts/bench_sample_diff.sh runs it at length),
# and the environment-map examples of SPEC.md.
tb_test(test_sample_diff)
target_sources(test_sample_diff PRIVATE ref_plain.c)
tb_test(test_spheremap)
add_test(NAME sample_diff COMMAND test_sample_diff)
add_test(NAME spheremap COMMAND test_spheremap)

# Level ranges (issue 6): base/max level and min/max LOD take effect on
# every backend that starts, and the reference agrees.
tb_test(test_levels)
foreach(be null gl vk)
  add_test(NAME levels_${be} COMMAND test_levels ${be})
  set_tests_properties(levels_${be} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Suites (issue 6): no reference image of the default or the full suite is
# flat. The full suite's conformance (gl, gl:egl, vk, vk:swiftshader) is `make
# conformance`, outside make test (it takes minutes); make test runs the
# default suite on SwiftShader (a second Vulkan device: vk:swiftshader),
# conformance only (skipped without Debian's chromium).
tb_test(test_flat)
add_test(NAME flat_references COMMAND test_flat)
set_tests_properties(flat_references PROPERTIES TIMEOUT 300)
add_test(NAME conformance_swiftshader COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/conformance.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/conformance_swiftshader default vk:swiftshader --no-quality)
# the longest tests first (ctest -j runs the highest COST first), so that
# make test's wall time is not a long test started last
set_tests_properties(conformance_swiftshader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 COST 1000)
set_tests_properties(flat_references PROPERTIES COST 900)

# texenv's RGB cases fail on a device that samples an RGB texture's stored
# alpha (a planted shader defect, tests/defects/texenv_alpha) and pass without.
add_test(NAME texenv_rgb_alpha COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/texenv_rgb_alpha.sh ${TB_BIN}
  ${CMAKE_CURRENT_SOURCE_DIR}/defects/texenv_alpha ${CMAKE_CURRENT_BINARY_DIR}/texenv_rgb_alpha)
set_tests_properties(texenv_rgb_alpha PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Not a test: the cost of the reference and the verifier per case
# (scripts/bench_check.sh).
tb_test(bench_check)

# Meshes, cameras and math (issue 7): every mesh's counts, normals,
# tangents and handedness against its texture-coordinate derivatives,
# winding and watertightness; the matrix and camera identities.
tb_test(test_mesh)
add_test(NAME mesh COMMAND test_mesh)

# One validation layer (issue 7): each misuse of the render interface fails
# with the same message on every backend, and the device recovers.
tb_test(test_misuse)
foreach(be null gl gl:compat gl:egl vk)
  string(REPLACE ":" "_" tname ${be})
  add_test(NAME misuse_${tname} COMMAND test_misuse ${be})
  set_tests_properties(misuse_${tname} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# One culling and one depth behaviour on every backend and in the reference.
tb_test(test_cull)
foreach(be null gl gl:compat vk)
  string(REPLACE ":" "_" tname ${be})
  add_test(NAME cull_${tname} COMMAND test_cull ${be})
  set_tests_properties(cull_${tname} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Typed options (issue 7): every technique's option table, every allowed
# value and every case of both suites through prepare; misspelt names and
# mismatched reads abort; case names as before.
tb_test(test_options)
add_test(NAME options COMMAND test_options)

# The hidden lit_torus technique (issue 7): a two-pass lit, normal-mapped,
# reflecting torus conformant on gl and vk; its planted shading defects FAIL.
add_test(NAME lit_torus COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/lit_torus.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/lit_torus)
set_tests_properties(lit_torus PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Image quality metrics (issue 8): PSNR, SSIM and LDR-FLIP against closed
# forms, orderings and a plain 2D FLIP; SSIM against scikit-image
# (/usr/bin/python3 with python3-skimage).
tb_test(test_quality)
add_test(NAME quality COMMAND test_quality)
add_test(NAME quality_ssim_skimage COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ssim_skimage.sh $<TARGET_FILE:test_quality>
  ${CMAKE_CURRENT_BINARY_DIR}/ssim_skimage)

# The ideal image's parts and the anisotropy verdict's band rule (issue 8);
# quality figures on every case, their ordering on the floor, and the
# verdict against a planted aliasing filter on gl and vk.
tb_test(test_ideal)
add_test(NAME ideal COMMAND test_ideal)
# one ideal per family scene (the run's cache shares it between variants)
tb_test(test_ideal_scene)
add_test(NAME ideal_scene COMMAND test_ideal_scene)
# the reference's rows cut into bands (threads) give the same target
tb_test(test_bands)
add_test(NAME ref_bands COMMAND test_bands)
# the reference's BC1-BC5 decoders against libsquish's (issue 24), on random
# blocks; scripts/bc_differential.sh runs millions
find_library(TB_SQUISH squish REQUIRED)
tb_test(test_bc)
target_sources(test_bc PRIVATE squish_shim.cpp)
target_link_libraries(test_bc PRIVATE ${TB_SQUISH})
add_test(NAME bc_decoders COMMAND test_bc)
add_test(NAME quality_order COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/quality.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/quality_order ${CMAKE_CURRENT_SOURCE_DIR}/defects)
set_tests_properties(quality_order PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The environment-mapping scene (issue 9): the environment function, the
# cube faces and sphere map made from it, sphere and torus hits, the
# ray-traced ideal and its time.
tb_test(test_envscene)
add_test(NAME envscene COMMAND test_envscene)

# The scene of the dynamic cube map: face cameras against Table 8.19, the
# reference's faces against the environment cube, the balls' motion.
tb_test(test_dynscene)
add_test(NAME dynscene COMMAND test_dynscene)

# Dynamic cube environment mapping (issue 9): the default cases with their
# faces, mip chains, schedule, ops and the face-size sweep; the planted
# wrong up vector and stale face; an animated ideal per frame.
add_test(NAME cem_dynamic COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cem_dynamic.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/cem_dynamic)
set_tests_properties(cem_dynamic PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Static cube environment mapping (issue 9): the default cases, planted
# faults, a user's six faces and every bad set, on gl and vk.
add_test(NAME cem_static COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cem_static.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/cem_static ${TB_ASSET_DIR})
set_tests_properties(cem_static PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Sphere environment mapping (issue 9): the default cases with their
# quality, SEM's view dependence measured, the factor-2 slip planted.
add_test(NAME sem COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sem.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/sem)
set_tests_properties(sem PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Bump mapping (issue 10): the default cases with their quality against
# the ray-cast true surface, world space against tangent space, the six
# planted shading faults, the shipped maps as user maps, bad map files.
add_test(NAME bump COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bump.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/bump
  ${TB_ASSET_DIR})
set_tests_properties(bump PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Bump mapping's relief (issue 10): the height field's values, period and
# derivatives, the baked maps at known texels, the torus's texture
# coordinates, the ray-cast true surface on flat fields.
tb_test(test_relief)
add_test(NAME relief COMMAND test_relief)

# The interval twins of the lit shaders (issue 20, section 4): bump's and
# lit_torus's fs_interval against their point shaders on seeded random
# inputs (containment at points and over boxes, width against the sampled
# range), each property failing on a planted defect.
tb_test(test_twins)
add_test(NAME twins COMMAND test_twins)
set_tests_properties(twins PROPERTIES TIMEOUT 120)

# texbench caps (issue 11): limits, features and probed formats per backend,
# the techniques that pass from results, --compare between two devices.
add_test(NAME caps COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/caps.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/caps)
set_tests_properties(caps PROPERTIES TIMEOUT 120)

# Two Vulkan devices in one run (issue 20): vk:DEVICE, SwiftShader's ICD
# added (or not, when the user restricts the loader), the default pick,
# the columns in results, reports, expectations and shards.
add_test(NAME vk_devices COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vk_devices.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/vk_devices)
set_tests_properties(vk_devices PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

# texbench recommend (issue 11) on results with known costs and qualities.
add_test(NAME recommend COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/recommend.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/recommend)
set_tests_properties(recommend PROPERTIES TIMEOUT 60)

# Reports (issue 11): JUnit, CSV and Markdown parsed back against a run with
# planted statuses, two results files, bad files; then the HTML report in
# headless Chromium (the screenshot stays in report/report.png).
add_test(NAME report COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/report)
add_test(NAME report_browser COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh ${CMAKE_CURRENT_BINARY_DIR}/report)
set_tests_properties(report PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 FIXTURES_SETUP report_run)
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 FIXTURES_REQUIRED report_run)

# The rooms' include rule (issue 22): scripts/rooms.py finds no forbidden include, and a planted one
# does not build (each room's library sees only its room and those below).
add_test(NAME rooms COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rooms.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rooms)
# What a run prints: a line per case for a CI log, the verdicts, the table (issue 21).
add_test(NAME output COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/output.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/output)
set_tests_properties(output PROPERTIES TIMEOUT 120)
# The runner's failure paths, planted (a failing fork and realloc through an
# LD_PRELOAD shim, a device broken by a crash, SIGTERM at random moments).
add_library(tb_fault_shim SHARED fault_shim.c)
target_compile_options(tb_fault_shim PRIVATE ${TB_TEST_FLAGS})
target_link_libraries(tb_fault_shim PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME runner_faults COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/runner_faults.sh ${TB_BIN}
  $<TARGET_FILE:tb_fault_shim> ${CMAKE_CURRENT_BINARY_DIR}/runner_faults)
set_tests_properties(runner_faults PROPERTIES TIMEOUT 180)

# A run stopped by SIGTERM or SIGINT (issue 13): the finished cases kept in
# results.json with "interrupted": true, exit status 143 or 130.
add_test(NAME interrupt COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/interrupt)
set_tests_properties(interrupt PROPERTIES TIMEOUT 120)

# A write that fails mid-run (issue 13): under ulimit -f the file is named,
# results.jsonl keeps whole lines, every case still runs.
add_test(NAME diskfull COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/diskfull.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/diskfull)
set_tests_properties(diskfull PROPERTIES TIMEOUT 60)

# A hang or a crash costs only its case, on gl and vk (issue 13).
add_test(NAME isolation COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/isolation.sh ${TB_BIN}
  ${CMAKE_CURRENT_BINARY_DIR}/isolation)
set_tests_properties(isolation PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# --debug (issue 13): the default suite gives no validation or KHR_debug
# message on gl and vk; a planted API misuse reaches the case's status.
add_test(NAME debug COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/debug.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/debug)
set_tests_properties(debug PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# texbench compare and ab (issue 12, sections 1 and 2): the statistics
# against known values (Mann-Whitney, Holm, the bootstrap's coverage);
# compare on planted changes and bad files; ab's rounds on one case.
tb_test(test_significance)
add_test(NAME compare_stats COMMAND test_significance)
add_test(NAME compare COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/compare.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/compare)
set_tests_properties(compare PROPERTIES TIMEOUT 120)
add_test(NAME ab COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ab.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/ab)
set_tests_properties(ab PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# A busy machine is said, not measured (issue 21, section 5): a case timed
# while busy loops hold the cores is "stable": false with the reason, compare
# and ab call it unknown; on the idle machine it is not busy. Alone: the idle
# half needs the cores to itself (skipped when other work never leaves them).
add_test(NAME busy COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/busy.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/busy)
set_tests_properties(busy PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 120)

# Expectations, flakes and shards (issue 12): the file parser, the marks
# and the shards in one process; then end to end on the null backend.
tb_test(test_expect)
add_test(NAME expect_units COMMAND test_expect)
add_test(NAME expect COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/expect)
add_test(NAME shard COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/shard.sh ${TB_BIN} ${CMAKE_CURRENT_BINARY_DIR}/shard)
set_tests_properties(expect shard PROPERTIES TIMEOUT 120)
