# texbench: the README's two commands.
#   make run   - set-up, build, run the default suite on gl and vk, and its fixed-function cases on
#                gl:compat (its other cases are gl's: the same driver and shaders, another profile),
#                write the report (report.html, junit.xml, results.csv, summary.md) beside results.json
#   make test  - set-up, build, run every test (under 5 minutes on 2 cores)
#   make conformance - the full suite's conformance on gl, vk and vk:swiftshader (tests/conformance.sh),
#                      the planted-defect table on vk:swiftshader, and the decision suite's picks
#                      recomputed (tests/picks.py)
BUILD ?= build
# No "make[1]: Entering directory" lines from the sub-makes (cmake --build runs
# make in $(BUILD)): make run's output is the run's.
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DTB_WERROR=ON
RUN_ARGS ?=

.PHONY: all setup build run test test-sanitize conformance test-docs fuzz clean

all: build

setup:
	@sh scripts/setup.sh

$(BUILD)/CMakeCache.txt: | setup
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: setup $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/texbench run --backend 'gl,vk,gl:compat=*.fixed' --out $(BUILD)/results --report $(BUILD)/results $(RUN_ARGS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The full suite (every option combination) on gl, gl:egl, vk and SwiftShader's
# Vulkan (vk:swiftshader, left out where Debian's chromium is absent):
# verdicts only (--no-quality, 3 timed frames), nothing may FAIL; a few
# minutes, so outside make test. CONFORMANCE_BACKENDS picks others.
CONFORMANCE_BACKENDS ?= gl,gl:egl,vk,vk:swiftshader
conformance: build
	sh tests/conformance.sh ./$(BUILD)/texbench $(BUILD)/conformance full $(CONFORMANCE_BACKENDS) --no-quality
	@# the planted defects at the precision edge on gl:compat and on the second
	@# Vulkan device (make test runs them on gl and vk); 77: no SwiftShader here
	./$(BUILD)/tests/test_negative gl:compat
	rc=0; ./$(BUILD)/tests/test_negative vk:swiftshader || rc=$$?; test $$rc -eq 0 -o $$rc -eq 77
	@# the decision suite on the three devices, every pick of its recommendation
	@# recomputed from the results by the stated rule (tests/picks.py)
	./$(BUILD)/texbench choose --size 128x96 --backend gl,vk,vk:swiftshader --trials 1 --out $(BUILD)/choose-check >/dev/null
	python3 tests/picks.py ./$(BUILD)/texbench $(BUILD)/choose-check/results.json

# Every command of README.md and docs/*.md for real (tests/docs.sh full;
# make test runs its quick mode). Several minutes, so outside make test.
test-docs: build
	sh tests/docs.sh ./$(BUILD)/texbench $(BUILD)/docs-full full

# The whole test suite on an AddressSanitizer + UndefinedBehaviorSanitizer
# build (its own folder). Leak checking is off: the GL and Vulkan drivers
# keep allocations to the process's end; any sanitizer report fails the
# process (halt_on_error, UBSan's too); ASan leaves SIGSEGV to the kernel
# (handle_segv=0) so that the planted crash still dies of signal 11 as the
# isolation tests expect.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
test-sanitize: setup
	cmake -S . -B $(SANITIZE_BUILD) $(CMAKE_FLAGS) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		-DCMAKE_C_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
		-DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)"
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && TB_SANITIZE=1 ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:handle_segv=0 \
		UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS)

# libFuzzer targets over the parsers of untrusted input (fuzz/;
# docs/development.md, "Fuzzing"): built with clang in their own folder, tb_core instrumented
# (fuzzer-no-link, ASan, UBSan), then each run FUZZ_SECONDS under nice with
# its figures printed (fuzz/run.sh). The seeds come from the normal build's
# assets and a null run (fuzz/mkseeds.sh), so that build comes first.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= image params cli results rules cube_faces
FUZZ_FLAGS = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
fuzz: build
	@sh scripts/setup.sh fuzz
	cmake -S . -B $(FUZZ_BUILD) -DTB_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
		-DCMAKE_C_FLAGS="$(FUZZ_FLAGS)" -DCMAKE_CXX_FLAGS="$(FUZZ_FLAGS)" \
		-DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	sh fuzz/mkseeds.sh $(FUZZ_BUILD)/seeds $(BUILD)/assets $(BUILD)/texbench
	sh fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

clean:
	rm -rf $(BUILD)
