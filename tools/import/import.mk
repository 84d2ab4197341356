# tools/import/import.mk - sc_import (a user's CSV / text recording -> an LCM
# log host_sim reads), built beside sc_gen and host_sim in $(HOST_B); its
# suite; and the real-recording demo. Included by the top-level Makefile
# after host_sim/host.mk (whose variables it uses). See docs/HOST.md.
#
#   make host        also builds sc_import
#   make demo-real   the Ferraris recording -> sc_import -> host_sim --grade consumer
#                    --motion hand -> report, and the table beside imucal's calibration
#   make ferraris-page  the same, and writes that table to docs/FERRARIS.md
#   make hand-report    --motion hand on simulated hand sessions, re-mount plans and the recording

IMP_OBJ := $(patsubst tools/import/%.c,$(HOST_B)/imp/%.o,$(filter-out tools/import/rest_fit.c,$(wildcard tools/import/*.c)))
IMP_LIB_OBJ := $(filter-out $(HOST_B)/imp/imp_main.o,$(IMP_OBJ))
SC_IMPORT := $(HOST_B)/sc_import
# rest_fit: the filter-free batch cross-check of a recording (docs/FERRARIS.md);
# no library, no LCM
REST_FIT := $(HOST_B)/rest_fit
IMP_FIXTURE := tests/fixtures/imucal-ferraris

.PHONY: demo-real ferraris-page hand-report

host: $(SC_IMPORT) $(REST_FIT)

$(HOST_B)/imp/%.o: tools/import/%.c $(LCMGEN_DIR)/.stamp | $(HOST_B)/imp
	$(CC) $(HOST_CPPFLAGS) -Itools/import $(HOST_CFLAGS) $(CFLAGS_COMMON) -c $< -o $@

$(SC_IMPORT): $(IMP_OBJ) $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(LIB_A)
	$(CC) $^ $(LDFLAGS_COMMON) $(HOST_LIBS) -o $@

$(REST_FIT): $(HOST_B)/imp/rest_fit.o
	$(CC) $^ $(LDFLAGS_COMMON) -lm -o $@

$(HOST_B)/imp:
	mkdir -p $@

-include $(wildcard $(HOST_B)/imp/*.d)

# the suite: the pieces of imp_core/imp_opts linked in, the programs run
$(HOST_B)/tests/test_host_import.o: HOST_TEST_CPPFLAGS += -Itools/import \
    -DIMP_FIXTURE_DIR=\"$(CURDIR)/$(IMP_FIXTURE)\" -DIMP_TOOLS_DIR=\"$(CURDIR)/tools/import\"
$(HOST_B)/tests/test_host_import: $(HOST_B)/tests/test_host_import.o $(HT_SUPPORT_OBJ) \
                                  $(IMP_LIB_OBJ) $(PORT_HOST_OBJ) $(LCMGEN_OBJ) $(LIB_A) \
                                  | $(SC_IMPORT) $(HOST_SIM) $(REST_FIT)
	$(CC) $(filter %.o %.a,$^) $(LDFLAGS_COMMON) -lcmocka $(HOST_LIBS) -o $@

EXTRA_TEST_BIN += $(HOST_B)/tests/test_host_import

# ---- the real-recording demo -------------------------------------------------
DEMO_REAL_OUT := $(BUILD)/demo-real

demo-real: prereqs
	@$(MAKE) --no-print-directory host
	@bash tools/import/demo_real.sh $(HOST_B) $(DEMO_REAL_OUT) $(IMP_FIXTURE)

ferraris-page: prereqs
	@$(MAKE) --no-print-directory host
	@FERRARIS_PAGE=docs/FERRARIS.md bash tools/import/demo_real.sh $(HOST_B) $(DEMO_REAL_OUT) $(IMP_FIXTURE)

hand-report: prereqs
	@$(MAKE) --no-print-directory host
	@bash tools/import/hand_report.sh $(HOST_B) $(BUILD)/hand-report $(IMP_FIXTURE)
