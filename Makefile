# Thin driver: install missing Debian packages, configure, build, run CTest.
BUILD ?= build
JOBS  ?= 2
BENCH_CASE ?= cases/swing.ini
# each bench configuration this many times, interleaved: the fastest run and the median (sph_bench --repeat)
BENCH_REPEAT ?= 3
CMAKE_ARGS ?= -DCMAKE_BUILD_TYPE=Release
# make validate RUNS="CASE.ini:RUN.csv[:NAME] ...": runs of other codes graded in the report (README)
RUNS ?=
override CMAKE_ARGS += "-DSPH_GRADE_RUNS=$(RUNS)"
export FF_LOADPATH ?= /usr/lib/freefem++

.PHONY: all deps configure build test validate bench nightly paper reference baseline-update sanitize fuzz clean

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

# The default validation suite (label quick) and its report; with RUNS, those runs graded beside it.
validate: build
	@cd $(BUILD) && ctest -L quick -j $(JOBS) --output-on-failure

bench: build
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 441 1681 6561 25921 --repeat $(BENCH_REPEAT)
	@echo "# what two cores give to independent work: two one-thread runs at once against one alone"
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 1681 6561 25921 --operator auto --threads 1 --processes 2 --repeat $(BENCH_REPEAT)
	@echo "# one million particles, the lattice path, one thread: the memory figure"
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 1002001 --budget 2e7 --operator auto --threads 1
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 441 1681 6561 --budget 4e6 --set sph.deformation=rate --ratio --repeat $(BENCH_REPEAT)
	@echo "# the rate form with the current kernels of each step's first right-hand side serving its others"
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 441 1681 6561 --budget 4e6 --set sph.deformation=rate --ratio --set sph.rate_kernels=step --repeat $(BENCH_REPEAT)
	@echo "# the same with the variants table's corner band (0.13 of the side, h following J), robust to T = 5"
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 441 1681 6561 25921 --budget 4e6 --set sph.deformation=rate --ratio \
	  --set sph.rate_kernels=step --set sph.smoothing=volume --set sph.referential_band=0.13 \
	  --set sph.referential_band_unit=length --repeat $(BENCH_REPEAT)
	@$(BUILD)/solver/sph_bench $(BENCH_CASE) 441 1681 6561 --budget 4e6 --set sph.deformation=updated --ratio --repeat $(BENCH_REPEAT)
	@cd $(BUILD) && t0=$$(date +%s.%N) && ctest -L quick -j $(JOBS) >suite-bench.log 2>&1; rc=$$?; \
	  t1=$$(date +%s.%N); echo "default suite (ctest -L quick, FEM cache as it is): $$(awk -v a=$$t0 -v b=$$t1 "BEGIN{printf \"%.1f\", b - a}") s wall, exit $$rc"

# The nightly study: default suite, variants, ladders with their order checks, the FEM golds
# regenerated (label regen, on its own core: the swing study is ~35 min of one); then reports/nightly/<date>-<hash>/, reports/history.csv, the baseline check, trends,
# reports/nightly/index.html checked in chromium (installed here: the nightly label's browser tests need it);
# then three minutes of fuzzing per fuzz target (make fuzz).
nightly: build
	@bash tools/install-deps chromium
	@t0=$$(date +%s); rc=0; b=$(abspath $(BUILD)); \
	  ( cd $$b && ctest -L regen --output-on-failure --output-log $$b/regen.log >/dev/null 2>&1; echo $$? >$$b/regen.rc ) & \
	  ( cd $$b && ctest -L 'quick|nightly|paper' -LE 'long|regen' -j $$(( $(JOBS) > 1 ? $(JOBS) - 1 : 1 )) --output-on-failure ) || rc=$$?; \
	  wait; grep -E 'Passed|Failed|gold-check' $$b/regen.log || true; [ "$$(cat $$b/regen.rc)" = 0 ] || rc=1; \
	  validate/sph-collect nightly --build $(BUILD) --reports reports --source . || rc=$$?; \
	  validate/sph-html-check reports/nightly/index.html --browser chromium || rc=1; \
	  $(MAKE) --no-print-directory fuzz FUZZ_SECONDS=180 || rc=1; \
	  echo "make nightly: $$(( $$(date +%s) - t0 )) s wall, exit $$rc"; exit $$rc

# Rewrites reports/baseline.json from the latest nightly: shows the diff; YES=1 writes it.
baseline-update:
	@n=$$(ls -d reports/nightly/*/ 2>/dev/null | grep -v '\.tmp/$$' | sort | tail -1); \
	  [ -n "$$n" ] || { echo "baseline-update: no reports/nightly/* yet (make nightly)"; exit 1; }; \
	  validate/sph-baseline --nightly $$n --baseline reports/baseline.json $(if $(YES),--yes,)

reference: build
	@reference/regenerate $(BUILD)

# The variants study and the refinement ladders; their tables in reports/paper/.
paper: build
	@rc=0; cd $(BUILD) && ctest -L paper -j $(JOBS) --output-on-failure || rc=$$?; cd $(CURDIR); \
	  validate/sph-collect paper --build $(BUILD) --reports reports || rc=$$?; exit $$rc

# The unit tests and short runs built with clang's AddressSanitizer and UndefinedBehaviorSanitizer,
# leaks included (suppressions, each with its reason: tools/lsan.supp); own build directory.
SAN_BUILD ?= build-sanitize
SAN_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
sanitize: deps
	@bash tools/install-deps clang
	@cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
	  "-DCMAKE_C_FLAGS=$(SAN_FLAGS)" "-DCMAKE_EXE_LINKER_FLAGS=$(SAN_FLAGS)" >/dev/null
	@cmake --build $(SAN_BUILD) -j $(JOBS)
	@cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 LSAN_OPTIONS=suppressions=$(CURDIR)/tools/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest -L 'unit|short' -j $(JOBS) --output-on-failure

# libFuzzer on the case parser and the command line (fuzz/) for FUZZ_SECONDS each; a failing input is
# kept in fuzz/regress/<target>/, replayed from then on by the unit test fuzz.<target>.regress.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
fuzz: deps
	@bash tools/install-deps clang
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DSPH_FUZZ=ON \
	  "-DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" \
	  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_case fuzz_cli
	@LSAN_OPTIONS=suppressions=$(CURDIR)/tools/lsan.supp:print_suppressions=0 tools/run-fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD)
