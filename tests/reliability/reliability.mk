# tests/reliability/reliability.mk - reliability: fuzz corpus replay and the
# bad-input matrix (CMocka suites run by `make test`), libFuzzer runs
# (`make fuzz`), static analysis (`make cppcheck`) and the float32 soak
# (`make soak`). Included by the top-level Makefile after host_sim/host.mk
# (uses BUILD, CC, RELAXED, CPPFLAGS_LIB, CFLAGS_COMMON, LDFLAGS_COMMON, LIB_A,
# TEST_SUPPORT_OBJ, and host.mk's HOST_* / HS_OBJ / PORT_HOST_OBJ /
# LCMGEN_OBJ). See docs/RELIABILITY.md.
#
#   make fuzz [FUZZ_SECONDS=15]  each libFuzzer harness for FUZZ_SECONDS (clang)
#   make cppcheck                cppcheck + MISRA addon over lib/ (fails on errors)
#   make soak [SOAK_HOURS=3]     float32 vs double soak, nav and mems (slow)

REL_B := $(BUILD)/reliability
REL_CPPFLAGS := $(CPPFLAGS_LIB) -Itests/support -Itools/sim -Ifuzz
REL_FUZZ := intake checkpoint wire log config

.PHONY: fuzz fuzz-long cppcheck soak

$(REL_B):
	mkdir -p $@

