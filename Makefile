# Thin driver: install missing Debian packages, configure, build, run CTest.
BUILD ?= build
JOBS  ?= 2
BENCH_CASE ?= cases/swing.ini
CMAKE_ARGS ?= -DCMAKE_BUILD_TYPE=Release
export FF_LOADPATH ?= /usr/lib/freefem++

.PHONY: all deps configure build test validate bench nightly paper reference baseline-update clean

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

# The nightly study: default suite, variants, ladders with their order checks, the FEM golds
# regenerated (label regen, on its own core: the swing study is ~35 min of one); then reports/nightly/<date>-<hash>/, reports/history.csv, the baseline check, trends.
nightly: build
	@t0=$$(date +%s); rc=0; b=$(abspath $(BUILD)); \
	  ( cd $$b && ctest -L regen --output-on-failure --output-log $$b/regen.log >/dev/null 2>&1; echo $$? >$$b/regen.rc ) & \
	  ( cd $$b && ctest -L 'quick|nightly|paper' -LE 'long|regen' -j $$(( $(JOBS) > 1 ? $(JOBS) - 1 : 1 )) --output-on-failure ) || rc=$$?; \
	  wait; grep -E 'Passed|Failed|gold-check' $$b/regen.log || true; [ "$$(cat $$b/regen.rc)" = 0 ] || rc=1; \
	  validate/sph-collect nightly --build $(BUILD) --reports reports --source . || rc=$$?; \
	  echo "make nightly: $$(( $$(date +%s) - t0 )) s wall, exit $$rc"; exit $$rc

# Rewrites reports/baseline.json from the latest nightly: shows the diff; YES=1 writes it.
baseline-update:
	@n=$$(ls -d reports/nightly/*/ 2>/dev/null | grep -v '\.tmp/$$' | sort | tail -1); \
	  [ -n "$$n" ] || { echo "baseline-update: no reports/nightly/* yet (make nightly)"; exit 1; }; \
	  validate/sph-baseline --nightly $$n --baseline reports/baseline.json $(if $(YES),--yes,)

reference: build
	@cmake --build $(BUILD) --target fem_gold
	@cmake --build $(BUILD) --target fem_gold_maxwell

# The variants study and the refinement ladders; their tables in reports/paper/.
paper: build
	@rc=0; cd $(BUILD) && ctest -L paper -j $(JOBS) --output-on-failure || rc=$$?; cd $(CURDIR); \
	  validate/sph-collect paper --build $(BUILD) --reports reports || rc=$$?; exit $$rc

clean:
	rm -rf $(BUILD)
