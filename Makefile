# Thin driver: install missing Debian packages, configure, build, run CTest.
BUILD ?= build
JOBS  ?= 2
BENCH_CASE ?= cases/swing.ini
CMAKE_ARGS ?= -DCMAKE_BUILD_TYPE=Release
export FF_LOADPATH ?= /usr/lib/freefem++

.PHONY: all deps configure build test validate bench nightly paper reference clean

all: build

deps:
	@bash tools/install-deps

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Unit tests and short runs (CTest labels unit and short).
test: build
	@cd $(BUILD) && ctest -L 'unit|short' -j $(JOBS) --output-on-failure

# The default validation suite (label quick) and its report.
validate: build
	@cd $(BUILD) && ctest -L quick -j $(JOBS) --output-on-failure

bench: build
	@$(BUILD)/solver/sph_bench $(BENCH_CASE)
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 441 1681 6561 --budget 4e6 --set sph.deformation=rate
	@cd $(BUILD) && t0=$$(date +%s.%N) && ctest -L quick -j $(JOBS) >suite-bench.log 2>&1; rc=$$?; \
	  t1=$$(date +%s.%N); echo "default suite (ctest -L quick, FEM cache as it is): $$(awk -v a=$$t0 -v b=$$t1 "BEGIN{printf \"%.1f\", b - a}") s wall, exit $$rc"

nightly: build
	@cd $(BUILD) && ctest -L 'quick|nightly' -j $(JOBS) --output-on-failure

reference: build
	@cmake --build $(BUILD) --target fem_gold
	@cmake --build $(BUILD) --target fem_gold_maxwell

paper: build
	@cd $(BUILD) && ctest -L paper -j $(JOBS) --output-on-failure

clean:
	rm -rf $(BUILD)
