# tools/covan/covan.mk - covariance analysis tool (covan), its test, and the
# paper reproduction (docs/PAPER.md, docs/figures/). Included by the
# top-level Makefile.
#
#   make covan     build $(BUILD)/covan/covan
#   make paper     rerun every analysis of docs/PAPER.md and its figures
#   make montecarlo MC_RUNS=N [MC_PROFILES="self-heating chamber"]
#                  sc_gen -> host_sim Monte Carlo against covan's sigmas
#                  (tools/covan/montecarlo.sh; results in MC_OUT=build/paper: mc_host_*.md)
#   make planopt   plan optimiser runs of docs/PAPER.md (tools/covan/planopt.sh;
#                  build/paper/planopt_*.txt); PLANOPT_ARGS= extra covan_opt options

COVAN_B := $(BUILD)/covan
COVAN_BIN := $(COVAN_B)/covan
COVAN_CORE_O := $(COVAN_B)/covan_core.o
# the host tools' option parser and strict value parsers (port/host)
COVAN_SCH_OBJ := $(COVAN_B)/sch_opts.o $(COVAN_B)/sch_text.o
COVAN_CORE_OBJ := $(COVAN_CORE_O) $(COVAN_SCH_OBJ)
COVAN_TEST := $(COVAN_B)/test_covan
COVAN_MC := $(COVAN_B)/covan_mc
COVAN_OPT := $(COVAN_B)/covan_opt
COVAN_OPT_OBJ := $(COVAN_B)/covan_opt.o
COVAN_TEST_OPT := $(COVAN_B)/test_planopt
COVAN_REF_OBJ := $(COVAN_B)/covan_ref.o
COVAN_REF := $(COVAN_B)/covan_ref
MC_RUNS ?= 100
MC_OUT ?= build/paper
PAPER_MC_RUNS ?= 0
PLANOPT ?= 0
MC_PROFILES ?= self-heating chamber
COVAN_CPP := $(CPPFLAGS_LIB) -Iport/host -Itools/sim -Itools/covan -Itests/support

.PHONY: covan paper montecarlo planopt

covan: $(COVAN_BIN) $(COVAN_MC) $(COVAN_OPT) $(COVAN_REF)

$(COVAN_B):
	mkdir -p $@

$(COVAN_CORE_O): tools/covan/covan_core.c tools/covan/covan_core.h port/host/sch_opts.h port/host/sch_text.h \
                 $(wildcard lib/include/*.h) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) -c $< -o $@

$(COVAN_B)/sch_%.o: port/host/sch_%.c port/host/sch_opts.h port/host/sch_text.h $(wildcard lib/include/*.h) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) -c $< -o $@

$(COVAN_BIN): tools/covan/covan.c $(COVAN_OPT_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_OPT_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

$(COVAN_OPT_OBJ): tools/covan/covan_opt.c tools/covan/covan_opt.h tools/covan/covan_core.h $(wildcard lib/include/*.h) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) -c $< -o $@

$(COVAN_OPT): tools/covan/covan_opt_main.c $(COVAN_OPT_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) $< $(COVAN_OPT_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

# the model-level reference (tools/covan/covan_ref.h) and its comparison tool
$(COVAN_REF_OBJ): tools/covan/covan_ref.c tools/covan/covan_ref.h tools/covan/covan_core.h $(wildcard lib/include/*.h) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) -D_POSIX_C_SOURCE=200809L $(CFLAGS_COMMON) -c $< -o $@

$(COVAN_REF): tools/covan/covan_ref_main.c $(COVAN_REF_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_REF_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

$(COVAN_MC): tools/covan/covan_mc.c $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lm -o $@

montecarlo: $(SC_GEN) $(HOST_SIM) $(COVAN_MC)
	@bash tools/covan/montecarlo.sh $(SC_GEN) $(HOST_SIM) $(COVAN_MC) $(MC_OUT) $(MC_RUNS) $(MC_PROFILES)

planopt: $(COVAN_BIN) $(COVAN_OPT)
	@bash tools/covan/planopt.sh $(COVAN_BIN) $(COVAN_OPT) build/paper $(PLANOPT_ARGS)

$(COVAN_TEST): tests/covan/test_covan.c $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -lm -o $@

# the generator's plan builder (tools/generator/gen_plan.c, built here as
# its own object) checks that the sc_gen options covan_opt prints give sc_gen
# the same plan
$(COVAN_B)/gen_plan.o: tools/generator/gen_plan.c tools/generator/gen_plan.h $(wildcard tools/sim/*.h) | $(COVAN_B)
	$(CC) $(CPPFLAGS_LIB) -Itools/sim $(RELAXED) $(CFLAGS_COMMON) -c $< -o $@

$(COVAN_TEST_OPT): tests/covan/test_planopt.c $(COVAN_OPT_OBJ) $(COVAN_CORE_OBJ) $(COVAN_B)/gen_plan.o $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) -Itools/generator $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_OPT_OBJ) $(COVAN_CORE_OBJ) \
	    $(COVAN_B)/gen_plan.o $(SIM_OBJ) $(LIB_A) $(LDFLAGS_COMMON) -lcmocka -lm -o $@

# a 6-run sc_gen -> host_sim Monte Carlo (about 8 s): the chain and covan_mc
# agree on plan, units and parameters (tests/covan/test_mc_chain.c)
COVAN_TEST_MC := $(COVAN_B)/test_mc_chain
$(COVAN_TEST_MC): tests/covan/test_mc_chain.c $(SC_GEN) $(HOST_SIM) $(COVAN_MC) | $(COVAN_B)
	$(CC) $(RELAXED) $(CFLAGS_COMMON) -DSC_GEN_PATH='"$(SC_GEN)"' -DHOST_SIM_PATH='"$(HOST_SIM)"' \
	    -DCOVAN_MC_PATH='"$(COVAN_MC)"' $< $(LDFLAGS_COMMON) -lcmocka -o $@

# the library's final sigmas against the model-level reference (issue 15)
COVAN_TEST_REF := $(COVAN_B)/test_modelref
$(COVAN_TEST_REF): tests/covan/test_modelref.c $(COVAN_REF_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) | $(COVAN_B)
	$(CC) $(COVAN_CPP) $(RELAXED) $(CFLAGS_COMMON) $< $(COVAN_REF_OBJ) $(COVAN_CORE_OBJ) $(SIM_OBJ) $(LIB_A) \
	    $(LDFLAGS_COMMON) -lcmocka -lm -o $@

EXTRA_TEST_BIN += $(COVAN_TEST) $(COVAN_TEST_OPT) $(COVAN_TEST_MC) $(COVAN_TEST_REF)

# PAPER_MC_RUNS=N (> 0) / PLANOPT=1: rerun the sc_gen -> host_sim Monte Carlo / the
# plan optimiser too (else their results in build/paper are used; sc_gen
# and host_sim must have been built, make host)
paper: $(COVAN_BIN) $(COVAN_TEST) $(COVAN_MC) $(COVAN_OPT) $(BUILD)/bench/report_accuracy
	@REPORT=$(BUILD)/bench/report_accuracy SC_GEN=$(SC_GEN) HOST_SIM=$(HOST_SIM) COVAN_MC=$(COVAN_MC) \
	    COVAN_OPT=$(COVAN_OPT) MC_RUNS=$(PAPER_MC_RUNS) PLANOPT=$(PLANOPT) bash tools/covan/paper.sh $(COVAN_BIN)
