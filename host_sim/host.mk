# host_sim/host.mk - the host toolchain: LCM messages, the generator
# (sc_gen), host_sim, the demo and their tests. Included by the top-level
# Makefile, which defines BUILD, CC, RELAXED, CPPFLAGS_LIB, CFLAGS_COMMON,
# LDFLAGS_COMMON, LIB_A and SIM_OBJ. See docs/HOST.md.
#
#   make demo          generator -> LCM (UDP multicast, loopback) -> host_sim -> report, plot
#   make host          build sc_gen and host_sim ($(BUILD)/host)
#   make host-rtf      real-time factor of host_sim --log on a one-hour 100 Hz log
#   make host-accuracy accuracy tables, nav and mems grades (GRADES=), self-heating and chamber
#   make host-golden   regenerate the golden regression's expected results (deliberate!)
#   make host-lever    sc_gen and host_sim on the library with the lever-arm group

HOST_B := $(BUILD)/host
LCMGEN_DIR := $(BUILD)/lcmgen
LCM_DEFS := $(wildcard port/host/lcm/*.lcm)
LCMGEN_C := $(patsubst port/host/lcm/%.lcm,$(LCMGEN_DIR)/selfcal_%.c,$(LCM_DEFS))
LCMGEN_H := $(LCMGEN_C:.c=.h)
LCMGEN_OBJ := $(patsubst $(LCMGEN_DIR)/%.c,$(HOST_B)/lcmgen/%.o,$(LCMGEN_C))

# Host code: C99 plus POSIX, warning-free; generated LCM code: relaxed, and
# its headers are system headers (-isystem) so they do not warn in ours.
HOST_CFLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wpedantic -Wshadow \
               -Wno-unused-parameter -Werror -MMD -MP
HOST_CPPFLAGS := $(CPPFLAGS_LIB) -Iport -Iport/host -Itools/sim -Itools/generator -Ihost_sim -isystem $(LCMGEN_DIR)
HOST_LIBS := -llcm -lm

# the LCM edge (sch_*), and the POSIX port's file-backed storage for host_sim's
# checkpoints (hs_checkpoint.c); everything that links HS_OBJ links these
PORT_POSIX_OBJ := $(HOST_B)/port/port_posix.o
PORT_HOST_OBJ := $(patsubst port/host/%.c,$(HOST_B)/port/%.o,$(wildcard port/host/sch_*.c)) \
                 $(PORT_POSIX_OBJ)
GEN_OBJ := $(patsubst tools/generator/%.c,$(HOST_B)/gen/%.o,$(wildcard tools/generator/*.c))
HS_ALL_OBJ := $(patsubst host_sim/%.c,$(HOST_B)/hs/%.o,$(wildcard host_sim/*.c))
HS_MAIN_OBJ := $(HOST_B)/hs/hs_main.o
HS_OBJ := $(filter-out $(HS_MAIN_OBJ),$(HS_ALL_OBJ))
GEN_LIB_OBJ := $(filter-out $(HOST_B)/gen/gen_main.o,$(GEN_OBJ))

SC_GEN := $(HOST_B)/sc_gen
HOST_SIM := $(HOST_B)/host_sim

.PHONY: host host-rtf host-accuracy host-golden

host: $(SC_GEN) $(HOST_SIM)

$(LCMGEN_DIR)/.stamp: $(LCM_DEFS)
	rm -rf $(LCMGEN_DIR)
	mkdir -p $(LCMGEN_DIR)
	lcm-gen -c --c-cpath $(LCMGEN_DIR) --c-hpath $(LCMGEN_DIR) $(LCM_DEFS)
	touch $@

$(LCMGEN_C) $(LCMGEN_H): $(LCMGEN_DIR)/.stamp ;

$(HOST_B)/lcmgen/%.o: $(LCMGEN_DIR)/%.c | $(HOST_B)/lcmgen
	$(CC) $(RELAXED) -isystem $(LCMGEN_DIR) $(CFLAGS_COMMON) -c $< -o $@

$(HOST_B)/port/%.o: port/host/%.c $(LCMGEN_DIR)/.stamp | $(HOST_B)/port
	$(CC) $(HOST_CPPFLAGS) $(HOST_CFLAGS) $(CFLAGS_COMMON) -c $< -o $@

$(HOST_B)/gen/%.o: tools/generator/%.c $(LCMGEN_DIR)/.stamp | $(HOST_B)/gen
	$(CC) $(HOST_CPPFLAGS) $(HOST_CFLAGS) $(CFLAGS_COMMON) -c $< -o $@

$(HOST_B)/hs/%.o: host_sim/%.c $(LCMGEN_DIR)/.stamp | $(HOST_B)/hs
	$(CC) $(HOST_CPPFLAGS) $(HOST_CFLAGS) $(CFLAGS_COMMON) -c $< -o $@

$(SC_GEN): $(GEN_OBJ) $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(SIM_OBJ) $(LIB_A)
	$(CC) $^ $(LDFLAGS_COMMON) $(HOST_LIBS) -o $@

$(HOST_SIM): $(HS_ALL_OBJ) $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(LIB_A)
	$(CC) $^ $(LDFLAGS_COMMON) $(HOST_LIBS) -o $@

$(HOST_B)/lcmgen $(HOST_B)/port $(HOST_B)/gen $(HOST_B)/hs $(HOST_B)/tests:
	mkdir -p $@

-include $(wildcard $(HOST_B)/*/*.d)

