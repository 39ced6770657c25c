# make stack: the peak stack of a solve (default, with a profile, each integrator), of building the sine table
# and of a target search, by stack painting (tests/stack/stack.c). Re-run it after changing the library's
# structures: README's figures come from it. CC and STACK_CFLAGS (default -O2) choose the build measured.
STACK_CFLAGS ?= -O2

.PHONY: stack
$(BUILD)/stack: tests/stack/stack.c vibrobed.h | $(BUILD)
	$(CC) $(WARN) $(STACK_CFLAGS) -I. -o $@ tests/stack/stack.c -lm -lpthread

stack: $(BUILD)/stack
	@echo "stack: $$($(CC) --version | head -1), $(STACK_CFLAGS)"
	@./$(BUILD)/stack
