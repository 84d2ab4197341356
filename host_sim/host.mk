# host_sim/host.mk - the host toolchain: LCM messages, generator, host_sim, demo.
# Included by the top-level Makefile (variables BUILD, CC, STRICT, RELAXED,
# CPPFLAGS_LIB, CFLAGS_COMMON, LDFLAGS_COMMON, LIB_A, SIM_OBJ are defined there).

.PHONY: demo
demo:
	@echo "make demo: the host toolchain (generator -> LCM -> host_sim) is not built yet (issue 4)." >&2
	@exit 2