# ---- the corpus replay (plain compiler, -DFUZZ_REPLAY) ----------------------
$(REL_B)/replay_intake.o: fuzz/fuzz_intake.c fuzz/fuzz_common.h $(wildcard lib/include/*.h) | $(REL_B)
	$(CC) $(CPPFLAGS_LIB) -Ifuzz $(RELAXED) $(CFLAGS_COMMON) -DFUZZ_REPLAY \
	    -DFUZZ_ENTRY=fuzz_intake_one -c $< -o $@
$(REL_B)/replay_checkpoint.o: fuzz/fuzz_checkpoint.c fuzz/fuzz_common.h $(wildcard lib/include/*.h) | $(REL_B)
	$(CC) $(CPPFLAGS_LIB) -Ifuzz $(RELAXED) $(CFLAGS_COMMON) -DFUZZ_REPLAY \
	    -DFUZZ_ENTRY=fuzz_checkpoint_one -c $< -o $@
$(REL_B)/replay_config.o: fuzz/fuzz_config.c fuzz/fuzz_common.h $(wildcard lib/include/*.h) | $(REL_B)
	$(CC) $(CPPFLAGS_LIB) -Ifuzz $(RELAXED) $(CFLAGS_COMMON) -DFUZZ_REPLAY \
	    -DFUZZ_ENTRY=fuzz_config_one -c $< -o $@
$(REL_B)/replay_wire.o: fuzz/fuzz_wire.c fuzz/fuzz_common.h $(LCMGEN_DIR)/.stamp | $(REL_B)
	$(CC) $(HOST_CPPFLAGS) -Ifuzz $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) \
	    -DFUZZ_REPLAY -DFUZZ_ENTRY=fuzz_wire_one -c $< -o $@

$(REL_B)/replay_log.o: fuzz/fuzz_log.c fuzz/fuzz_common.h $(LCMGEN_DIR)/.stamp | $(REL_B)
	$(CC) $(HOST_CPPFLAGS) -Ifuzz $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) \
	    -DFUZZ_REPLAY -DFUZZ_ENTRY=fuzz_log_one -c $< -o $@

REL_REPLAY_OBJ := $(patsubst %,$(REL_B)/replay_%.o,$(REL_FUZZ))

$(REL_B)/test_rel_corpus: tests/reliability/test_rel_corpus.c $(REL_REPLAY_OBJ) $(HS_OBJ) \
                          $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(LIB_A) | $(REL_B)
	$(CC) $(REL_CPPFLAGS) $(RELAXED) -D_POSIX_C_SOURCE=200809L -DREL_SAN=$(SAN) $(CFLAGS_COMMON) $< \
	    $(REL_REPLAY_OBJ) $(HS_OBJ) $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -llcm -lm -o $@

# ---- the bad-input matrix ---------------------------------------------------
$(REL_B)/test_rel_matrix: tests/reliability/test_rel_matrix.c $(TEST_SUPPORT_OBJ) $(LIB_A) \
                          $(wildcard tests/support/*.h) | $(REL_B)
	$(CC) $(REL_CPPFLAGS) $(RELAXED) $(CFLAGS_COMMON) $< $(TEST_SUPPORT_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -lm -o $@

EXTRA_TEST_BIN += $(REL_B)/test_rel_corpus $(REL_B)/test_rel_matrix

# ---- libFuzzer (clang) ------------------------------------------------------
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 15
FUZZ_B := build/fuzz
FUZZ_FLAGS := -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_LIB_SRC := $(wildcard lib/src/*.c)
FUZZ_HOST_SRC := $(filter-out host_sim/hs_main.c,$(wildcard host_sim/*.c)) \
                 $(wildcard port/host/sch_*.c) port/host/port_posix.c

# The harness rules, instantiated once per flavour: $(1) the output
# directory, $(2) the compiler flags, $(3) further flags for the library's
# numeric kernels (FUZZ_KERNELS). The library is compiled file by file into
# $(1)/lib/.
define FUZZ_RULES
$(1)/lib/%.o: lib/src/%.c $$(wildcard lib/include/*.h lib/src/*.h)
	@mkdir -p $(1)/lib
	$$(FUZZ_CC) $(2) $$(if $$(filter $$*,$$(FUZZ_KERNELS)),$(3)) -std=c99 -Ilib/include \
	    -DSC_REAL_DOUBLE=1 -c $$< -o $$@
$(1)/fuzz_intake: fuzz/fuzz_intake.c fuzz/fuzz_common.h $$(patsubst lib/src/%.c,$(1)/lib/%.o,$$(FUZZ_LIB_SRC))
	$$(FUZZ_CC) $(2) -Ilib/include -DSC_REAL_DOUBLE=1 -Ifuzz $$< $$(filter %.o,$$^) -lm -o $$@
$(1)/fuzz_checkpoint: fuzz/fuzz_checkpoint.c fuzz/fuzz_common.h $$(patsubst lib/src/%.c,$(1)/lib/%.o,$$(FUZZ_LIB_SRC))
	$$(FUZZ_CC) $(2) -Ilib/include -DSC_REAL_DOUBLE=1 -Ifuzz $$< $$(filter %.o,$$^) -lm -o $$@
$(1)/fuzz_config: fuzz/fuzz_config.c fuzz/fuzz_common.h $$(patsubst lib/src/%.c,$(1)/lib/%.o,$$(FUZZ_LIB_SRC))
	$$(FUZZ_CC) $(2) -Ilib/include -DSC_REAL_DOUBLE=1 -Ifuzz $$< $$(filter %.o,$$^) -lm -o $$@
$(1)/fuzz_checkpoint_semantic: fuzz/fuzz_checkpoint.c fuzz/fuzz_common.h $$(patsubst lib/src/%.c,$(1)/lib/%.o,$$(FUZZ_LIB_SRC))
	$$(FUZZ_CC) $(2) -DFUZZ_CK_SEMANTIC -Ilib/include -DSC_REAL_DOUBLE=1 -Ifuzz $$< \
	    $$(filter %.o,$$^) -lm -o $$@
$(1)/fuzz_wire: fuzz/fuzz_wire.c fuzz/fuzz_common.h $$(patsubst lib/src/%.c,$(1)/lib/%.o,$$(FUZZ_LIB_SRC)) \
                $$(FUZZ_HOST_SRC) $$(LCMGEN_DIR)/.stamp
	$$(FUZZ_CC) $(2) -std=c99 -D_POSIX_C_SOURCE=200809L -Ilib/include -DSC_REAL_DOUBLE=1 \
	    -Ifuzz -Iport -Iport/host -Ihost_sim -Itools/sim -isystem $$(LCMGEN_DIR) $$< $$(filter %.o,$$^) \
	    $$(FUZZ_HOST_SRC) $$(LCMGEN_C) -llcm -lm -o $$@
$(1)/fuzz_log: fuzz/fuzz_log.c fuzz/fuzz_common.h $$(patsubst lib/src/%.c,$(1)/lib/%.o,$$(FUZZ_LIB_SRC)) \
               $$(FUZZ_HOST_SRC) $$(LCMGEN_DIR)/.stamp
	$$(FUZZ_CC) $(2) -std=c99 -D_POSIX_C_SOURCE=200809L -Ilib/include -DSC_REAL_DOUBLE=1 \
	    -Ifuzz -Iport -Iport/host -Ihost_sim -Itools/sim -isystem $$(LCMGEN_DIR) $$< $$(filter %.o,$$^) \
	    $$(FUZZ_HOST_SRC) $$(LCMGEN_C) -llcm -lm -o $$@
endef

# `make fuzz` (CI): FUZZ_FLAGS everywhere. `make fuzz-long`: the same flags
# (-O1, ASan + UBSan, nothing recovers, the same edge coverage) except that
# the library's dense numeric kernels are compiled without libFuzzer's
# comparison tracing (-fno-sanitize-coverage=trace-cmp): their integer
# compares are fixed-dimension loop bounds and the CRC's byte count, and the
# tracing call on every loop iteration was 65-85 % of an execution
# (docs/RELIABILITY.md, "Fuzzing, longer"). Everything else, the harnesses
# and the host code included, keeps trace-cmp.
FUZZ_KERNELS := sc_crc sc_ud sc_model sc_interval sc_strapdown sc_math
FUZZ_LONG_B := $(FUZZ_B)/long
FUZZ_LONG_FLAGS := $(FUZZ_FLAGS)
FUZZ_LONG_KERNEL_FLAGS := -fno-sanitize-coverage=trace-cmp
$(eval $(call FUZZ_RULES,$(FUZZ_B),$(FUZZ_FLAGS),))
$(eval $(call FUZZ_RULES,$(FUZZ_LONG_B),$(FUZZ_LONG_FLAGS),$(FUZZ_LONG_KERNEL_FLAGS)))

# Each harness runs FUZZ_SECONDS on a scratch copy of its committed corpus
# (new inputs go to build/fuzz/corpus-<h>, never into fuzz/corpus); a crash
# is saved as build/fuzz/crash-<h>-* and fails the target. Prints the
# executions per harness and the total.
fuzz: prereqs
	@if ! command -v $(FUZZ_CC) >/dev/null 2>&1; then \
	    echo "make fuzz: $(FUZZ_CC) not found (Debian package clang); skipped"; exit 0; fi; \
	$(MAKE) --no-print-directory $(patsubst %,$(FUZZ_B)/fuzz_%,$(REL_FUZZ)) || exit 1; \
	total=0; st=0; \
	for h in $(REL_FUZZ); do \
	    mkdir -p $(FUZZ_B)/corpus-$$h; \
	    log=$(FUZZ_B)/fuzz-$$h.log; \
	    $(FUZZ_B)/fuzz_$$h -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_B)/crash-$$h- -max_len=8192 \
	        $(FUZZ_B)/corpus-$$h fuzz/corpus/$$h >$$log 2>&1 || st=1; \
	    n=$$(sed -n 's/^stat::number_of_executed_units: *//p' $$log | tail -1); \
	    echo "fuzz_$$h: $${n:-0} executions in $(FUZZ_SECONDS) s, $$(grep -c 'Test unit written' $$log) crash(es)"; \
	    grep -m1 'runtime error\|ERROR: \|invariant violated' $$log | sed 's/^/    /'; \
	    total=$$((total + $${n:-0})); \
	done; \
	echo "fuzz: $$total executions in total"; \
	[ $$st -eq 0 ] || { echo "fuzz: crash(es), see $(FUZZ_B)/fuzz-*.log and $(FUZZ_B)/crash-*"; exit 1; }

# Each harness of FUZZ_LONG_HARNESSES (default all, cheapest first) for at
# least FUZZ_LONG_RUNS executions (default 10 million; issue 13), one after
# the other, with the -O2 build of build/fuzz/long/, on a scratch copy of its
# corpus (build/fuzz/long/corpus-<h>); prints the executions, the time and
# the rate per harness, and fails on a crash or a harness short of the count.
# FUZZ_LONG_SECONDS (default 0: no limit) caps each harness's time, for a
# run that must end by a deadline. Hours on this machine: docs/RELIABILITY.md.
FUZZ_LONG_RUNS ?= 10000000
FUZZ_LONG_SECONDS ?= 0
FUZZ_LONG_HARNESSES ?= wire checkpoint config log intake
fuzz-long: prereqs
	@if ! command -v $(FUZZ_CC) >/dev/null 2>&1; then \
	    echo "make fuzz-long: $(FUZZ_CC) not found (Debian package clang)"; exit 1; fi; \
	$(MAKE) --no-print-directory $(patsubst %,$(FUZZ_LONG_B)/fuzz_%,$(FUZZ_LONG_HARNESSES)) || exit 1; \
	st=0; \
	for h in $(FUZZ_LONG_HARNESSES); do \
	    mkdir -p $(FUZZ_LONG_B)/corpus-$$h; \
	    log=$(FUZZ_LONG_B)/fuzz-long-$$h.log; \
	    t0=$$(date +%s); \
	    $(FUZZ_LONG_B)/fuzz_$$h -runs=$(FUZZ_LONG_RUNS) -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_LONG_B)/crash-$$h- -max_len=8192 -timeout=10 \
	        -max_total_time=$(FUZZ_LONG_SECONDS) \
	        $(FUZZ_LONG_B)/corpus-$$h fuzz/corpus/$$h >$$log 2>&1 || st=1; \
	    t1=$$(date +%s); \
	    n=$$(sed -n 's/^stat::number_of_executed_units: *//p' $$log | tail -1); \
	    echo "fuzz_$$h: $${n:-0} executions in $$((t1 - t0)) s ($$(( $${n:-0} / (t1 - t0 + 1) )) exec/s), $$(grep -c 'Test unit written' $$log) crash(es)"; \
	    grep -m1 'runtime error\|ERROR: \|invariant violated' $$log | sed 's/^/    /'; \
	    [ "$${n:-0}" -ge $(FUZZ_LONG_RUNS) ] || { echo "    fewer than $(FUZZ_LONG_RUNS) executions"; st=1; }; \
	done; \
	[ $$st -eq 0 ] || { echo "fuzz-long: failed, see $(FUZZ_LONG_B)/fuzz-long-*.log and $(FUZZ_LONG_B)/crash-*"; exit 1; }

