# cylhon: thin wrapper over CMake + Ninja. `make test` and `make reproduce` install what they need.
#   make            build (Release) into build/
#   make deps       install the Debian packages (scripts/install_deps.sh; idempotent)
#   make test       deps -> build -> ctest (all labels); SANITIZE=address,undefined for a sanitizer build
#   make reproduce  the main job: every paper table/figure into results/ (JOBS=N steps at a time; default:
#                   the cores)
#   make bench      build and run the Google Benchmark programs (bench/)
#   make clean      remove the build folders
SHELL := /bin/bash
SANITIZE ?=
BUILD ?= $(if $(SANITIZE),build-sanitize,build)
CMAKE_FLAGS ?=
CTEST_FLAGS ?=
NPROC := $(shell nproc 2>/dev/null || echo 2)
JOBS ?= $(NPROC)

.PHONY: all build deps test reproduce bench clean

all: build

deps:
	scripts/install_deps.sh

$(BUILD)/build.ninja:
	@command -v cmake >/dev/null && command -v ninja >/dev/null || scripts/install_deps.sh
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(if $(SANITIZE),RelWithDebInfo,Release) \
	  $(if $(SANITIZE),-DCYLHON_SANITIZE=$(SANITIZE)) $(CMAKE_FLAGS)

build: $(BUILD)/build.ninja
	ninja -C $(BUILD) -j$(NPROC)

# Under sanitizers, third-party OpenNI leaks and OpenNI 1.5's new/delete mismatches are not ours.
SANITIZER_ENV := $(if $(SANITIZE),ASAN_OPTIONS=new_delete_type_mismatch=0:alloc_dealloc_mismatch=0$(CI_ASAN_EXTRA) LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp:print_suppressions=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1)

test: deps
	scripts/fetch_assets.sh || echo "warning: asset fetch failed; the real-mesh tests will skip"
	$(MAKE) build
	cd $(BUILD) && $(SANITIZER_ENV) ctest -j$(NPROC) --output-on-failure --timeout 900 $(CTEST_FLAGS)

reproduce: deps
	$(MAKE) build
	scripts/reproduce.sh --build $(BUILD) --jobs $(JOBS)

bench: deps
	$(MAKE) build
	scripts/run_benchmarks.sh $(BUILD)

clean:
	rm -rf build build-sanitize
