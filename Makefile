# socnav: the two quick-start commands and a few helpers. Every target installs what it needs.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: deps build test demo clean fuzz sanitize

deps:
	scripts/install-deps

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS) $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

demo: build
	scripts/demo

# libFuzzer runs of every loader (tests/fuzz/, docs/testing.md): clang's -fsanitize=fuzzer with
# ASan + UBSan, in build-fuzz/. FUZZ_RUNS inputs per target, or FUZZ_TIME s, whichever first;
# FUZZ_TARGETS picks some. Crashes land in build-fuzz/findings/<target>/.
FUZZ_BUILD ?= build-fuzz
FUZZ_TARGETS ?= scenario suite tracks trajectory safetensors config tokenizer action http
FUZZ_RUNS ?= 1000000
FUZZ_TIME ?= 600
FUZZ_JOBS ?= 1
fuzz: deps
	CC=clang CXX=clang++ cmake -S tests/fuzz -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=None
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	tests/fuzz/run-fuzz $(FUZZ_BUILD) $(FUZZ_RUNS) $(FUZZ_TIME) $(FUZZ_TARGETS)

# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (GCC), in build-asan/.
# What Mesa and fontconfig keep until exit is not reported (tests/sanitize/lsan.supp). The SentencePiece test is left
# out: its shim is dlmopen()ed into a second link namespace, where a second ASan runtime cannot
# start ("shadow memory range interleaves"). Figures in docs/testing.md.
ASAN_BUILD ?= build-asan
SANITIZE_FLAGS ?= -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSOCNAV_BUILD_BENCH=OFF \
	  "-DCMAKE_C_FLAGS=$(SANITIZE_FLAGS)" "-DCMAKE_CXX_FLAGS=$(SANITIZE_FLAGS)" \
	  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
	  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
	  "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined" \
	  $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_odr_violation=0 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  GTEST_FILTER=-TokenizerTest.SentencePieceModelTrainedHere \
	  ctest --output-on-failure -j $(JOBS) --timeout 3600

clean:
	rm -rf $(BUILD)