# ---- cppcheck over lib/ -----------------------------------------------------
# Errors (any `error` severity finding) fail; warnings/style are listed;
# the MISRA C:2012 addon findings are counted (advisory: docs/RELIABILITY.md
# holds the deviation list), never fail the target.
CPPCHECK ?= cppcheck
CPPCHECK_FLAGS := --std=c99 -Ilib/include -DSC_REAL_DOUBLE=1 --inline-suppr \
    --template='{file}:{line}: {severity}: {id}: {message}'
cppcheck:
	@command -v $(CPPCHECK) >/dev/null 2>&1 || { echo "make cppcheck: cppcheck not installed"; exit 1; }
	@mkdir -p $(BUILD)/cppcheck
	@$(CPPCHECK) $(CPPCHECK_FLAGS) --enable=warning,style,performance,portability \
	    lib/src 2>$(BUILD)/cppcheck/findings.txt >/dev/null; \
	cat $(BUILD)/cppcheck/findings.txt; \
	e=$$(grep -c ': error: ' $(BUILD)/cppcheck/findings.txt); \
	w=$$(grep -c ': \(warning\|style\|performance\|portability\): ' $(BUILD)/cppcheck/findings.txt); \
	$(CPPCHECK) $(CPPCHECK_FLAGS) --addon=misra lib/src 2>$(BUILD)/cppcheck/misra.txt >/dev/null; \
	m=$$(grep -c 'misra-c2012-' $(BUILD)/cppcheck/misra.txt); \
	echo "cppcheck lib/: $$e errors, $$w warning/style/performance/portability"; \
	echo "MISRA C:2012 (addon): $$m findings by rule:"; \
	sed -n 's/.*\(misra-c2012-[0-9.]*\).*/\1/p' $(BUILD)/cppcheck/misra.txt | sort | uniq -c | sort -rn; \
	[ $$e -eq 0 ]

# ---- float32 soak -----------------------------------------------------------
SOAK_HOURS ?= 3
soak:
	@$(MAKE) --no-print-directory SC_REAL=double build/double/reliability/soak_run
	@$(MAKE) --no-print-directory SC_REAL=float build/float/reliability/soak_run
	@bash tests/reliability/soak.sh $(SOAK_HOURS)

$(REL_B)/soak_run: tests/reliability/soak_run.c $(TEST_SUPPORT_OBJ) $(LIB_A) | $(REL_B)
	$(CC) $(REL_CPPFLAGS) $(RELAXED) $(CFLAGS_COMMON) $< $(TEST_SUPPORT_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@
