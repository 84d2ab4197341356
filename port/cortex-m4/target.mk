# port/cortex-m4/target.mk - the Cortex-M4F target under QEMU.
# Included by the top-level Makefile.

.PHONY: target target-test
target target-test:
	@echo "make $@: the Cortex-M4F target build is not implemented yet (firmware-target issue)." >&2
	@exit 2
