# ptsim - thin wrapper over CMake/CTest. Quick start: `make demo`, `make test`.
#   make build     configure and build (build/, -O2, warnings as errors)
#   make demo      the main job on the shipped default vehicle
#   make test      the whole suite, once normally and once under ASan + UBSan
#   make bench     benchmarks (never part of make test); results in bench/RESULTS.md
#   make fuzz      build the libFuzzer targets with clang and fuzz each for FUZZ_SECONDS
#   make install   library, headers, pkg-config file and CMake package (PREFIX=/usr/local)

PREFIX ?= /usr/local
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
FUZZ_SECONDS ?= 60
BUILD := build
ASAN := build-asan
CMAKE_FLAGS := -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG" -DPTSIM_WERROR=ON

.PHONY: all build deps deps-test demo test test-normal test-asan bench fuzz install clean

all: build

deps:
	@sh scripts/deps.sh build

deps-test:
	@sh scripts/deps.sh test

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS) -DCMAKE_INSTALL_PREFIX=$(PREFIX)

$(ASAN)/CMakeCache.txt:
	cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPTSIM_WERROR=ON -DPTSIM_SANITIZE=ON -DPTSIM_BENCH=OFF

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@sh scripts/demo.sh $(BUILD)/ptsim

# reconfigure: a tree first configured by `make build` (no cmocka then) gains its tests
test-normal: deps-test $(BUILD)/CMakeCache.txt
	cmake -S . -B $(BUILD) >/dev/null
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure --no-tests=error -j $(JOBS)

test-asan: deps-test $(ASAN)/CMakeCache.txt
	cmake -S . -B $(ASAN) >/dev/null
	cmake --build $(ASAN) -j $(JOBS)
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  ctest --output-on-failure --no-tests=error -j $(JOBS)

test: test-normal test-asan
	@echo "make test: both builds passed (normal -O2 with warnings as errors, and ASan + UBSan)"

bench: build
	cmake --build $(BUILD) -j $(JOBS) --target benchmarks
	sh bench/run.sh $(BUILD)

fuzz:
	@sh scripts/deps.sh fuzz
	cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DPTSIM_FUZZ=ON -DPTSIM_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
	cmake --build build-fuzz -j $(JOBS)
	sh tests/fuzz/run.sh build-fuzz $(FUZZ_SECONDS)

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD) $(ASAN) build-fuzz
