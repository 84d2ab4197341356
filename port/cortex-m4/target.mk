# port/cortex-m4/target.mk - the Cortex-M4F target (float32) under QEMU, and
# the POSIX port's host suite. Included by the top-level Makefile (which
# defines LIB_SRC, SIM_SRC, TEST_SUPPORT_SRC, STRICT, RELAXED, BUILD, CC,
# CFLAGS_COMMON, LDFLAGS_COMMON, LIB_A, EXTRA_TEST_BIN).
#
#   make target          libselfcal.a for the Cortex-M4F (-O2, and -Os for
#                        size), the target test firmware and the bench firmware
#   make target-check    fails if the target library needs soft double
#                        (__aeabi_d*, *df* helpers, double libm), the heap or
#                        stdio: in its own references, or through what they
#                        pull in when linked (target_check.sh)
#   make target-test     the e2e input (host generator), target-check, and the
#                        test firmware under qemu-system-arm -M mps2-an386;
#                        ends with "N passed, N failed" (target-check = 1 test)
#   make target-size     text/data/bss at -Os and -O2, sizeof(sc_calib_t), and the
#                        worst-case stack of every public entry point
#   make target-bench    instruction counts: host (callgrind, float32 build) and
#                        target (QEMU -icount shift=0) side by side, with ratios
#
# Everything goes to TARGET_BUILD (default build/target), independent of the
# host's SC_REAL, SAN and BUILD. Variables: CROSS_COMPILE (default
# arm-none-eabi-), QEMU, HOST_CC (the e2e generator, default gcc),
# TARGET_DEFS (e.g. -DSC_WITH_LEVER=1), TARGET_TIMEOUT (s, default 120),
# T_INC (the library's include path, default -Ilib/include: a patched copy
# of the headers can be tried with T_INC=-Idir TARGET_BUILD=elsewhere).

TARGET_BUILD ?= build/target
T := $(TARGET_BUILD)
T_CROSS := $(if $(CROSS_COMPILE),$(CROSS_COMPILE),arm-none-eabi-)
T_CC := $(T_CROSS)gcc
T_AR := $(T_CROSS)ar
T_NM := $(T_CROSS)nm
T_SIZE := $(T_CROSS)size
T_OBJDUMP := $(T_CROSS)objdump
HOST_CC ?= gcc
QEMU ?= qemu-system-arm
TARGET_TIMEOUT ?= 120
TARGET_DEFS ?=

T_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
T_INC ?= -Ilib/include
T_CPPFLAGS := $(T_INC) -DSC_REAL_DOUBLE=0 $(TARGET_DEFS)
T_LIBFLAGS := $(T_ARCH) $(STRICT) -g -ffunction-sections -fdata-sections \
              -fstack-usage -fcallgraph-info=su
T_APPFLAGS := $(T_ARCH) -std=c99 -Wall -Wextra -Wdouble-promotion -Werror -O2 -g \
              -ffunction-sections -fdata-sections -Iport -Iport/cortex-m4 -Itests/target
T_LDFLAGS := $(T_ARCH) -nostartfiles --specs=nano.specs -T port/cortex-m4/mps2_an386.ld \
             -Wl,--gc-sections
T_QEMU := $(QEMU) -M mps2-an386 -nographic -icount shift=0

