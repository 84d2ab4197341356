# selfcal - one entry point. `make help` lists the targets.
#
# Variables:
#   SC_REAL=double|float   real type of the library (default double on the host)
#   SAN=1                  build and test with ASan + UBSan
#   CROSS_COMPILE=arm-none-eabi-   cross toolchain prefix (target builds)
#   BUILD=dir              build directory (default build/<real>[-san])
#   PREFIX=/usr/local      install prefix

SC_REAL ?= double
SAN ?= 0
PREFIX ?= /usr/local
CROSS_COMPILE ?=

ifeq ($(SC_REAL),double)
  REAL_DEF := -DSC_REAL_DOUBLE=1
else ifeq ($(SC_REAL),float)
  REAL_DEF := -DSC_REAL_DOUBLE=0
else
  $(error SC_REAL must be double or float, not '$(SC_REAL)')
endif

ifeq ($(SAN),1)
  BUILD ?= build/$(SC_REAL)-san
  SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
else
  BUILD ?= build/$(SC_REAL)
  SANFLAGS :=
endif

CC := $(CROSS_COMPILE)gcc
AR := $(CROSS_COMPILE)ar

OPT ?= -O2
# The library builds with the strictest flags; tests and tools are relaxed.
STRICT := -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion \
          -Wshadow -Werror
RELAXED := -std=c99 -Wall -Wextra -Wno-unused-parameter -Wno-sign-compare
CPPFLAGS_LIB := -Ilib/include $(REAL_DEF) $(EXTRA_DEFS)
CFLAGS_COMMON := $(OPT) -g $(SANFLAGS)
LDFLAGS_COMMON := $(SANFLAGS)

