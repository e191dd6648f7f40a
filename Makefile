# texbench: the README's two commands.
#   make run   - set-up, build, run the default suite (gl, vk; fixed function on gl:compat),
#                write the report (report.html, junit.xml, results.csv, summary.md) beside results.json
#   make test  - set-up, build, run every test
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DTB_WERROR=ON
RUN_ARGS ?=

.PHONY: all setup build run test clean

all: build

setup:
	@sh scripts/setup.sh

$(BUILD)/CMakeCache.txt: | setup
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: setup $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/texbench run --backend gl,vk,gl:compat --out $(BUILD)/results --report $(BUILD)/results $(RUN_ARGS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