# ---- the library, at -O2 (the firmware build) and -Os (for size) -----------
T_OPTS := O2 Os
define T_LIB_RULES
T_LIB_OBJ_$(1) := $$(patsubst lib/src/%.c,$(T)/$(1)/lib/%.o,$$(LIB_SRC))
$(T)/$(1)/lib/%.o: lib/src/%.c $$(wildcard lib/include/*.h) $$(wildcard lib/src/*.h) | $(T)/$(1)/lib
	$$(T_CC) $$(T_CPPFLAGS) $$(T_LIBFLAGS) -$(1) -c $$< -o $$@
$(T)/$(1)/libselfcal.a: $$(T_LIB_OBJ_$(1))
	rm -f $$@
	$$(T_AR) rcs $$@ $$^
$(T)/$(1)/lib:
	mkdir -p $$@
endef
$(foreach o,$(T_OPTS),$(eval $(call T_LIB_RULES,$(o))))

# the dense reference operations (lib/ref), for the test images only
T_REF_OBJ := $(patsubst lib/ref/%.c,$(T)/ref/%.o,$(REF_SRC))
$(T)/ref/%.o: lib/ref/%.c $(wildcard lib/include/*.h) $(wildcard lib/src/*.h) | $(T)/ref
	$(T_CC) $(T_CPPFLAGS) -Ilib/src $(T_LIBFLAGS) -O2 -c $< -o $@
$(T)/ref:
	mkdir -p $@

T_LIB := $(T)/libselfcal.a
$(T_LIB): $(T)/O2/libselfcal.a
	cp $< $@

# ---- the port and the firmware images ----------------------------------------
T_PORT_OBJ := $(T)/port/port_m4.o $(T)/port/startup.o
$(T)/port/port_m4.o: port/cortex-m4/port_m4.c port/cortex-m4/port_m4.h port/sc_port.h \
                     $(wildcard lib/include/*.h) | $(T)/port
	$(T_CC) $(T_CPPFLAGS) -Iport -Iport/cortex-m4 $(T_ARCH) $(STRICT) -O2 -g \
	    -ffunction-sections -fdata-sections -c $< -o $@
$(T)/port/startup.o: port/cortex-m4/startup.S | $(T)/port
	$(T_CC) $(T_ARCH) -c $< -o $@

T_TT_SRC := $(wildcard tests/target/tt_*.c)
T_TT_OBJ := $(patsubst tests/target/%.c,$(T)/tests/%.o,$(T_TT_SRC))
$(T)/tests/%.o: tests/target/%.c $(wildcard tests/target/*.h) port/cortex-m4/port_m4.h \
                port/sc_port.h $(wildcard lib/include/*.h) | $(T)/tests
	$(T_CC) $(T_CPPFLAGS) $(T_APPFLAGS) -c $< -o $@

T_TEST_ELF := $(T)/tt_main.elf
$(T_TEST_ELF): $(T_TT_OBJ) $(T_PORT_OBJ) $(T_REF_OBJ) $(T)/O2/libselfcal.a port/cortex-m4/mps2_an386.ld
	$(T_CC) $(T_LDFLAGS) -Wl,-Map=$(T)/tt_main.map $(T_TT_OBJ) $(T_PORT_OBJ) $(T_REF_OBJ) \
	    $(T)/O2/libselfcal.a -lm -lc -lgcc -o $@

# the bench firmware, at both optimisation levels
define T_BENCH_RULES
$(T)/$(1)/bench_target.o: bench/bench_target.c $$(wildcard bench/*.h) tests/target/e2e_format.h \
                          $$(wildcard lib/include/*.h) | $(T)/$(1)/lib
	$$(T_CC) $$(T_CPPFLAGS) $$(T_APPFLAGS) -c $$< -o $$@
$(T)/bench_target_$(1).elf: $(T)/$(1)/bench_target.o $$(T_PORT_OBJ) $$(T_REF_OBJ) $(T)/$(1)/libselfcal.a \
                            port/cortex-m4/mps2_an386.ld
	$$(T_CC) $$(T_LDFLAGS) $(T)/$(1)/bench_target.o $$(T_PORT_OBJ) $$(T_REF_OBJ) $(T)/$(1)/libselfcal.a \
	    -lm -lc -lgcc -o $$@
endef
$(foreach o,$(T_OPTS),$(eval $(call T_BENCH_RULES,$(o))))
T_BENCH_ELF := $(foreach o,$(T_OPTS),$(T)/bench_target_$(o).elf)

$(T)/port $(T)/tests $(T)/host-f32/lib $(T)/host-f32/ref $(T)/host-f32/sim $(T)/host-f32/support:
	mkdir -p $@

# ---- the host float32 build: the e2e generator and the host side of the bench --
# Same sources and flags as `make SC_REAL=float` (SAN=0, -O2), in a directory
# of its own so that it never races with the host builds.
T_HF := $(T)/host-f32
T_HF_FLAGS := -O2 -g
T_HF_LIB_OBJ := $(patsubst lib/src/%.c,$(T_HF)/lib/%.o,$(LIB_SRC)) \
                $(patsubst lib/ref/%.c,$(T_HF)/ref/%.o,$(REF_SRC))
T_HF_SIM_OBJ := $(patsubst tools/sim/%.c,$(T_HF)/sim/%.o,$(SIM_SRC))
T_HF_SUP_OBJ := $(patsubst tests/support/%.c,$(T_HF)/support/%.o,$(TEST_SUPPORT_SRC))
T_HF_OBJ := $(T_HF_SUP_OBJ) $(T_HF_SIM_OBJ) $(T_HF)/libselfcal.a
$(T_HF)/lib/%.o: lib/src/%.c $(wildcard lib/include/*.h) $(wildcard lib/src/*.h) | $(T_HF)/lib
	$(HOST_CC) $(T_INC) -DSC_REAL_DOUBLE=0 $(TARGET_DEFS) $(STRICT) $(T_HF_FLAGS) -c $< -o $@
$(T_HF)/ref/%.o: lib/ref/%.c $(wildcard lib/include/*.h) $(wildcard lib/src/*.h) | $(T_HF)/ref
	$(HOST_CC) $(T_INC) -Ilib/src -DSC_REAL_DOUBLE=0 $(TARGET_DEFS) $(STRICT) $(T_HF_FLAGS) -c $< -o $@
$(T_HF)/libselfcal.a: $(T_HF_LIB_OBJ)
	rm -f $@
	ar rcs $@ $^
$(T_HF)/sim/%.o: tools/sim/%.c $(wildcard tools/sim/*.h) $(wildcard lib/include/*.h) | $(T_HF)/sim
	$(HOST_CC) $(T_INC) -DSC_REAL_DOUBLE=0 $(TARGET_DEFS) -Itools/sim $(RELAXED) -Wconversion \
	    -Wshadow $(T_HF_FLAGS) -c $< -o $@
$(T_HF)/support/%.o: tests/support/%.c $(wildcard tests/support/*.h) $(wildcard lib/include/*.h) \
                     | $(T_HF)/support
	$(HOST_CC) $(T_INC) -DSC_REAL_DOUBLE=0 $(TARGET_DEFS) -Itests/support -Itools/sim \
	    $(RELAXED) $(T_HF_FLAGS) -c $< -o $@
$(T_HF)/gen_e2e: tests/target/gen_e2e.c $(wildcard tests/target/*.h) $(T_HF_OBJ)
	$(HOST_CC) $(T_INC) -DSC_REAL_DOUBLE=0 $(TARGET_DEFS) -Itests/support -Itools/sim \
	    -Itests/target $(RELAXED) $(T_HF_FLAGS) $< $(T_HF_OBJ) -lm -o $@
$(T_HF)/bench_target: bench/bench_target.c $(wildcard bench/*.h) $(wildcard tests/target/*.h) $(T_HF_OBJ)
	$(HOST_CC) $(T_INC) -DSC_REAL_DOUBLE=0 $(TARGET_DEFS) -Itests/support -Itools/sim \
	    -Itests/target $(RELAXED) $(T_HF_FLAGS) $< $(T_HF_OBJ) -lm -o $@

# the recorded input and the host float32 result on it
T_E2E := $(T)/e2e_stream.bin $(T)/e2e_ref.bin
$(T)/e2e_stream.bin: $(T_HF)/gen_e2e
	$(T_HF)/gen_e2e $(T)/e2e_stream.bin $(T)/e2e_ref.bin
$(T)/e2e_ref.bin: $(T)/e2e_stream.bin ;

# ---- the targets ---------------------------------------------------------------
.PHONY: target target-check target-test target-size target-bench target-stack

target: $(T_LIB) $(T)/Os/libselfcal.a $(T_TEST_ELF) $(T_BENCH_ELF)
	@$(T_SIZE) $(T_TEST_ELF) $(T_BENCH_ELF)

# No soft double, no heap, no stdio, no double libm in the target library,
# directly or through what it pulls in when linked (target_check.sh).
T_CHECK := bash port/cortex-m4/target_check.sh $(T) "$(T_CROSS)" "$(T_CC) $(T_CPPFLAGS) $(T_ARCH)"
target-check: $(T)/O2/libselfcal.a $(T)/Os/libselfcal.a $(T_PORT_OBJ)
	@$(T_CHECK)

# The test firmware under QEMU; target-check counts as one more test. The
# last line is "N passed, N failed" over both.
target-test: $(T)/O2/libselfcal.a $(T)/Os/libselfcal.a $(T_PORT_OBJ) $(T_TEST_ELF) $(T_E2E)
	@echo "=== make target-check ==="; check=0; $(T_CHECK) || check=1; \
	echo "=== $(T_TEST_ELF) under $(QEMU) -M mps2-an386 -icount shift=0 ==="; \
	log=$$(mktemp); \
	timeout $(TARGET_TIMEOUT) $(T_QEMU) \
	    -semihosting-config enable=on,target=native,arg=$(T_TEST_ELF),arg=$(T) \
	    -kernel $(T_TEST_ELF) >$$log 2>&1; rc=$$?; cat $$log; \
	[ $$rc -ne 124 ] || echo "target-test: QEMU timed out after $(TARGET_TIMEOUT) s" >&2; \
	line=$$(grep -E '^[0-9]+ passed, [0-9]+ failed$$' $$log | tail -1); rm -f $$log; \
	if [ -z "$$line" ]; then echo "target-test: no summary from the firmware (exit status $$rc)" >&2; \
	    p=0; f=1; else p=$${line%% passed*}; f=$${line#*passed, }; f=$${f%% failed}; fi; \
	if [ $$check -eq 0 ]; then p=$$((p + 1)); else f=$$((f + 1)); \
	    echo "target-test: target-check FAILED (counted as one failed test)" >&2; fi; \
	echo "$$p passed, $$f failed"; \
	[ $$rc -eq 0 ] && [ $$check -eq 0 ] && [ $$f -eq 0 ]

target-size: $(T)/O2/libselfcal.a $(T)/Os/libselfcal.a $(T_TEST_ELF)
	@bash port/cortex-m4/target_size.sh $(T) "$(T_CROSS)" "$(T_CC) $(T_CPPFLAGS) $(T_ARCH)"

target-stack: $(T)/O2/libselfcal.a $(T_TEST_ELF)
	@bash port/cortex-m4/stack_report.sh $(T)/O2/lib $(T_TEST_ELF) "$(T_CROSS)"

target-bench: $(T_BENCH_ELF) $(T_HF)/bench_target $(T_E2E)
	@bash scripts/target_bench.sh $(T) "$(T_QEMU)"

# ---- the POSIX port's suite, run by `make test` (host build, host flags) -------
$(BUILD)/port/port_posix.o: port/host/port_posix.c port/host/port_posix.h port/sc_port.h \
                            $(wildcard lib/include/*.h) | $(BUILD)/port
	$(CC) $(CPPFLAGS_LIB) -Iport -Iport/host $(STRICT) $(CFLAGS_COMMON) -c $< -o $@
$(BUILD)/port/test_port_posix: port/host/test_port_posix.c $(BUILD)/port/port_posix.o $(LIB_A)
	$(CC) $(CPPFLAGS_LIB) -Iport -Iport/host $(RELAXED) $(CFLAGS_COMMON) $< \
	    $(BUILD)/port/port_posix.o $(LIB_A) $(LDFLAGS_COMMON) -lcmocka -lm -o $@
$(BUILD)/port:
	mkdir -p $@
EXTRA_TEST_BIN += $(BUILD)/port/test_port_posix