LIB_SRC := $(wildcard lib/src/*.c)
LIB_OBJ := $(patsubst lib/src/%.c,$(BUILD)/lib/%.o,$(LIB_SRC))
# The dense reference operations the tests and tools verify against
# (lib/ref): in the host library, never in the firmware's.
REF_SRC := $(wildcard lib/ref/*.c)
REF_OBJ := $(patsubst lib/ref/%.c,$(BUILD)/ref/%.o,$(REF_SRC))
LIB_A := $(BUILD)/libselfcal.a

# The truth simulator (tools/sim, double precision) is shared by the tests,
# the benchmarks and the generator; test support code lives in tests/support.
SIM_SRC := $(wildcard tools/sim/*.c)
SIM_OBJ := $(patsubst tools/sim/%.c,$(BUILD)/sim/%.o,$(SIM_SRC))
TEST_SUPPORT_SRC := $(wildcard tests/support/*.c)
TEST_SUPPORT_OBJ := $(patsubst tests/support/%.c,$(BUILD)/tests/support/%.o,$(TEST_SUPPORT_SRC)) $(SIM_OBJ)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))

# What a firmware includes: the API, its options and types, the result
# store, and the port it implements. The other headers in lib/include are
# the library's parts (and sc_instance.h, the inspection header of the
# verification tools): not installed.
PUBLIC_HEADERS := lib/include/sc_calib.h lib/include/sc_config.h lib/include/sc_types.h \
                  lib/include/sc_store.h port/sc_port.h

BENCH_SRC := $(wildcard bench/bench_*.c)
BENCH_BIN := $(patsubst bench/%.c,$(BUILD)/bench/%,$(BENCH_SRC))

.PHONY: valgrind all lib tests test bench bench-baseline size demo demo-real target target-test target-check target-size target-bench install clean help prereqs report golden

all: lib tests

lib: $(LIB_A)

$(BUILD)/lib/%.o: lib/src/%.c $(wildcard lib/include/*.h) $(wildcard lib/src/*.h) | $(BUILD)/lib
	$(CC) $(CPPFLAGS_LIB) $(STRICT) $(CFLAGS_COMMON) -c $< -o $@

$(BUILD)/ref/%.o: lib/ref/%.c $(wildcard lib/include/*.h) $(wildcard lib/src/*.h) | $(BUILD)/ref
	$(CC) $(CPPFLAGS_LIB) -Ilib/src $(STRICT) $(CFLAGS_COMMON) -c $< -o $@

$(LIB_A): $(LIB_OBJ) $(REF_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD)/sim/%.o: tools/sim/%.c $(wildcard tools/sim/*.h) $(wildcard lib/include/*.h) | $(BUILD)/sim
	$(CC) $(CPPFLAGS_LIB) -Itools/sim $(RELAXED) -Wconversion -Wshadow $(CFLAGS_COMMON) -c $< -o $@

$(BUILD)/tests/support/%.o: tests/support/%.c $(wildcard tests/support/*.h) $(wildcard lib/include/*.h) | $(BUILD)/tests/support
	$(CC) $(CPPFLAGS_LIB) -Itests/support -Itools/sim $(RELAXED) $(CFLAGS_COMMON) -c $< -o $@

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT_OBJ) $(LIB_A) $(wildcard tests/support/*.h) | $(BUILD)/tests/support
	$(CC) $(CPPFLAGS_LIB) -Itests/support -Itools/sim $(RELAXED) $(CFLAGS_COMMON) $< $(TEST_SUPPORT_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -lm -o $@

$(BUILD)/bench/%: bench/%.c $(wildcard bench/*.h) $(TEST_SUPPORT_OBJ) $(LIB_A) | $(BUILD)/bench
	$(CC) $(CPPFLAGS_LIB) -Itests/support -Itools/sim $(RELAXED) $(CFLAGS_COMMON) $< $(TEST_SUPPORT_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

$(BUILD)/lib $(BUILD)/ref $(BUILD)/tests/support $(BUILD)/bench $(BUILD)/sim:
	mkdir -p $@

tests: $(TEST_BIN) $(BUILD)/tests/test_public_api

# The firmware's view: the public headers alone in a directory of their own.
$(BUILD)/public/.stamp: $(PUBLIC_HEADERS)
	rm -rf $(BUILD)/public && mkdir -p $(BUILD)/public
	cp $(PUBLIC_HEADERS) $(BUILD)/public/
	touch $@
$(BUILD)/tests/test_public_api: tests/public/test_public_api.c $(BUILD)/public/.stamp $(LIB_A) | $(BUILD)/tests/support
	$(CC) -I$(BUILD)/public $(REAL_DEF) $(EXTRA_DEFS) $(RELAXED) $(CFLAGS_COMMON) $< $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -lm -o $@

prereqs:
	@bash scripts/prereqs.sh

# Every suite runs; the last line is "N passed, N failed" over all suites.
test: prereqs
	@$(MAKE) --no-print-directory tests $(EXTRA_TEST_BIN)
	@bash scripts/run_tests.sh $(TEST_BIN) $(BUILD)/tests/test_public_api $(EXTRA_TEST_BIN)

# make bench measures every number of bench/baseline.txt again (host
# callgrind, Cortex-M4F under QEMU, target sizes and stack) into
# $(BENCH_NOW), prints the tables of each step, then the gate
# (scripts/bench_gate.sh): each value beside its baseline with the ratio, and
# the goals of bench/goals.txt (docs/FIRMWARE.md); it fails if a goal is
# missed. make bench-baseline measures the same way and rewrites
# bench/baseline.txt (review the diff, commit it).
BENCH_NOW = $(TARGET_BUILD)/bench/now.txt
BENCH_MEASURE = $(MAKE) --no-print-directory SC_REAL=$(SC_REAL) $(BENCH_BIN) && \
	mkdir -p $(dir $(BENCH_NOW)) && rm -f $(BENCH_NOW) && s=0 && \
	{ SC_BENCH_KV=$(abspath $(BENCH_NOW)) bash scripts/bench.sh $(BUILD) || { s=1; f="$$f bench.sh"; }; } && \
	{ SC_BENCH_KV=$(abspath $(BENCH_NOW)) $(MAKE) --no-print-directory target-bench || { s=1; f="$$f target-bench"; }; } && \
	{ SC_BENCH_KV=$(abspath $(BENCH_NOW)) $(MAKE) --no-print-directory target-size || { s=1; f="$$f target-size"; }; }

bench: prereqs
	@f=""; $(BENCH_MEASURE) && \
	{ bash scripts/bench_gate.sh bench/baseline.txt bench/goals.txt $(BENCH_NOW) || { s=1; f="$$f gate"; }; }; \
	if [ $$s -eq 0 ]; then echo "make bench: PASSED"; else echo "make bench: FAILED:$$f"; fi; exit $$s

bench-baseline: prereqs
	@f=""; $(BENCH_MEASURE); \
	[ $$s -eq 0 ] || echo "bench-baseline: note: a step reported a missed goal or a failure ($$f)"; \
	bash scripts/bench_gate.sh --write bench/baseline.txt $(BENCH_NOW) && git diff --stat -- bench/baseline.txt

# Accuracy table of one simulated experiment:
#   make report GRADE=nav|mems MODE=noisy|ideal SEED=1 PROFILE=self-heating|chamber|single-exp|ramp|constant
GRADE ?= nav
MODE ?= noisy
SEED ?= 1
PROFILE ?= self-heating
report: $(BUILD)/bench/report_accuracy
	@$(BUILD)/bench/report_accuracy $(GRADE) $(MODE) $(SEED) $(PROFILE)

$(BUILD)/bench/report_accuracy: bench/report_accuracy.c $(TEST_SUPPORT_OBJ) $(LIB_A) | $(BUILD)/bench
	$(CC) $(CPPFLAGS_LIB) -Itests/support -Itools/sim $(RELAXED) $(CFLAGS_COMMON) $< $(TEST_SUPPORT_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

# The library's suites under valgrind (memcheck); the end-to-end suites take
# minutes there, so VALGRIND_SUITES selects (default: all but test_calib).
VALGRIND_SUITES ?= $(filter-out $(BUILD)/tests/test_calib,$(TEST_BIN))
valgrind: prereqs
	@$(MAKE) --no-print-directory tests
	@mkdir -p $(BUILD)/valgrind; s=0; for t in $(VALGRIND_SUITES); do \
	    log=$(BUILD)/valgrind/$$(basename $$t).log; \
	    valgrind -q --error-exitcode=9 $$t >/dev/null 2>$$log || { echo "valgrind: $$t failed (see $$log)"; s=1; }; \
	done; [ $$s -eq 0 ] && echo "valgrind: $(words $(VALGRIND_SUITES)) suites clean"; exit $$s

# Rewrites tests/golden/ from the double build (review the diff: it is the
# change indicator of every numerical change).
golden:
	@$(MAKE) --no-print-directory SC_REAL=double build/double/tests/test_calib
	@SC_WRITE_GOLDEN=1 build/double/tests/test_calib >/dev/null 2>&1 || true
	@git diff --stat tests/golden/ || true

size: lib
	@size $(LIB_A) | awk 'NR==1 || /TOTALS/ {print} NR>1 && !/TOTALS/ {t+=$$1; d+=$$2; b+=$$3} END {printf "library total: text %d data %d bss %d bytes\n", t, d, b}' || true
	@$(MAKE) --no-print-directory target-size

# The host toolchain (LCM, generator, host_sim, demo) and the firmware
# target (Cortex-M4F under QEMU) live in their own fragments. They may add
# suites to EXTRA_TEST_BIN (run by `make test` after the library's) and
# define demo, target, target-test.
EXTRA_TEST_BIN :=
include host_sim/host.mk
include tools/import/import.mk
include port/cortex-m4/target.mk
-include tools/covan/covan.mk
-include tests/reliability/reliability.mk

install: lib
	install -d $(DESTDIR)$(PREFIX)/include/selfcal $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 $(PUBLIC_HEADERS) $(DESTDIR)$(PREFIX)/include/selfcal/
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@REALDEF@|$(REAL_DEF)|' lib/selfcal.pc.in \
	    > $(DESTDIR)$(PREFIX)/lib/pkgconfig/selfcal.pc

clean:
	rm -rf build

help:
	@echo "selfcal make targets:"
	@echo "  make              library and test programs (SC_REAL=$(SC_REAL))"
	@echo "  make test         install prerequisites if missing, run every suite"
	@echo "  make demo         generator -> LCM -> host_sim -> report and plot"
	@echo "  make demo-real    a real recording (tests/fixtures/imucal-ferraris) -> sc_import -> host_sim"
	@echo "  make ferraris-page  the same, into docs/FERRARIS.md; make hand-report: --motion hand runs"
	@echo "  make host         sc_gen, host_sim, sc_import; also host-rtf host-accuracy host-golden host-lever"
	@echo "  make bench        every measured number (host and M4 instructions, text, RAM, stack) against"
	@echo "                   bench/baseline.txt with ratios; fails if a goal of bench/goals.txt is missed"
	@echo "  make bench-baseline  measure the same and rewrite bench/baseline.txt"
	@echo "  make size         text/data/bss of libselfcal.a; then target-size"
	@echo "  make report       accuracy table of one simulated run (GRADE= MODE= SEED= PROFILE=)"
	@echo "  make golden       rewrite tests/golden/ from the double build (change indicator)"
	@echo "  make valgrind     the library suites under valgrind memcheck (VALGRIND_SUITES=...)"
	@echo "  make covan        covariance analysis tool; make paper reruns docs/PAPER.md"
	@echo "  make fuzz         libFuzzer harnesses (FUZZ_SECONDS=); make cppcheck; make soak"
	@echo "  make fuzz-long    each harness to FUZZ_LONG_RUNS= executions (FUZZ_LONG_HARNESSES= FUZZ_LONG_SECONDS=)"
	@echo "  make target       Cortex-M4F float32 libselfcal.a, test and bench firmware (build/target)"
	@echo "  make target-test  target-check, then unit/storage/e2e tests under qemu-system-arm"
	@echo "  make target-check no soft double, heap or stdio in the target library (also as linked)"
	@echo "  make target-size  target text/data/bss at -Os and -O2, sizeof(sc_calib_t), stack per entry"
	@echo "  make target-bench host (callgrind) and Cortex-M4F (QEMU) instruction counts, CPU share"
	@echo "  make install      headers, libselfcal.a and selfcal.pc under PREFIX=$(PREFIX)"
	@echo "  make clean        remove build/"
	@echo "Variables: SC_REAL=double|float SAN=1 BUILD=dir PREFIX=dir CROSS_COMPILE=prefix"
