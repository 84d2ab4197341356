# tools/covan/covan.mk - covariance analysis tool (covan), its test, and the
# paper reproduction (docs/PAPER.md, docs/figures/). Included by the
# top-level Makefile.
#
#   make covan     build $(BUILD)/covan/covan
#   make paper     rerun every analysis of docs/PAPER.md and its figures

COVAN_B := $(BUILD)/covan
COVAN_BIN := $(COVAN_B)/covan
COVAN_CORE_OBJ := $(COVAN_B)/covan_core.o
COVAN_TEST := $(COVAN_B)/test_covan
COVAN_CPP := $(CPPFLAGS_LIB) -Itools/sim -Itools/covan -Itests/support

.PHONY: covan paper

covan: $(COVAN_BIN)

$(COVAN_B):
	mkdir -p $@

$(COVAN_CORE_OBJ): tools/covan/covan_core.c tools/covan/covan_core.h $(wildcard lib/include/*.h) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) -c $< -o $@

$(COVAN_BIN): tools/covan/covan.c $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

$(COVAN_TEST): tests/covan/test_covan.c $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -lm -o $@

EXTRA_TEST_BIN += $(COVAN_TEST)

paper: $(COVAN_BIN) $(COVAN_TEST) $(BUILD)/bench/report_accuracy
	@REPORT=$(BUILD)/bench/report_accuracy bash tools/covan/paper.sh $(COVAN_BIN)