# ---- the demo ---------------------------------------------------------------
DEMO_OUT := $(BUILD)/demo

demo: prereqs
	@$(MAKE) --no-print-directory host
	@bash host_sim/demo.sh $(HOST_B) $(DEMO_OUT)

# ---- tests (CMocka suites, run by `make test` after the library's) ----------
HOST_TEST_NAMES := wire opts log intake replay e2e multi live golden lever ckpt loss truthfile config hostile hand
HOST_TESTS := $(patsubst %,$(HOST_B)/tests/test_host_%,$(HOST_TEST_NAMES))
HT_SUPPORT_OBJ := $(HOST_B)/tests/ht_util.o $(HOST_B)/tests/ht_json.o $(HOST_B)/tests/ht_strict_json.o \
                  $(HOST_B)/gen/gen_json.o
# sc_gen and host_sim on the library with the lever-arm group (53 states
# would also take SC_WITH_GSENS): a second build, by a sub-make
HOST_LEVER_BUILD := $(BUILD)/lever
HOST_LEVER_B := $(HOST_LEVER_BUILD)/host
HOST_TEST_CPPFLAGS := $(HOST_CPPFLAGS) -Itests/host -DHOST_BIN_DIR=\"$(abspath $(HOST_B))\" \
                      -DHOST_TEST_DIR=\"$(CURDIR)/tests/host\" \
                      -DHOST_LEVER_BIN_DIR=\"$(abspath $(HOST_LEVER_B))\"
HOST_TEST_CFLAGS := $(RELAXED) -D_POSIX_C_SOURCE=200809L -Werror -MMD -MP

$(HOST_B)/tests/%.o: tests/host/%.c $(LCMGEN_DIR)/.stamp | $(HOST_B)/tests
	$(CC) $(HOST_TEST_CPPFLAGS) $(HOST_TEST_CFLAGS) $(CFLAGS_COMMON) -c $< -o $@

# the programs under test are built first (order-only: not linked in)
$(HOST_B)/tests/test_host_%: $(HOST_B)/tests/test_host_%.o $(HT_SUPPORT_OBJ) $(HS_OBJ) \
                             $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(LIB_A) | $(SC_GEN) $(HOST_SIM)
	$(CC) $(filter %.o %.a,$^) $(LDFLAGS_COMMON) -lcmocka $(HOST_LIBS) -o $@

$(HOST_B)/tests/test_host_lever: | host-lever

.PHONY: host-lever
host-lever:
	@$(MAKE) --no-print-directory BUILD=$(HOST_LEVER_BUILD) \
	    EXTRA_DEFS="$(EXTRA_DEFS) -DSC_WITH_LEVER=1" host

EXTRA_TEST_BIN += $(HOST_TESTS)

# ---- measurements and maintenance ---------------------------------------------
RTF_DIR := $(BUILD)/host-rtf

# Real-time factor of host_sim --log on a one-hour 100 Hz log (wall clock;
# informative, no test depends on it).
host-rtf: host
	@mkdir -p $(RTF_DIR)
	@$(SC_GEN) --log $(RTF_DIR)/hour.lcmlog --duration 3600 --imu-rate 100 --quiet
	@ls -l $(RTF_DIR)/hour.lcmlog | awk '{printf "one-hour log: %.1f MB\n", $$5 / 1e6}'
	@t0=$$(date +%s.%N); $(HOST_SIM) --log $(RTF_DIR)/hour.lcmlog --out $(RTF_DIR)/hour.json \
	    --quiet 2>/dev/null; t1=$$(date +%s.%N); \
	    awk -v a=$$t0 -v b=$$t1 'BEGIN {w = b - a; printf "host_sim --log: 3600 s of data in %.2f s wall: real-time factor %.0fx (goal >= 1000x)\n", w, 3600 / w}'; \
	    rm -f $(RTF_DIR)/hour.lcmlog

# Accuracy tables of the nav grade in both temperature regimes (seeds 1 2 3,
# pooled per parameter group): make host-accuracy [SEEDS="1 2 3 4"]
SEEDS ?= 1 2 3
host-accuracy: host
	@bash host_sim/accuracy.sh $(HOST_B) $(RTF_DIR) $(SEEDS)

# Rewrites the golden regression's expected result for this real type and
# the fingerprint of the generator's golden log (the log itself is written
# under the build directory, never committed). Review the diff!
GOLDEN_DIR := tests/host/golden
host-golden: host
	@mkdir -p $(GOLDEN_DIR) $(HOST_B)/golden
	$(SC_GEN) --log $(HOST_B)/golden/golden.lcmlog --grade nav --seed 7 --duration 60 --quiet
	@# gzip's trailer is the CRC-32 (IEEE) and the size of its input
	@set -- $$(gzip -c $(HOST_B)/golden/golden.lcmlog | tail -c8 | od -An -tu4); \
	{ echo "# sc_gen --log L --grade nav --seed 7 --duration 60: CRC-32 (IEEE) and size of L"; \
	  printf '%08x %d\n' "$$1" "$$2"; } > $(GOLDEN_DIR)/golden-log.txt
	$(HOST_SIM) --log $(HOST_B)/golden/golden.lcmlog --out $(GOLDEN_DIR)/expected-$(SC_REAL).json --quiet
